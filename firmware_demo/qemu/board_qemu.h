/*
 * board_qemu.h - the firmware's board on the emulated Cortex-M4 (QEMU
 * mps2-an386): NOR flash kept in a RAM array (and, serving, in a host
 * file), the SysTick cycle counter (startup.c) and semihosting for the log
 * and the files.
 */
#ifndef FW_BOARD_QEMU_H
#define FW_BOARD_QEMU_H

#include <stdint.h>

#include "board.h"

const fw_board *board_qemu(void);

/* Keep the flash in the host file `path` (as big as the flash, 16 KiB to
 * 1 MiB, made by the USB emulator): loaded now, every write and erase
 * written through, so that it persists across QEMU runs.  powercut >= 0:
 * the power fails (QEMU exits with status 3) once that many more bytes
 * are written, after writing the ones that fit.  0, or -1. */
int board_qemu_persist(const char *path, long powercut);

/* the cycle counter (startup.c) */
void cycles_start(void);
uint32_t cycles_now(void);

#endif
