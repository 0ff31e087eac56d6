/*
 * board_host.h - the board for host builds: flash kept in a file (so that
 * a test can cut power, restart the device and look at what survived),
 * with NOR semantics, and fault injection.
 */
#ifndef FW_BOARD_HOST_H
#define FW_BOARD_HOST_H

#include <stdio.h>

#include "board.h"

typedef struct {
    FILE *f;
    long write_budget; /* bytes that may still be written; -1: no limit */
    int dead;          /* power lost: every later flash call fails */
} fw_host_flash;

/* Open the flash file of `size` bytes, creating it erased if it does not
 * exist.  0; -1 if it cannot be opened; -2 if it exists with another size
 * (it is left untouched). */
int fw_host_board_open(fw_board *b, fw_host_flash *fl, const char *path, uint32_t size,
                       uint32_t sector);
void fw_host_board_close(fw_host_flash *fl);

#endif
