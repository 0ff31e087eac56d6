/*
 * rc_model.h - the adaptive binary context model and the range decoder.
 *
 * Probabilities are 15-bit estimates of P(bit = 0) that adapt fast while a
 * context is young (rate 1/2, 1/4, ... as its count grows) and settle at a
 * rate of 1/16 (measured better than 1/32 for these short streams).  The
 * range coder is the carry-less-decoder / cache-encoder
 * design of LZMA; the decoder normalises *before* each symbol so that it can
 * stop, and resume, exactly between two symbols when its input runs out.
 * Shared by the encoder (model only) and the decoder.
 */
#ifndef SGI_RC_MODEL_H
#define SGI_RC_MODEL_H

#include <stdint.h>

#define SGI_PROB_BITS 15
#define SGI_RC_TOP (1u << 24)
#define SGI_RC_INIT_BYTES 4 /* bytes the decoder reads before the first symbol */

typedef struct {
    uint16_t p; /* P(0) in units of 2^-15 */
    uint8_t n;  /* symbols seen, saturating */
} sgi_ctx;

static inline void sgi_ctx_init(sgi_ctx *c)
{
    c->p = 1u << (SGI_PROB_BITS - 1);
    c->n = 0;
}

static inline void sgi_ctx_update(sgi_ctx *c, int bit)
{
    /* shift = floor(log2(n + 2)), capped at 4 */
    static const uint8_t rate[31] = {1, 1, 2, 2, 2, 2, 3, 3, 3, 3, 3, 3, 3, 3, 4, 4,
                                     4, 4, 4, 4, 4, 4, 4, 4, 4, 4, 4, 4, 4, 4, 4};
    unsigned sh = rate[c->n];
    if (c->n < 30)
        c->n++;
    if (bit)
        c->p = (uint16_t)(c->p - (c->p >> sh));
    else
        c->p = (uint16_t)(c->p + (((1u << SGI_PROB_BITS) - c->p) >> sh));
}

typedef struct {
    uint32_t range;
    uint32_t code;
    uint8_t init_left; /* bytes still to read before the first symbol */
} sgi_rc_dec;

static inline void sgi_rc_dec_init(sgi_rc_dec *rc)
{
    rc->range = 0xFFFFFFFFu;
    rc->code = 0;
    rc->init_left = SGI_RC_INIT_BYTES;
}

/* Decode one bit from *in (up to end): 0 or 1, or -1 when a byte is needed
 * and none is left; the state then stays valid for a later call. */
static inline int sgi_rc_dec_bit(sgi_rc_dec *rc, sgi_ctx *c, const uint8_t **in,
                                 const uint8_t *end)
{
    while (rc->init_left) {
        if (*in == end)
            return -1;
        rc->code = (rc->code << 8) | *(*in)++;
        rc->init_left--;
    }
    while (rc->range < SGI_RC_TOP) {
        if (*in == end)
            return -1;
        rc->code = (rc->code << 8) | *(*in)++;
        rc->range <<= 8;
    }
    uint32_t bound = (rc->range >> SGI_PROB_BITS) * c->p;
    int bit;
    if (rc->code < bound) {
        rc->range = bound;
        bit = 0;
    } else {
        rc->code -= bound;
        rc->range -= bound;
        bit = 1;
    }
    sgi_ctx_update(c, bit);
    return bit;
}

#endif
