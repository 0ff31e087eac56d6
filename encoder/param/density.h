/*
 * density.h - where the geometry image should sample the surface more
 * densely: a sampling density per vertex, from the surface's curvature.
 *
 * A stretch-minimising parametrization spreads samples evenly by area.
 * A coder at a few kilobytes keeps only the image's coarse levels, and a
 * smooth patch between samples h apart misses a surface of curvature k by
 * about k h^2; the RMS error over the surface is least when the density
 * of samples (per unit area) grows like k^(2/3).  The parametrization
 * weights each face's stretch so that it gets that density (sphere_param.h):
 * limbs, ears and creases are sampled more finely, flat regions less.
 *
 * The curvature of a vertex is the normal's change per unit length along
 * its edges (area-weighted vertex normals), averaged over the edges and
 * then smoothed over the mesh, so that scanner noise does not count as
 * shape.  Densities are relative to the median vertex, which gets 1:
 * rho = clamp((k / k_median)^exponent, 1, SGI_DENSITY_MAX).
 */
#ifndef SGI_DENSITY_H
#define SGI_DENSITY_H

#include "sgi_mesh.h"

#define SGI_DENSITY_EXPONENT 0.667 /* the RMS-optimal 2/3, as sgi-encode prints it */
#define SGI_DENSITY_MAX 8.0   /* no vertex asks for more than this (creases) */
#define SGI_DENSITY_SMOOTHING 5 /* passes of neighbour averaging of the curvature */

/* rho[v] for every vertex of m, with the given exponent (0: all 1).
 * Returns 0, or -1 when out of memory. */
int sgi_sampling_density(const sgi_trimesh *m, double exponent, double *rho);

/*
 * The anisotropic alternative: the signal the stretch is taken of
 * (sphere_stretch.h) gets each vertex's normal, scaled by a length, beside
 * its point.  A density says only how many samples a place wants; the
 * normal says in which direction: a limb turns around its axis and not
 * along it.  The normals are the area-weighted ones, smoothed as the
 * curvature is, unit length times scale times R, R the radius of a sphere
 * of the mesh's area (so the weight does not depend on the mesh's size).
 */
/* with the density and the default barrier (sgi_param_defaults), the
 * settings the CAD meshes keep: the largest scale that keeps fandisk's
 * image stretch efficiency over the floor of 0.76 that shows a surface
 * sampled everywhere (a larger one coded closer but left parts of the
 * surface undersampled) */
#define SGI_NORMAL_SCALE 0.1

/* n[3 v] for every vertex of m.  Returns 0, or -1 when out of memory. */
int sgi_normal_field(const sgi_trimesh *m, double scale, double *n);

#endif
