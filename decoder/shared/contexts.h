/*
 * contexts.h - the adaptive binary context model, and the constants of the
 * range coder that codes with it: shared by the encoder and the decoder,
 * which must agree on them bit for bit.
 *
 * Probabilities are 15-bit estimates of P(bit = 0) that adapt fast while a
 * context is young (rate 1/2, 1/4, ... as its count grows) and settle at a
 * rate of 1/16 (measured better than 1/32 for these short streams).  The
 * range coder is the carry-less-decoder / cache-encoder design of LZMA
 * (encoder/range_coder.c, decoder/range_coder.h).
 */
#ifndef SGI_CONTEXTS_H
#define SGI_CONTEXTS_H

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

/* the adaptation shift of c's next update, its count stepped */
static inline unsigned sgi_ctx_step(sgi_ctx *c)
{
    /* shift = floor(log2(n + 2)), capped at 4 */
    static const uint8_t rate[31] = {1, 1, 2, 2, 2, 2, 3, 3, 3, 3, 3, 3, 3, 3, 4, 4,
                                     4, 4, 4, 4, 4, 4, 4, 4, 4, 4, 4, 4, 4, 4, 4};
    unsigned sh = rate[c->n];
    if (c->n < 30)
        c->n++;
    return sh;
}

static inline void sgi_ctx_update(sgi_ctx *c, int bit)
{
    unsigned sh = sgi_ctx_step(c);
    if (bit)
        c->p = (uint16_t)(c->p - (c->p >> sh));
    else
        c->p = (uint16_t)(c->p + (((1u << SGI_PROB_BITS) - c->p) >> sh));
}

/* The same without a branch on the bit, for bits a branch would guess
 * wrong half the time: p - (p >> sh) for a 1, p + ((2^15 - p) >> sh) for a 0. */
static inline void sgi_ctx_update_even(sgi_ctx *c, int bit)
{
    unsigned sh = sgi_ctx_step(c);
    uint32_t p = c->p, one = 0u - (uint32_t)bit; /* all ones for a 1 */
    uint32_t d = ((p & one) | (((1u << SGI_PROB_BITS) - p) & ~one)) >> sh;
    c->p = (uint16_t)(p + ((d ^ one) - one));
}

#endif
