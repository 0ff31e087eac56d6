/*
 * hole_mask.h - which samples of a part's geometry image lie in the
 * patches that closed its holes (sgi_mesh_parts), as the mask a version 4
 * stream carries (docs/FORMAT.md, 6.2).
 *
 * A sample more than half a sample spacing from the part's own faces is in
 * a hole; so is the sample nearest each patch's centre, so that no hole is
 * lost, however small.  The triangles of the decoded grid that touch a hole
 * sample are dropped, so the mask is then grown until what is left is a
 * surface: one piece, with no vertex where two fans of triangles meet.
 */
#ifndef SGI_HOLE_MASK_H
#define SGI_HOLE_MASK_H

#include <stdint.h>

#include "sgi_mesh.h"

typedef struct {
    int holes;   /* boundary loops of the grid's surface once masked */
    long masked; /* hole samples */
} sgi_hole_mask_stats;

/* hole[n * n] for the n x n image xyz of part p (its closed mesh, as
 * remeshed).  Returns 0, or -1 when out of memory. */
int sgi_hole_mask(const sgi_mesh_part *p, const float *xyz, int n, uint8_t *hole,
                  sgi_hole_mask_stats *st);

/* Boundary loops and pieces of the n x n grid's surface with the hole
 * samples' triangles dropped (hole may be NULL: none).  Returns 0, or -1
 * when out of memory. */
int sgi_grid_surface_counts(const uint8_t *hole, int n, int *loops, int *pieces);

#endif
