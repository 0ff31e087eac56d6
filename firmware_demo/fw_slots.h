/*
 * fw_slots.h - the two stream slots in flash.
 *
 * The flash is two halves, one slot each.  A slot's first sector holds its
 * records: the commit record at 0 (written last: it makes the slot valid,
 * with a sequence number one above the other valid slot's) and the begin
 * record (written when a transfer starts, so that one cut by a power loss
 * can resume after the restart); the stream follows in the next sectors.
 * A slot is valid while its commit record checks and its data still
 * matches the CRC the record holds; the valid slot with the higher
 * sequence number is active, and a new transfer always goes to the other.
 */
#ifndef FW_SLOTS_H
#define FW_SLOTS_H

#include <stdint.h>

#include "fw_core.h"

uint32_t fw_slot_base(const fw_board *b, int i); /* first byte of slot i (its records) */
uint32_t fw_slot_data(const fw_board *b, int i); /* first byte of its stream */

/* CRC-32 of len bytes of flash at addr; with `own`, also the stream's own
 * CRC (sgi_stream_crc).  -1 on a read error. */
int fw_flash_crc(const fw_board *b, uint32_t addr, uint32_t len, uint32_t *crc, uint32_t *own);

/* Read slot i's commit record into fw->slot[i] (empty unless valid). */
void fw_slot_load(fw_state *fw, int i);
/* fw->active: the valid slot with the higher sequence number, or -1. */
void fw_slots_pick_active(fw_state *fw);
/* the slot a new transfer goes to: never the active one */
int fw_slot_inactive(const fw_state *fw);
/* After a restart: a begin record without a commit in the slot a new
 * transfer would use is a transfer to resume (fw->target and the bytes
 * that surely reached the flash; all of them when the announced CRC holds,
 * so that a transfer sent whole activates after the restart). */
void fw_slot_recover(fw_state *fw);

/* Erase slot i: its records and data_bytes of stream.  0, or -1. */
int fw_slot_erase(fw_state *fw, int i, uint32_t data_bytes);
/* Write slot t's begin record.  0, or -1. */
int fw_slot_write_begin(const fw_board *b, int t, uint32_t length, uint32_t crc);
/* Clear slot t's begin record, so that a restart does not resume it. */
void fw_slot_forget_begin(const fw_board *b, int t);
/* Write slot t's commit record (length, CRC, the next sequence number) and
 * read it back: 0 once the slot is valid, -1 if the flash failed. */
int fw_slot_commit(fw_state *fw, int t, uint32_t length, uint32_t crc);

#endif
