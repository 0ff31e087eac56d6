/*
 * sphere_param.h - spherical parametrization of a genus-0 mesh
 * (Praun & Hoppe 2003, as summarised in section 3 of Hoppe & Praun).
 *
 * The mesh is simplified to a tetrahedron (encoder/mesh), the tetrahedron
 * is mapped to a regular one inscribed in the unit sphere, and the vertex
 * splits are replayed coarse to fine.  Each new vertex is placed inside the
 * kernel of its spherical 1-ring, so the map stays one-to-one; the L2
 * stretch (Sander et al. 2001) of the sphere-to-surface map, measured as
 * sphere_stretch.h does so that slivers on the sphere cost what they
 * should, and weighted by the sampling density each face asks for
 * (density.h), or taken of the map to the points and their normals, is
 * minimised locally after each insertion and globally, until
 * it settles, each time the vertex count has grown by 1.5x.  Every move
 * keeps every spherical triangle positively oriented.
 */
#ifndef SGI_SPHERE_PARAM_H
#define SGI_SPHERE_PARAM_H

#include <stddef.h>

#include "sgi_mesh.h"

/* Progress of a long stage: `done` of `total` units of `stage` (the
 * parametrization counts the vertices on the sphere; the remesher calls
 * once, with 0 of n as it starts, n its grid's samples a side). */
typedef void (*sgi_progress_fn)(void *ctx, const char *stage, long done, long total);

typedef struct {
    double growth;    /* a global optimisation each time the vertex count has
                       * grown by this factor (default 1.5) */
    double tolerance; /* global passes stop when one lowers the energy by less
                       * than this fraction (default 1e-3) */
    int max_sweeps;   /* at most this many passes each time (default 20) */
    int final_sweeps; /* and after the last insertion (default 3) */
    double barrier;   /* weight of the barrier against extreme compression
                       * (sphere_stretch.h; default 5e-6, 0: none) */
    double density;   /* exponent of the sampling density asked of each
                       * face, from the curvature (density.h; default 2/3,
                       * 0: even by area) */
    double normals;   /* weight of the surface's turning: the stretch is that
                       * of the map to (point, normals x R x normal), R the
                       * radius of a sphere of the mesh's area
                       * (sphere_stretch.h; default 0.1, 0: points alone) */
    sgi_progress_fn progress; /* NULL: none */
    void *progress_ctx;
} sgi_param_options;

typedef struct {
    double stretch_efficiency; /* A^2 / (4 pi sum E(T)) (sphere_stretch.h), 1 = ideal */
    double seconds_simplify, seconds_embed;
    double min_orientation;    /* smallest triangle orientation det (> 0) */
    double area_error;         /* |sum of spherical areas - 4 pi| */
} sgi_param_stats;

void sgi_param_defaults(sgi_param_options *o);

/* Map every vertex of m to the unit sphere: sphere[3 v .. 3 v + 2].
 * Returns 0 on success (the map is a verified bijection), -1 with err. */
int sgi_sphere_parametrize(const sgi_trimesh *m, const sgi_param_options *o, double *sphere,
                           sgi_param_stats *stats, char *err, size_t errlen);

/* Check a spherical map: every triangle positively oriented and the
 * spherical areas summing to 4 pi.  Returns 0 if it is a bijection. */
int sgi_sphere_check(const sgi_trimesh *m, const double *sphere, sgi_param_stats *stats);

/* L2 stretch efficiency of a spherical map, A^2 / (4 pi sum E(T)) (1 =
 * uniform up to scale). */
double sgi_sphere_stretch_efficiency(const sgi_trimesh *m, const double *sphere);

#endif
