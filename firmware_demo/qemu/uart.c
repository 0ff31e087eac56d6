/* uart.c - polled CMSDK APB UART0 at 0x40004000. */
#include "uart.h"

#define UART0 0x40004000u
#define DATA (*(volatile uint32_t *)(UART0 + 0x0))
#define STATE (*(volatile uint32_t *)(UART0 + 0x4)) /* bit 0 TX full, bit 1 RX full */
#define CTRL (*(volatile uint32_t *)(UART0 + 0x8))  /* bit 0 TX enable, bit 1 RX enable */
#define BAUDDIV (*(volatile uint32_t *)(UART0 + 0x10))

void uart_init(void)
{
    BAUDDIV = 16; /* the smallest the UART takes; QEMU does not pace it */
    CTRL = 3;
}

uint8_t uart_getc(void)
{
    while (!(STATE & 2u))
        ;
    return (uint8_t)DATA;
}

void uart_putc(uint8_t c)
{
    while (STATE & 1u)
        ;
    DATA = c;
}
