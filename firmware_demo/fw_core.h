/*
 * fw_core.h - the firmware core: A/B bitstream slots in flash and the
 * command handler.  C99, no allocation; all state in fw_state, the decoder
 * buffer given by the board build.
 *
 * A new stream goes to the inactive slot; it becomes active only once it
 * is complete and its length, CRC and sgi header check, by writing the
 * slot's commit record last.  An interrupted transfer therefore never
 * touches the active stream, and at boot a slot without a valid commit
 * record (or whose data no longer matches it) is simply empty.
 */
#ifndef FW_CORE_H
#define FW_CORE_H

#include <stddef.h>
#include <stdint.h>

#include "board.h"
#include "fw_protocol.h"
#include "sgi_decoder.h"

typedef struct {
    uint8_t state;   /* 0 empty, 1 being written, 2 valid */
    uint32_t seq;    /* commit sequence: the higher valid slot is active */
    uint32_t length; /* stream bytes */
    uint32_t crc;    /* CRC-32 of the stream */
} fw_slot;

typedef struct {
    const fw_board *board;
    int32_t *ram;     /* decoder buffer */
    uint32_t ram_bytes;
    fw_slot slot[2];
    int active;       /* -1: none */
    /* the transfer into the inactive slot */
    int target;       /* -1: none */
    uint32_t want_length, want_crc, received;
    /* the last decode */
    int decoded;
    uint32_t image_bytes;
    sgi_decoder dec;
} fw_state;

/* Start: read both slots' commit records and pick the active stream. */
void fw_init(fw_state *fw, const fw_board *board, int32_t *ram, uint32_t ram_bytes);

/* Handle one request; writes the response into resp (capacity cap, at
 * least FW_RESP_HEADER + FW_MAX_PAYLOAD) and returns its length. */
size_t fw_handle(fw_state *fw, const uint8_t *req, size_t len, uint8_t *resp, size_t cap);

/* Slot capacity in bytes. */
uint32_t fw_slot_capacity(const fw_board *board);

#endif
