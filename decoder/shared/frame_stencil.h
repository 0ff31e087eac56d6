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

#include "sgi_format.h"

typedef struct {
    signed char row[2][4]; /* two pairs {ax, ay, bx, by} */
    signed char col[2][4];
} sgi_frame_stencil;

/* indexed by band - 1 (HL, LH, HH); a zero pair repeats the first */
static const sgi_frame_stencil sgi_frame_stencils[3] = {
    /* HL: odd column, even row */
    {{{1, 0, -1, 0}, {1, 0, -1, 0}}, {{-1, 2, -1, -2}, {1, 2, 1, -2}}},
    /* LH: even column, odd row */
    {{{2, -1, -2, -1}, {2, 1, -2, 1}}, {{0, 1, 0, -1}, {0, 1, 0, -1}}},
    /* HH: odd column, odd row */
    {{{1, -1, -1, -1}, {1, 1, -1, 1}}, {{-1, 1, -1, -1}, {1, 1, 1, -1}}},
};

#endif
