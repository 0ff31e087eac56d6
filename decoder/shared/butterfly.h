/*
 * butterfly.h - lifted Butterfly spherical wavelets on the octahedron
 * geometry image (Hoppe & Praun 2003, section 4.1; Schroeder & Sweldens
 * 1995), in integers, both directions.
 *
 * The level grid (m x m samples at `stride` in an n x n image of xyz int32
 * triples) is the octahedron subdivided: its samples are the vertices, its
 * even samples (both coordinates even) the coarser level's.  Two samples are
 * neighbours if 4-adjacent or linked by the diagonal of their cell: "/" in
 * the upper-left and lower-right quadrants, "\" in the other two, checked at
 * the cell's centre.  Outside the square the boundary rules (sgi_grid.h)
 * continue the lattice, and the quadrants continue as a checkerboard.
 *
 * Each odd sample is the midpoint of a coarse edge (a, b).  Predict, with
 * c, d the vertices opposite the edge and e..h the four wing vertices:
 *   d_o = x_o - floor((8(a + b) + 2(c + d) - (e + f + g + h) + 8) / 16)
 * then update every even sample from its odd neighbours (6, or 4 at the
 * octahedron's vertices), w = 2 (valence 6) or 3 (valence 4):
 *   s_v = x_v + floor((w * sum d + 8) / 16)
 * so that coarse levels keep the mean (a vanishing moment).  Integer steps:
 * the inverse undoes them exactly (on values that do not saturate).
 */
#ifndef SGI_BUTTERFLY_H
#define SGI_BUTTERFLY_H

#include <stdint.h>

#include "ivec.h"

/* One level, fine to coarse: odd samples become details, even ones the
 * coarser level. */
void sgi_bfly_forward(int32_t *img, uint32_t n, uint32_t stride, uint32_t m);

/* One level, coarse to fine: the exact inverse of sgi_bfly_forward. */
void sgi_bfly_inverse(int32_t *img, uint32_t n, uint32_t stride, uint32_t m);

/* The local frame of odd sample (x, y) of the level grid, from its even
 * neighbours: N the (1,4,1,1,4,1)-weighted normal of the six faces of its
 * Butterfly stencil, Y = unit(N x row), X = Y x N, with the row direction
 * as for the image wavelets (frame_stencil.h).  Rows X, Y, N in Q14. */
void sgi_bfly_frame(const int32_t *img, uint32_t n, uint32_t stride, uint32_t m, int x, int y,
                    sgi_ivec f[3]);

#endif
