/*
 * sgi_grid.h - the spherical boundary rules of a flat-octahedron geometry image.
 *
 * An m x m image (m = 2^k + 1) unfolds the sphere: one octahedron pole at the
 * centre, the other at the four corners.  Outside the square the image repeats
 * by 180-degree rotations about the boundary midpoints (Hoppe & Praun 2003,
 * section 4.1), with x the column and y the row:
 *
 *   I(-x, y)      = I(x, m-1-y)          I(x, -y)      = I(m-1-x, y)
 *   I(m-1+x, y)   = I(m-1-x, m-1-y)      I(x, m-1+y)   = I(m-1-x, m-1-y)
 *
 * On the boundary itself the rules are constraints: every boundary sample has
 * a twin it must equal.  Only one sample of each twin set is coded (the
 * "canonical" one: left half of the top and bottom rows, upper half of the
 * left and right columns); the others are copies.
 *
 * Shared by encoder and decoder; integer only, no state.
 */
#ifndef SGI_GRID_H
#define SGI_GRID_H

#include <stdint.h>

/* Map a lattice point that lies at most m-1 outside the square back inside. */
static inline void sgi_grid_extend(int m, int *x, int *y)
{
    int e = m - 1;
    if (*x < 0) {
        *x = -*x;
        *y = e - *y;
    } else if (*x > e) {
        *x = 2 * e - *x;
        *y = e - *y;
    }
    if (*y < 0) {
        *y = -*y;
        *x = e - *x;
    } else if (*y > e) {
        *y = 2 * e - *y;
        *x = e - *x;
    }
}

/* Non-zero when (x, y) is a boundary copy of another sample (not coded). */
static inline int sgi_grid_is_copy(int m, int x, int y)
{
    int e = m - 1, h = e / 2;
    if ((y == 0 || y == e) && x > h)
        return 1;
    if ((x == 0 || x == e) && y > h)
        return 1;
    return 0;
}

/* The canonical twin of a boundary sample (identity for other samples). */
static inline void sgi_grid_canonical(int m, int *x, int *y)
{
    int e = m - 1, h = e / 2;
    if ((*y == 0 || *y == e) && *x > h)
        *x = e - *x;
    if ((*x == 0 || *x == e) && *y > h)
        *y = e - *y;
}

/* Where the xyz triple of lattice point (x, y) of an m x m level grid
 * starts, in an n x n image of triples whose level samples sit `stride`
 * apart; a point outside the grid (at most m-1 out) is read through the
 * boundary rules. */
static inline uint32_t sgi_grid_index(uint32_t n, uint32_t stride, uint32_t m, int x, int y)
{
    if ((unsigned)x >= m || (unsigned)y >= m) /* only outside the grid do the rules apply */
        sgi_grid_extend((int)m, &x, &y);
    return (((uint32_t)y * stride) * n + (uint32_t)x * stride) * 3u;
}

/* The triangulation of the image (the decoder's mesh): cell (x, y)-(x+1, y+1)
 * is split along the octahedron's edges, "/" (from (x+1, y) to (x, y+1)) in
 * the upper-left and lower-right quadrants and "\" in the other two. */
static inline int sgi_grid_cell_slash(int m, int x, int y)
{
    int h = (m - 1) / 2;
    return (x < h) == (y < h);
}

#endif
