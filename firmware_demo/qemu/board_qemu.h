/*
 * board_qemu.h - the firmware's board on the emulated Cortex-M4 (QEMU
 * mps2-an386): NOR flash kept in a RAM array, the SysTick cycle counter
 * (startup.c) and semihosting for the log.
 */
#ifndef FW_BOARD_QEMU_H
#define FW_BOARD_QEMU_H

#include <stdint.h>

#include "board.h"

const fw_board *board_qemu(void);

/* the cycle counter (startup.c) */
void cycles_start(void);
uint32_t cycles_now(void);

#endif
