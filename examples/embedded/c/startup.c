/* Vector table, reset handler and HardFault handler for the MPS2 AN500 / AN386 firmware. */
#include <stdint.h>
#include <string.h>

#include "board.h"

extern uint32_t __data_start[], __data_end[], __data_load[], __bss_start[], __bss_end[];
int main(void);
void reset_handler(void);
void hardfault_handler(void);
static void default_handler(void);

#define SCB_CPACR (*(volatile uint32_t *)0xE000ED88u)
#define SCB_CFSR (*(volatile uint32_t *)0xE000ED28u)
#define SCB_HFSR (*(volatile uint32_t *)0xE000ED2Cu)
#define SCB_SHCSR (*(volatile uint32_t *)0xE000ED24u)

/* Only the system exceptions: the firmware polls the UART and uses no interrupt. MemManage,
 * BusFault and UsageFault stay disabled, so every fault (the Rust panic handler's udf
 * included) escalates to HardFault and is reported the same way. */
__attribute__((section(".vectors"), used)) static void (*const vectors[16])(void) = {
    (void (*)(void))(uintptr_t)__stack_top,
    reset_handler,
    default_handler, /* NMI */
    hardfault_handler,
    default_handler, /* MemManage */
    default_handler, /* BusFault */
    default_handler, /* UsageFault */
    0,
    0,
    0,
    0,
    default_handler, /* SVCall */
    default_handler, /* DebugMonitor */
    0,
    default_handler, /* PendSV */
    default_handler, /* SysTick */
};

/* Not inlined, and with no locals on the stack beyond the saved registers, so the words it
 * paints are all below its caller's live frame. */
__attribute__((noinline)) void paint_stack(void) {
    uint32_t here;
    __asm__ volatile("mov %0, sp" : "=r"(here));
    for (volatile uint32_t *p = __stack_bottom; (uintptr_t)p < here - 16; p++) {
        *p = STACK_PAINT;
    }
}

void reset_handler(void) {
    memcpy(__data_start, __data_load, (size_t)((char *)__data_end - (char *)__data_start));
    memset(__bss_start, 0, (size_t)((char *)__bss_end - (char *)__bss_start));
    /* CP10 and CP11 full access: the controller and its hard-float ABI need the FPU. */
    SCB_CPACR |= 0xFu << 20;
    __asm__ volatile("dsb\n\tisb" ::: "memory");
    paint_stack();
    board_exit(main());
}

size_t stack_high_water(void) {
    const uint32_t *p = __stack_bottom;
    while (p < __stack_top && *p == STACK_PAINT) {
        p++;
    }
    return (size_t)((const char *)__stack_top - (const char *)p);
}

/* Hands the stacked frame (MSP or PSP, from EXC_RETURN bit 2) to pil_fault. */
__attribute__((naked)) void hardfault_handler(void) {
    __asm__ volatile("tst lr, #4\n\t"
                     "ite eq\n\t"
                     "mrseq r0, msp\n\t"
                     "mrsne r0, psp\n\t"
                     "ldr r1, =0xE000ED28\n\t"
                     "ldr r1, [r1]\n\t"
                     "ldr r2, =0xE000ED2C\n\t"
                     "ldr r2, [r2]\n\t"
                     "b pil_fault\n\t");
}

static void default_handler(void) {
    pil_fault(0, SCB_CFSR, SCB_HFSR);
}

__attribute__((noreturn)) void board_exit(int status) {
    /* AArch32 semihosting: r0 = SYS_EXIT (0x18), r1 = the reason code itself. */
    register uint32_t r0 __asm__("r0") = 0x18;
    register uint32_t r1 __asm__("r1") = status == 0 ? 0x20026u : 0x20023u;
    for (;;) {
        __asm__ volatile("bkpt 0xAB" : : "r"(r0), "r"(r1) : "memory");
    }
}
