/*
 * boundary.h - the boundary constraints of a level grid (decoder side).
 *
 * Every boundary sample has twins that stand for the same point of the
 * sphere (include/sgi_grid.h).  Copies are filled from their canonical twin
 * after decoding, and after each inverse level twins are averaged so that
 * the next level's frames and predictions, and the final mesh, see one
 * value: no cracks.
 */
#ifndef SGI_BOUNDARY_H
#define SGI_BOUNDARY_H

#include <stdint.h>

/* Fill every boundary copy of the m x m level grid from its canonical twin. */
void sgi_boundary_fill_copies(int32_t *img, uint32_t n, uint32_t stride, uint32_t m);

/* Replace every twin set on the boundary by its average. */
void sgi_boundary_average(int32_t *img, uint32_t n, uint32_t stride, uint32_t m);

#endif
