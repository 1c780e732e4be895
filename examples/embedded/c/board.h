/* The pieces of the MPS2 board (as QEMU models AN500 and AN386) the PIL firmware uses: the
 * CMSDK APB UART0, the SysTick counter, semihosting exit and the stack's painted region. */
#ifndef BOARD_H
#define BOARD_H

#include <stddef.h>
#include <stdint.h>

/* UART0: blocking byte I/O, no interrupts. */
void uart_init(void);
void uart_putc(uint8_t c);
uint8_t uart_getc(void);

/* SysTick free-running from the core clock over its full 24 bits. */
#define SYSTICK_MASK 0x00FFFFFFu
void systick_start(void);
static inline uint32_t systick_now(void) { return *(volatile uint32_t *)0xE000E018u; }
/* Ticks between two readings; exact while the window stays below 2^24 ticks (the counter
 * counts down and wraps once per 2^24). */
static inline uint32_t systick_elapsed(uint32_t start, uint32_t end) {
    return (start - end) & SYSTICK_MASK;
}

/* Ends the QEMU run through semihosting SYS_EXIT: status 0 as ADP_Stopped_ApplicationExit, any
 * other as ADP_Stopped_RunTimeErrorUnknown (QEMU then exits with 1). */
__attribute__((noreturn)) void board_exit(int status);

/* The stack: painted with STACK_PAINT from __stack_bottom up to the caller's frame, by the
 * reset handler and again by paint_stack() calls, so stack_high_water() finds how deep the
 * code since the last painting went. */
#define STACK_PAINT 0xC5C5C5C5u
extern uint32_t __stack_bottom[];
extern uint32_t __stack_top[];
/* Bytes of stack ever used, counted from the top: the first unpainted word from the bottom. */
size_t stack_high_water(void);
void paint_stack(void);

/* Called by the HardFault handler with the stacked exception frame (r0-r3, r12, lr, pc, xpsr). */
__attribute__((noreturn)) void pil_fault(const uint32_t *frame, uint32_t cfsr, uint32_t hfsr);

#endif
