/* range_coder.c - LZMA-style range encoder with carry cache. */
#include "range_coder.h"

#include <stdlib.h>

void sgi_rc_enc_init(sgi_rc_enc *rc)
{
    rc->low = 0;
    rc->range = 0xFFFFFFFFu;
    rc->cache = 0;
    rc->cache_size = 1;
    rc->shifts = 0;
    rc->dropped = 0;
    rc->buf = NULL;
    rc->len = rc->cap = 0;
    rc->oom = 0;
}

static void put(sgi_rc_enc *rc, uint8_t b)
{
    if (!rc->dropped) { /* the first byte is always 0: not sent */
        rc->dropped = 1;
        return;
    }
    if (rc->len == rc->cap) {
        size_t cap = rc->cap ? rc->cap * 2 : 4096;
        uint8_t *nb = realloc(rc->buf, cap);
        if (!nb) {
            rc->oom = 1;
            return;
        }
        rc->buf = nb;
        rc->cap = cap;
    }
    rc->buf[rc->len++] = b;
}

static void shift_low(sgi_rc_enc *rc)
{
    if ((uint32_t)rc->low < 0xFF000000u || (rc->low >> 32) != 0) {
        uint8_t carry = (uint8_t)(rc->low >> 32);
        uint8_t temp = rc->cache;
        do {
            put(rc, (uint8_t)(temp + carry));
            temp = 0xFF;
        } while (--rc->cache_size != 0);
        rc->cache = (uint8_t)(rc->low >> 24);
    }
    rc->cache_size++;
    rc->low = (rc->low & 0x00FFFFFFu) << 8;
}

void sgi_rc_enc_bit(sgi_rc_enc *rc, sgi_ctx *c, int bit)
{
    uint32_t bound = (rc->range >> SGI_PROB_BITS) * c->p;
    if (!bit) {
        rc->range = bound;
    } else {
        rc->low += bound;
        rc->range -= bound;
    }
    sgi_ctx_update(c, bit);
    while (rc->range < SGI_RC_TOP) {
        rc->range <<= 8;
        rc->shifts++;
        shift_low(rc);
    }
}

void sgi_rc_enc_finish(sgi_rc_enc *rc)
{
    for (int i = 0; i < 5; i++)
        shift_low(rc);
}

void sgi_rc_enc_free(sgi_rc_enc *rc)
{
    free(rc->buf);
    rc->buf = NULL;
    rc->len = rc->cap = 0;
}
