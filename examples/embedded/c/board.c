/* CMSDK APB UART0 (DATA, STATE, CTRL, BAUDDIV) and SysTick of the MPS2 boards. */
#include "board.h"

#define UART0_BASE 0x40004000u
#define UART_DATA (*(volatile uint32_t *)(UART0_BASE + 0x00))
#define UART_STATE (*(volatile uint32_t *)(UART0_BASE + 0x04))
#define UART_CTRL (*(volatile uint32_t *)(UART0_BASE + 0x08))
#define UART_INTCLEAR (*(volatile uint32_t *)(UART0_BASE + 0x0C))
#define UART_BAUDDIV (*(volatile uint32_t *)(UART0_BASE + 0x10))
#define UART_STATE_TXFULL 0x1u
#define UART_STATE_RXFULL 0x2u
#define UART_CTRL_TXEN 0x1u
#define UART_CTRL_RXEN 0x2u
#define UART_CTRL_RXINTEN 0x8u
#define UART_INT_RX 0x2u
/* UART0's receive interrupt is IRQ 0 on AN500 and AN386 (QEMU's hw/arm/mps2.c). */
#define UART0_RX_IRQ 0
#define NVIC_ISER0 (*(volatile uint32_t *)0xE000E100u)
#define NVIC_ICPR0 (*(volatile uint32_t *)0xE000E280u)

#define SYST_CSR (*(volatile uint32_t *)0xE000E010u)
#define SYST_RVR (*(volatile uint32_t *)0xE000E014u)
#define SYST_CVR (*(volatile uint32_t *)0xE000E018u)

void uart_init(void) {
    /* 16 is the smallest divider the CMSDK UART accepts; QEMU's chardev ignores the rate. */
    UART_BAUDDIV = 16;
    UART_CTRL = UART_CTRL_TXEN | UART_CTRL_RXEN | UART_CTRL_RXINTEN;
    /* The receive interrupt only wakes WFI: with PRIMASK set it stays pending and is never
     * taken, so no handler runs and the controller's timing windows are not interrupted. */
    __asm__ volatile("cpsid i" ::: "memory");
    NVIC_ISER0 = 1u << UART0_RX_IRQ;
}

void uart_putc(uint8_t c) {
    while (UART_STATE & UART_STATE_TXFULL) {
    }
    UART_DATA = c;
}

/* Sleeps instead of spinning while no byte has arrived: a spinning guest keeps QEMU's vCPU
 * thread busy and delays the main loop that feeds the UART (one byte per iteration), which
 * made each PIL exchange several times slower. */
uint8_t uart_getc(void) {
    while (!(UART_STATE & UART_STATE_RXFULL)) {
        __asm__ volatile("wfi" ::: "memory");
    }
    uint8_t c = (uint8_t)UART_DATA;
    UART_INTCLEAR = UART_INT_RX;
    NVIC_ICPR0 = 1u << UART0_RX_IRQ;
    return c;
}

void systick_start(void) {
    SYST_RVR = SYSTICK_MASK;
    SYST_CVR = 0;
    /* ENABLE, CLKSOURCE = processor clock, no interrupt. */
    SYST_CSR = 0x5u;
}
