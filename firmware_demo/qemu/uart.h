/*
 * uart.h - UART0 of QEMU mps2-an386 (an ARM CMSDK APB UART), polled: the
 * device's link to the host in serve mode (the USB emulator on the other
 * end of QEMU's -serial).
 */
#ifndef FW_UART_H
#define FW_UART_H

#include <stdint.h>

void uart_init(void);
uint8_t uart_getc(void); /* waits for a byte */
void uart_putc(uint8_t c);

#endif
