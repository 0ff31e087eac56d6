/*
 * orient.h - where on the shape the geometry image's seams and cone points
 * fall: the rotation of the spherical parametrization under the grid.
 *
 * The grid-to-sphere map distorts most near the octahedron's vertices (the
 * four cone points at the edge midpoints of the flat octahedron), and the
 * spherical map compresses some parts of the shape more than others; how
 * the two line up decides how evenly the image samples the surface.  Any
 * rotation of the sphere is as good a spherical map as any other, so the
 * encoder rotates it to the orientation whose geometry image has the best
 * stretch efficiency (gim_stretch.h): quasi-uniform rotations scored on a
 * 65 x 65 image, the best few refined by a pattern search on 129 x 129.
 * Rotations of nearly equal efficiency can code a shape differently, so
 * the search returns its best few for the encoder to code and compare.
 */
#ifndef SGI_ORIENT_H
#define SGI_ORIENT_H

#include "sphere_locate.h"

typedef struct {
    double before, after; /* efficiency on the 129 x 129 image, unrotated and rotated */
    int evaluations;      /* images scored */
} sgi_orient_stats;

#define SGI_ORIENT_MAX 3     /* rotations refined, so the most a search can return */
#define SGI_ORIENT_SAME 0.05 /* rotations closer than this (radians) count as one */

/* The k (1..SGI_ORIENT_MAX) best distinct rotations R[i] (row-major, best
 * first) for the n x n grid whose sample (x, y) lies in direction
 * dir[3 (y n + x) ..] on the sphere: under R[i], sample s is taken at
 * R[i] s, and the 129 x 129 image has efficiency eff[i].  Returns how many
 * were found (at least 1), or -1 (out of memory, or a point could not be
 * located). */
int sgi_orient_sphere(sgi_locator *L, const double *dir, int n, int k, double (*R)[9], double *eff,
                      sgi_orient_stats *st);

/* Add rotation C of efficiency e to R/eff, a best-first list of *count
 * distinct rotations (at most k): one within SGI_ORIENT_SAME of a listed
 * rotation counts once, at the better efficiency; ties keep the earlier. */
void sgi_rotation_list_add(double (*R)[9], double *eff, int *count, int k, const double C[9],
                           double e);

/* R p */
void sgi_rotate(const double R[9], const double *p, double *out);

/* The n x n geometry image (xyz float triples) of grid directions dir
 * turned by R: each sample the surface point over its direction, the
 * boundary twins copies of their canonical samples; face (n x n, or NULL)
 * the mesh face each sample lies in.  Returns 0, or -1 with the sample
 * that could not be located in bad (x, y). */
int sgi_locate_grid(sgi_locator *L, const double R[9], const double *dir, int n, float *xyz,
                    int *face, int bad[2]);

#endif
