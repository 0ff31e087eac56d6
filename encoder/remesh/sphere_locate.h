/*
 * sphere_locate.h - the surface over a point of the sphere: point location
 * in a spherically parametrized mesh and the blend inside the face found.
 *
 * A sphere point is located by a stochastic visibility walk over the
 * spherical triangulation, started from a face near it (the caller's hint,
 * or a seed from a latitude-longitude table); inside the face it is
 * projected centrally onto the face's chord plane and given the
 * barycentric blend of the face's original positions.
 */
#ifndef SGI_SPHERE_LOCATE_H
#define SGI_SPHERE_LOCATE_H

#include "sgi_mesh.h"

#define SGI_SEED_LAT 64
#define SGI_SEED_LON 128

typedef struct {
    const sgi_trimesh *m;
    const double *p; /* sphere positions of m's vertices */
    int *adj;        /* face across each edge */
    double *edge_n;  /* a x b for each face's edge (a, b): the great circle
                      * a point lies beyond when its dot with it is < 0 */
    int seed[SGI_SEED_LAT * SGI_SEED_LON];
    unsigned rng;
    long steps;      /* walk steps so far */
} sgi_locator;

/* Returns 0, or -1 (out of memory, or the map is not a triangulation of
 * the sphere). */
int sgi_locator_init(sgi_locator *L, const sgi_trimesh *m, const double *sphere);
void sgi_locator_free(sgi_locator *L);

/* The surface point q over sphere point s.  *hint: a face to start from
 * (-1: none), updated to the face found.  Returns 0, or -1 if the walk
 * does not end. */
int sgi_locate(sgi_locator *L, const double s[3], int *hint, double q[3]);

#endif
