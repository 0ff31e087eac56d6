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
#include "sgi_mesh.h"

typedef struct {
    double octa_efficiency; /* stretch efficiency of the grid-to-sphere map */
    double orient_before, orient_after; /* image efficiency (129 x 129) unrotated, rotated */
    double seconds_orient;
    double rotation[9];     /* sample (x, y) was taken at rotation * dir(x, y) */
    long walk_steps;        /* point-location steps, all samples */
} sgi_remesh_stats;

/* n x n geometry image of mesh m whose vertices sit at sphere[] on the unit
 * sphere: xyz[3 (y n + x) ..].  Boundary twins are equal exactly.
 * Returns 0, or -1 with err. */
int sgi_remesh(const sgi_trimesh *m, const double *sphere, int n, const sgi_octa_options *o,
               float *xyz, sgi_remesh_stats *stats, char *err, size_t errlen);

#endif
