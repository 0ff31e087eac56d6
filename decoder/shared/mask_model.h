/*
 * mask_model.h - the context model of the hole mask (docs/FORMAT.md, 6.2),
 * shared by its coder (encoder/mask_coder.c) and its decoder
 * (decoder/mask.c), which must agree on it bit for bit.
 *
 * The mask is a binary image, one bit a sample of a (2^m+1)^2 grid, coded
 * in raster order as JBIG codes a page: each bit with an adaptive context
 * chosen by six bits already coded around it (two to its left, three on
 * the row above, one two rows up).  Holes are a few blobs, so nearly every
 * bit repeats its neighbours and costs a small fraction of a bit.
 */
#ifndef SGI_MASK_MODEL_H
#define SGI_MASK_MODEL_H

#include <stdint.h>

#include "contexts.h"
#include "sgi_format.h"

/* rows of up to 1025 bits and two blank ones either side, so that no
 * neighbour needs a bounds check */
#define SGI_MASK_ROW_BYTES (((1u << SGI_MAX_GRID_LOG2) + 1u + 4u + 7u) / 8u)
#define SGI_MASK_CONTEXTS 64

typedef struct {
    uint8_t row[3][SGI_MASK_ROW_BYTES]; /* row y in slot y % 3, bit x at x + 2 */
    sgi_ctx ctx[SGI_MASK_CONTEXTS];
} sgi_mask_model;

/* Start row y: its slot forgets row y - 3 (all three at row 0). */
static inline void sgi_mask_row_start(sgi_mask_model *mm, uint32_t y)
{
    uint8_t *r = mm->row[y ? y % 3u : 0];
    for (unsigned i = 0; i < (y ? 1u : 3u) * SGI_MASK_ROW_BYTES; i++)
        r[i] = 0;
    if (y == 0)
        for (unsigned i = 0; i < SGI_MASK_CONTEXTS; i++)
            sgi_ctx_init(&mm->ctx[i]);
}

/* bit at position i of the row of slot r */
static inline unsigned sgi_mask_bit(const sgi_mask_model *mm, uint32_t r, uint32_t i)
{
    return (mm->row[r][i >> 3] >> (i & 7u)) & 1u;
}

static inline void sgi_mask_set(sgi_mask_model *mm, uint32_t x, uint32_t y)
{
    uint32_t i = x + 2u;
    mm->row[y % 3u][i >> 3] = (uint8_t)(mm->row[y % 3u][i >> 3] | 1u << (i & 7u));
}

/* the context of bit (x, y): W, WW, NW, N, NE, NN (0 outside the mask) */
static inline sgi_ctx *sgi_mask_context(sgi_mask_model *mm, uint32_t x, uint32_t y)
{
    uint32_t r = y % 3u, up = (y + 2u) % 3u, up2 = (y + 1u) % 3u, i = x + 2u;
    unsigned c = sgi_mask_bit(mm, r, i - 1u) | sgi_mask_bit(mm, r, i - 2u) << 1 |
                 sgi_mask_bit(mm, up, i - 1u) << 2 | sgi_mask_bit(mm, up, i) << 3 |
                 sgi_mask_bit(mm, up, i + 1u) << 4 | sgi_mask_bit(mm, up2, i) << 5;
    return &mm->ctx[c];
}

#endif
