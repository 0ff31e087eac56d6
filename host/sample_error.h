/*
 * sample_error.h - where a geometry image leaves the surface it stands for.
 *
 * Every sample gets the largest distance to the reference surface of the
 * sample itself and of the centroids of the image triangles around it
 * (the decoder's triangulation).  The samples of a full-precision remesh
 * lie on the surface, so its error shows up only between them, where its
 * triangles cut across detail the grid is too coarse for; for a decoded
 * image both count.
 */
#ifndef SGI_SAMPLE_ERROR_H
#define SGI_SAMPLE_ERROR_H

#include "gim.h"
#include "sgi_mesh.h"

/* err[y n + x] for every sample of g (n x n).  Returns 0, or -1 when out
 * of memory. */
int sgi_sample_errors(const sgi_trimesh *ref, const gim *g, double *err);

#endif
