/* PIL firmware: the controller of libcrf_controller.a driven over UART0 by tools/crf-pil, which
 * runs the plant. The controller is called exactly as on a desktop (crf.h): default params,
 * create, then per sample crf_controller_sample and crf_controller_advance. */
#include <stdint.h>
#include <string.h>

#include "board.h"
#include "crf.h"
#include "crc32.h"
#include "pil_protocol.h"

static uint8_t rx[PIL_HEADER + PIL_MAX_PAYLOAD + 4];
static uint8_t tx[PIL_HEADER + PIL_MAX_PAYLOAD + 4];
/* Sequence number of the SAMPLE frame expected next, and of the frames this firmware sends. */
static uint32_t expected_seq;

static void put_u32(uint8_t *p, uint32_t v) { memcpy(p, &v, 4); }
static uint32_t get_u32(const uint8_t *p) {
    uint32_t v;
    memcpy(&v, p, 4);
    return v;
}

static void send(uint8_t type, uint32_t seq, const void *payload, size_t len) {
    tx[0] = PIL_MAGIC;
    tx[1] = type;
    tx[2] = (uint8_t)len;
    tx[3] = (uint8_t)(len >> 8);
    put_u32(tx + 4, seq);
    memcpy(tx + PIL_HEADER, payload, len);
    put_u32(tx + PIL_HEADER + len, crc32(tx, PIL_HEADER + len));
    for (size_t i = 0; i < PIL_HEADER + len + 4; i++) {
        uart_putc(tx[i]);
    }
}

/* Reports what went wrong and ends the run: the host prints the message and fails. */
__attribute__((noreturn)) static void fail(uint32_t code, uint32_t got_seq, const char *message) {
    uint8_t p[12 + 160];
    size_t n = strlen(message);
    if (n > 160) {
        n = 160;
    }
    put_u32(p, code);
    put_u32(p + 4, expected_seq);
    put_u32(p + 8, got_seq);
    memcpy(p + 12, message, n);
    send(PIL_ERROR, expected_seq, p, 12 + n);
    board_exit(1);
}

/* Reads one frame into rx; returns its payload length. Every damaged frame ends the run. */
static size_t receive(uint8_t *type, uint32_t *seq) {
    rx[0] = uart_getc();
    if (rx[0] != PIL_MAGIC) {
        fail(PIL_ERR_MAGIC, 0, "frame does not start with the magic byte");
    }
    for (size_t i = 1; i < PIL_HEADER; i++) {
        rx[i] = uart_getc();
    }
    size_t len = (size_t)rx[2] | (size_t)rx[3] << 8;
    *type = rx[1];
    *seq = get_u32(rx + 4);
    if (len > PIL_MAX_PAYLOAD) {
        fail(PIL_ERR_LENGTH, *seq, "payload longer than the firmware's buffer");
    }
    for (size_t i = 0; i < len + 4; i++) {
        rx[PIL_HEADER + i] = uart_getc();
    }
    if (crc32(rx, PIL_HEADER + len) != get_u32(rx + PIL_HEADER + len)) {
        fail(PIL_ERR_CRC, *seq, "CRC-32 mismatch: frame corrupted");
    }
    return len;
}

/* Ticks of a loop of 2n instructions (subs, bne), between the same two SysTick reads the
 * controller's window uses. */
__attribute__((noinline)) static uint32_t calibration_window(uint32_t n) {
    uint32_t start = systick_now();
    __asm__ volatile("1:\n\tsubs %0, %0, #1\n\tbne 1b" : "+r"(n) : : "cc");
    uint32_t end = systick_now();
    return systick_elapsed(start, end);
}

static void hello(void) {
    uint8_t p[28 + 32] = {0};
    put_u32(p, PIL_VERSION);
    put_u32(p + 4, (uint32_t)sizeof(CrfControllerParams));
    put_u32(p + 8, (uint32_t)sizeof(CrfDiagnostics));
    put_u32(p + 12, PIL_CALIBRATION_SHORT);
    put_u32(p + 16, calibration_window(PIL_CALIBRATION_SHORT));
    put_u32(p + 20, PIL_CALIBRATION_LONG);
    put_u32(p + 24, calibration_window(PIL_CALIBRATION_LONG));
    const char *v = crf_version();
    size_t n = strlen(v);
    memcpy(p + 28, v, n < 31 ? n : 31);
    send(PIL_HELLO, 0, p, sizeof p);
}

