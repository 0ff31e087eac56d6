/*
 * remesh.h - resampling a spherically parametrized mesh onto a geometry
 * image: each grid sample is mapped to the sphere (octa_map.h), the sphere
 * turned under the grid to where the image samples the surface most evenly
 * (orient.h), and each sample located in the spherical triangulation and
 * given the blend of that triangle's original positions (sphere_locate.h).
 */
#ifndef SGI_REMESH_H
#define SGI_REMESH_H

#include <stddef.h>

#include "octa_map.h"
#include "orient.h"
#include "sgi_mesh.h"
#include "sphere_locate.h"

typedef struct {
    double octa_efficiency; /* stretch efficiency of the grid-to-sphere map */
    double orient_before, orient_after; /* image efficiency (129 x 129) unrotated, rotated */
    double seconds_orient;
    double rotation[9];     /* sample (x, y) was taken at rotation * dir(x, y) */
    long walk_steps;        /* point-location steps, all samples */
} sgi_remesh_stats;

/* A spherically parametrized mesh ready to be sampled under any of the
 * best few rotations of its sphere: the grid's sphere points, the point
 * locator and the rotations found (orient.h). */
typedef struct {
    int n;                  /* samples per side */
    double *dir;            /* n x n grid directions on the sphere */
    sgi_locator L;
    int rotations;          /* found, best first (1 without orientation) */
    double R[SGI_ORIENT_MAX][9];
    double efficiency[SGI_ORIENT_MAX]; /* of each, on the 129 x 129 image (0 unoriented) */
    sgi_remesh_stats stats; /* of the search; rotation and walk of the last image */
} sgi_remesher;

/* the least image the remesher makes: a part of a few faces (parts_encode.h) */
#define SGI_REMESH_MIN_SIZE 17

/* 0 if n x n is a size of geometry image (2^k+1, 17..1025), else -1 with
 * err */
int sgi_remesh_check_size(int n, char *err, size_t errlen);

/* Prepare n x n images (2^k+1, 17..1025) of mesh m whose vertices sit at
 * sphere[] on the unit sphere, with the `rotations` best rotations
 * (1..SGI_ORIENT_MAX; fewer may be distinct) when o->orient is set.  m and
 * sphere must outlive r.  Returns 0, or -1 with err (r then needs no free). */
int sgi_remesher_init(sgi_remesher *r, const sgi_trimesh *m, const double *sphere, int n,
                      const sgi_octa_options *o, int rotations, char *err, size_t errlen);

/* The image under rotation i (0 .. r->rotations - 1): xyz[3 (y n + x) ..],
 * boundary twins equal exactly, and (face not NULL) face[y n + x] the mesh
 * face each sample lies in.  r->stats then holds its rotation and its
 * efficiency as orient_after.  Returns 0, or -1 with err. */
int sgi_remesher_image(sgi_remesher *r, int i, float *xyz, int *face, char *err, size_t errlen);

void sgi_remesher_free(sgi_remesher *r);

#endif
