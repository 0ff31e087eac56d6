/*
 * grid_twins.h - the boundary twins of an image on the flat octahedron
 * grid made copies of their canonical samples.
 *
 * The grid's border folds onto itself (sgi_grid.h): each sample there has
 * twins, and the image is one surface only if twins hold the same value
 * exactly.  Whatever fills an image (the remesher, the grid-to-sphere map,
 * the reprojection, a mesh's vertex numbering) fills the canonical samples
 * and then copies them here.
 */
#ifndef SGI_GRID_TWINS_H
#define SGI_GRID_TWINS_H

#include <stddef.h>

/* data: n x n samples of `size` bytes each, row by row; every twin
 * (sgi_grid_is_copy) takes its canonical sample's bytes */
void sgi_grid_copy_twins(void *data, int n, size_t size);

#endif
