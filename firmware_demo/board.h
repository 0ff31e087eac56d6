/*
 * board.h - what the firmware core needs from a board: flash storage,
 * a cycle counter and a log.  The Cortex-M build (board_qemu.c) and the
 * host build inside the USB device emulator (board_host.c) implement it.
 *
 * Flash is NOR-like: erase sets a sector to 0xFF, a write can only clear
 * bits.  All calls return 0 on success.
 */
#ifndef FW_BOARD_H
#define FW_BOARD_H

#include <stdint.h>

typedef struct fw_board {
    void *ctx;
    uint32_t flash_size;  /* bytes */
    uint32_t sector_size; /* erase unit, a power of two */
    int (*flash_read)(void *ctx, uint32_t addr, void *buf, uint32_t len);
    int (*flash_write)(void *ctx, uint32_t addr, const void *buf, uint32_t len);
    int (*flash_erase)(void *ctx, uint32_t addr, uint32_t len); /* whole sectors */
    uint32_t (*cycles)(void *ctx);
    void (*log)(void *ctx, const char *msg);
} fw_board;

#endif
