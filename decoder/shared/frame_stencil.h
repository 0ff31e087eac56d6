/*
 * frame_stencil.h - where a detail sample's local frame comes from.
 *
 * Hoppe & Praun 2003, section 4.2: the row and column directions of a detail
 * sample are differences of its even (coarse-level) neighbours; on an odd
 * row or column the two adjacent even lines are averaged (here summed: only
 * the direction matters).  Normal = row x column, X = column x normal,
 * Y = normal x X.  Each direction is a sum of (a - b) over two point pairs,
 * given as level-grid offsets; shared by encoder and decoder.
 */
#ifndef SGI_FRAME_STENCIL_H
#define SGI_FRAME_STENCIL_H

#include "inline.h"
#include "ivec.h"
#include "sgi_format.h"
#include "sgi_grid.h"

typedef struct {
    signed char row[2][4]; /* two pairs {ax, ay, bx, by} */
    signed char col[2][4];
} sgi_frame_stencil;

/* indexed by band - 1 (HL, LH, HH), which sgi_frame_kind gives; a zero
 * pair repeats the first */
static const sgi_frame_stencil sgi_frame_stencils[3] = {
    /* HL: odd column, even row */
    {{{1, 0, -1, 0}, {1, 0, -1, 0}}, {{-1, 2, -1, -2}, {1, 2, 1, -2}}},
    /* LH: even column, odd row */
    {{{2, -1, -2, -1}, {2, 1, -2, 1}}, {{0, 1, 0, -1}, {0, 1, 0, -1}}},
    /* HH: odd column, odd row */
    {{{1, -1, -1, -1}, {1, 1, -1, 1}}, {{-1, 1, -1, -1}, {1, 1, 1, -1}}},
};

/* the band of odd sample (x, y) of a level grid, minus 1: 0 on a row edge
 * (HL), 1 on a column edge (LH), 2 in a cell (HH) */
static inline int sgi_frame_kind(int x, int y)
{
    return (x & 1) ? ((y & 1) ? 2 : 0) : 1;
}

/* the sum of (a - b) over a direction's two pairs of points around (x, y):
 * with inside set (every point within the grid: the pairs reach 2 samples)
 * plain offsets, otherwise through the boundary rules */
SGI_ALWAYS_INLINE sgi_ivec sgi_frame_direction(const int32_t *img, uint32_t n, uint32_t stride,
                                               uint32_t m, int x, int y, int inside,
                                               const signed char pairs[2][4])
{
    if (inside) {
        const int32_t *at = img + ((uint32_t)y * stride * n + (uint32_t)x * stride) * 3u;
        int32_t dx = (int32_t)(stride * 3u), dy = (int32_t)(stride * n * 3u);
        return sgi_ivec_diff2(at + pairs[0][0] * dx + pairs[0][1] * dy,
                              at + pairs[0][2] * dx + pairs[0][3] * dy,
                              at + pairs[1][0] * dx + pairs[1][1] * dy,
                              at + pairs[1][2] * dx + pairs[1][3] * dy);
    }
    return sgi_ivec_diff2(img + sgi_grid_index(n, stride, m, x + pairs[0][0], y + pairs[0][1]),
                          img + sgi_grid_index(n, stride, m, x + pairs[0][2], y + pairs[0][3]),
                          img + sgi_grid_index(n, stride, m, x + pairs[1][0], y + pairs[1][1]),
                          img + sgi_grid_index(n, stride, m, x + pairs[1][2], y + pairs[1][3]));
}

#endif
