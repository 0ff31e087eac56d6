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

#define SGI_MASK_ROW_BYTES ((1u << SGI_MAX_GRID_LOG2) / 8u + 1u) /* 1025 bits */
#define SGI_MASK_CONTEXTS 64

typedef struct {
    uint8_t row[3][SGI_MASK_ROW_BYTES]; /* row y in slot y % 3 */
    sgi_ctx ctx[SGI_MASK_CONTEXTS];
} sgi_mask_model;

static inline void sgi_mask_model_init(sgi_mask_model *mm)
{
    for (unsigned i = 0; i < SGI_MASK_CONTEXTS; i++)
        sgi_ctx_init(&mm->ctx[i]);
}

/* Start row y: its slot forgets row y - 3. */
static inline void sgi_mask_row_start(sgi_mask_model *mm, uint32_t y)
{
    uint8_t *r = mm->row[y % 3u];
    for (unsigned i = 0; i < SGI_MASK_ROW_BYTES; i++)
        r[i] = 0;
}

/* bit (x, y) of a w-wide mask, 0 outside it or above row 0 */
static inline unsigned sgi_mask_get(const sgi_mask_model *mm, int32_t x, int32_t y, uint32_t w)
{
    if (x < 0 || y < 0 || (uint32_t)x >= w)
        return 0;
    return (mm->row[(uint32_t)y % 3u][(uint32_t)x >> 3] >> ((uint32_t)x & 7u)) & 1u;
}

static inline void sgi_mask_set(sgi_mask_model *mm, uint32_t x, uint32_t y)
{
    mm->row[y % 3u][x >> 3] = (uint8_t)(mm->row[y % 3u][x >> 3] | 1u << (x & 7u));
}

/* the context of bit (x, y): W, WW, NW, N, NE, NN */
static inline sgi_ctx *sgi_mask_context(sgi_mask_model *mm, uint32_t x, uint32_t y, uint32_t w)
{
    int32_t X = (int32_t)x, Y = (int32_t)y;
    unsigned c = sgi_mask_get(mm, X - 1, Y, w) | sgi_mask_get(mm, X - 2, Y, w) << 1 |
                 sgi_mask_get(mm, X - 1, Y - 1, w) << 2 | sgi_mask_get(mm, X, Y - 1, w) << 3 |
                 sgi_mask_get(mm, X + 1, Y - 1, w) << 4 | sgi_mask_get(mm, X, Y - 2, w) << 5;
    return &mm->ctx[c];
}

#endif