static CrfController *start(void) {
    uint8_t type;
    uint32_t seq;
    size_t len = receive(&type, &seq);
    if (type != PIL_START) {
        fail(PIL_ERR_TYPE, seq, "expected the START frame");
    }
    if (len != sizeof(CrfControllerParams)) {
        fail(PIL_ERR_SIZE, seq, "START payload is not sizeof(CrfControllerParams)");
    }
    /* The defaults first, as a desktop user starts; the host's scenario then replaces them. */
    CrfControllerParams params;
    crf_controller_default_params(&params);
    memcpy(&params, rx + PIL_HEADER, sizeof params);
    CrfController *c = 0;
    int32_t status = crf_controller_create(&params, &c);
    uint8_t p[4 + 160] = {0};
    memcpy(p, &status, 4);
    size_t n = 0;
    if (status != CRF_OK) {
        const char *m = crf_last_error();
        n = strlen(m);
        n = n < 160 ? n : 160;
        memcpy(p + 4, m, n);
    }
    send(PIL_READY, 0, p, 4 + n);
    if (status != CRF_OK) {
        board_exit(1);
    }
    return c;
}

int main(void) {
    uart_init();
    systick_start();
    hello();
    CrfController *c = start();
    /* Creation builds the controller on the stack; the samples are measured on their own. */
    const size_t create_high_water = stack_high_water();
    paint_stack();
    uint32_t main_sp;
    __asm__ volatile("mov %0, sp" : "=r"(main_sp));
    const size_t main_depth = (size_t)((uintptr_t)__stack_top - main_sp);
    for (;;) {
        uint8_t type;
        uint32_t seq;
        size_t len = receive(&type, &seq);
        if (type == PIL_END) {
            uint8_t p[12];
            size_t total = stack_high_water();
            put_u32(p, (uint32_t)total);
            put_u32(p + 4, (uint32_t)(total - main_depth));
            put_u32(p + 8, (uint32_t)create_high_water);
            send(PIL_DONE, seq, p, sizeof p);
            crf_controller_free(c);
            return 0;
        }
        if (type != PIL_SAMPLE || len != 48) {
            fail(PIL_ERR_TYPE, seq, "expected a SAMPLE frame of 48 bytes");
        }
        if (seq != expected_seq) {
            fail(PIL_ERR_SEQUENCE, seq, "sequence number skipped: a frame is missing");
        }
        double in[6];
        memcpy(in, rx + PIL_HEADER, sizeof in);
        const double t = in[0], h = in[1];
        double u[2];
        CrfDiagnostics diag;
        uint32_t t0 = systick_now();
        int32_t status = crf_controller_sample(c, t, &in[2], &in[4], u, &diag);
        if (status == CRF_OK && h > 0.0) {
            status = crf_controller_advance(c, h);
        }
        uint32_t t1 = systick_now();
        if (status != CRF_OK) {
            fail(PIL_ERR_CONTROLLER, seq, crf_controller_last_error(c));
        }
        uint8_t p[40];
        memcpy(p, u, 16);
        memcpy(p + 16, diag.e1, 16);
        put_u32(p + 32, systick_elapsed(t0, t1));
        put_u32(p + 36, 0);
        send(PIL_OUTPUT, seq, p, sizeof p);
        expected_seq++;
    }
}

void pil_fault(const uint32_t *frame, uint32_t cfsr, uint32_t hfsr) {
    uint8_t p[40] = {0};
    if (frame) {
        memcpy(p, frame, 32);
    }
    put_u32(p + 32, cfsr);
    put_u32(p + 36, hfsr);
    send(PIL_FAULT, expected_seq, p, sizeof p);
    board_exit(1);
}
