/*
 * range_coder.h - the range decoder (the encoder's side is
 * encoder/range_coder.c).  It normalises *before* each symbol, so that it
 * can stop, and resume, exactly between two symbols when its input runs
 * out: a packet cut anywhere decodes every symbol whose bytes it holds.
 */
#ifndef SGI_DEC_RANGE_CODER_H
#define SGI_DEC_RANGE_CODER_H

#include <stdint.h>

#include "shared/contexts.h"
#include "shared/inline.h"

typedef struct {
    uint32_t range;
    uint32_t code;
    uint8_t init_left; /* bytes still to read before the first symbol */
} sgi_rc_dec;

/* range 0 until the first bytes are in: the one test of the range before
 * each symbol sends the decoder there too */
static inline void sgi_rc_dec_init(sgi_rc_dec *rc)
{
    rc->range = 0;
    rc->code = 0;
    rc->init_left = SGI_RC_INIT_BYTES;
}

/* Bring the range back over 2^24 from *in (up to end), the first bytes
 * first: 0 when a byte is needed and none is left; the state then stays
 * valid for a later call. */
static inline int sgi_rc_dec_refill(sgi_rc_dec *rc, const uint8_t **in, const uint8_t *end)
{
    while (rc->init_left) {
        if (*in == end)
            return 0;
        rc->code = (rc->code << 8) | *(*in)++;
        if (--rc->init_left == 0)
            rc->range = 0xFFFFFFFFu;
    }
    while (rc->range < SGI_RC_TOP) {
        if (*in == end)
            return 0;
        rc->code = (rc->code << 8) | *(*in)++;
        rc->range <<= 8;
    }
    return 1;
}

/* Decode one bit from *in (up to end): 0 or 1, or -1 when a byte is needed
 * and none is left; the state then stays valid for a later call. */
static inline int sgi_rc_dec_bit(sgi_rc_dec *rc, sgi_ctx *c, const uint8_t **in,
                                 const uint8_t *end)
{
    /* about once a byte of output */
    if (SGI_UNLIKELY(rc->range < SGI_RC_TOP) && !sgi_rc_dec_refill(rc, in, end))
        return -1;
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

/* The same bit without a branch on it (conditional moves), for bits as
 * good as random, where a predicted branch is wrong half the time: the
 * refinement bits and the signs. */
static inline int sgi_rc_dec_bit_even(sgi_rc_dec *rc, sgi_ctx *c, const uint8_t **in,
                                      const uint8_t *end)
{
    if (SGI_UNLIKELY(rc->range < SGI_RC_TOP) && !sgi_rc_dec_refill(rc, in, end))
        return -1;
    uint32_t bound = (rc->range >> SGI_PROB_BITS) * c->p;
    int bit = rc->code >= bound;
    uint32_t one = 0u - (uint32_t)bit; /* all ones for a 1 */
    rc->code -= bound & one;
    rc->range = (bound & ~one) | ((rc->range - bound) & one);
    sgi_ctx_update_even(c, bit);
    return bit;
}

#endif
