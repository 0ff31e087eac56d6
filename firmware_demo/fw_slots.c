/* fw_slots.c - the two stream slots in flash: layout, begin and commit
 * records. */
#include "fw_slots.h"

#include "sgi_decoder.h"

/* the records in a slot's first sector */
#define RECORD_MAGIC 0x53494753u /* "SGIS" */
#define RECORD_SIZE 20
#define BEGIN_MAGIC 0x42494753u /* "SGIB" */
#define BEGIN_AT 32
#define BEGIN_SIZE 16
#define CHUNK 256

uint32_t fw_slot_base(const fw_board *b, int i)
{
    uint32_t half = (b->flash_size / 2) & ~(b->sector_size - 1);
    return (uint32_t)i * half;
}

uint32_t fw_slot_data(const fw_board *b, int i)
{
    return fw_slot_base(b, i) + b->sector_size;
}

uint32_t fw_slot_capacity(const fw_board *b)
{
    return fw_slot_base(b, 1) - b->sector_size;
}

int fw_flash_crc(const fw_board *b, uint32_t addr, uint32_t len, uint32_t *crc, uint32_t *own)
{
    uint8_t buf[CHUNK];
    uint32_t c = 0, o = 0;
    for (uint32_t off = 0; off < len; off += CHUNK) {
        uint32_t n = len - off < CHUNK ? len - off : CHUNK;
        if (b->flash_read(b->ctx, addr + off, buf, n) != 0)
            return -1;
        c = sgi_crc32(c, buf, n);
        if (own)
            o = sgi_stream_crc(o, buf, n, off);
    }
    *crc = c;
    if (own)
        *own = o;
    return 0;
}

void fw_slot_load(fw_state *fw, int i)
{
    const fw_board *b = fw->board;
    uint8_t r[RECORD_SIZE];
    fw_slot *s = &fw->slot[i];
    s->state = 0;
    s->seq = s->length = s->crc = 0;
    if (b->flash_read(b->ctx, fw_slot_base(b, i), r, RECORD_SIZE) != 0)
        return;
    if (sgi_get32(r) != RECORD_MAGIC || sgi_get32(r + 16) != sgi_crc32(0, r, 16))
        return;
    uint32_t length = sgi_get32(r + 8), crc = sgi_get32(r + 12), data;
    if (length > fw_slot_capacity(b) ||
        fw_flash_crc(b, fw_slot_data(b, i), length, &data, NULL) != 0 || data != crc)
        return;
    s->state = 2;
    s->seq = sgi_get32(r + 4);
    s->length = length;
    s->crc = crc;
}

void fw_slots_pick_active(fw_state *fw)
{
    fw->active = -1;
    for (int i = 0; i < 2; i++)
        if (fw->slot[i].state == 2 && (fw->active < 0 || fw->slot[i].seq > fw->slot[fw->active].seq))
            fw->active = i;
}

int fw_slot_inactive(const fw_state *fw)
{
    return fw->active == 0 ? 1 : 0;
}

/* Bytes of a cut transfer that are surely in flash: up to (not
 * including) the last programmed byte, which a power cut may have left
 * half written.  Writing the same data again is harmless on NOR flash. */
static int written_prefix(const fw_board *b, uint32_t addr, uint32_t len, uint32_t *out)
{
    uint8_t buf[CHUNK];
    uint32_t last = 0;
    for (uint32_t off = 0; off < len; off += CHUNK) {
        uint32_t n = len - off < CHUNK ? len - off : CHUNK;
        if (b->flash_read(b->ctx, addr + off, buf, n) != 0)
            return -1;
        for (uint32_t i = 0; i < n; i++)
            if (buf[i] != 0xFF)
                last = off + i;
    }
    *out = last;
    return 0;
}

void fw_slot_recover(fw_state *fw)
{
    const fw_board *b = fw->board;
    int t = fw_slot_inactive(fw);
    uint8_t r[BEGIN_SIZE];
    if (fw->slot[t].state == 2 || b->flash_read(b->ctx, fw_slot_base(b, t) + BEGIN_AT, r, BEGIN_SIZE) != 0)
        return;
    uint32_t length = sgi_get32(r + 4), crc = sgi_get32(r + 8), got;
    if (sgi_get32(r) != BEGIN_MAGIC || sgi_get32(r + 12) != sgi_crc32(0, r, 12) ||
        length > fw_slot_capacity(b) || written_prefix(b, fw_slot_data(b, t), length, &got) != 0)
        return;
    /* every byte there (the CRC the transfer announced holds): complete,
     * waiting only for ACTIVATE (a stream may end in 0xFF bytes, which
     * the prefix cannot tell from erased flash) */
    uint32_t data;
    if (fw_flash_crc(b, fw_slot_data(b, t), length, &data, NULL) == 0 && data == crc)
        got = length;
    fw->slot[t].state = 1;
    fw->target = t;
    fw->want_length = length;
    fw->want_crc = crc;
    fw->received = got;
}

int fw_slot_erase(fw_state *fw, int i, uint32_t data_bytes)
{
    const fw_board *b = fw->board;
    uint32_t span = b->sector_size + ((data_bytes + b->sector_size - 1) & ~(b->sector_size - 1));
    return b->flash_erase(b->ctx, fw_slot_base(b, i), span);
}

int fw_slot_write_begin(const fw_board *b, int t, uint32_t length, uint32_t crc)
{
    uint8_t r[BEGIN_SIZE];
    sgi_put32(r, BEGIN_MAGIC);
    sgi_put32(r + 4, length);
    sgi_put32(r + 8, crc);
    sgi_put32(r + 12, sgi_crc32(0, r, 12));
    return b->flash_write(b->ctx, fw_slot_base(b, t) + BEGIN_AT, r, BEGIN_SIZE) != 0 ? -1 : 0;
}

void fw_slot_forget_begin(const fw_board *b, int t)
{
    static const uint8_t zero[4] = {0, 0, 0, 0};
    (void)b->flash_write(b->ctx, fw_slot_base(b, t) + BEGIN_AT, zero, 4);
}

int fw_slot_commit(fw_state *fw, int t, uint32_t length, uint32_t crc)
{
    const fw_board *b = fw->board;
    uint32_t seq = 1;
    for (int i = 0; i < 2; i++)
        if (fw->slot[i].state == 2 && fw->slot[i].seq >= seq)
            seq = fw->slot[i].seq + 1;
    uint8_t r[RECORD_SIZE];
    sgi_put32(r, RECORD_MAGIC);
    sgi_put32(r + 4, seq);
    sgi_put32(r + 8, length);
    sgi_put32(r + 12, crc);
    sgi_put32(r + 16, sgi_crc32(0, r, 16));
    if (b->flash_write(b->ctx, fw_slot_base(b, t), r, RECORD_SIZE) != 0)
        return -1;
    fw_slot_load(fw, t); /* read back: the commit counts only if it reads true */
    return fw->slot[t].state == 2 ? 0 : -1;
}
