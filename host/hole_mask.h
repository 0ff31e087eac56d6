/*
 * hole_mask.h - which samples of a part's geometry image lie in the
 * patches that closed its holes (sgi_mesh_parts), as the mask a version 4
 * stream carries (docs/FORMAT.md, 6.2).
 *
 * A sample that the parametrization puts in a patch face is in a hole
 * unless it lies within a sample spacing of the hole's rim (so that the
 * decoded boundary reaches the rim); where a patch lies on the surface
 * itself (the flat patch of a flat open sheet), its place says nothing,
 * and its face does.  The sample nearest each patch's centre is in its
 * hole too, so that no hole is lost, however small.  The triangles of the decoded grid that touch a hole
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
 * remeshed), whose samples lie in p's mesh faces face[n * n]: a sample in
 * a patch face, unless within `keep` sample spacings of the rim.  (Without
 * faces, NULL, a sample is in a hole when it lies more than half a spacing
 * from the part's own faces: a patch on the surface is then kept.)
 * Returns 0, or -1 when out of memory. */
int sgi_hole_mask(const sgi_mesh_part *p, const float *xyz, const int *face, int n, double keep,
                  uint8_t *hole, sgi_hole_mask_stats *st);

/* The `keep` for a part coded in `share` bytes: how much patch beyond the
 * rim its decode wants (a coarse decode falls short of the rim) */
double sgi_rim_keep(size_t share);

/* Boundary loops and pieces of the n x n grid's surface with the hole
 * samples' triangles dropped (hole may be NULL: none).  Returns 0, or -1
 * when out of memory. */
int sgi_grid_surface_counts(const uint8_t *hole, int n, int *loops, int *pieces);

#endif
