/*
 * mesh_to_gim.h - the encoder's front end: a closed genus-0 mesh to a
 * spherical geometry image (parametrization, then remeshing).
 */
#ifndef SGI_MESH_TO_GIM_H
#define SGI_MESH_TO_GIM_H

#include <stddef.h>

#include "octa_map.h"
#include "remesh.h"
#include "sgi_mesh.h"
#include "sphere_param.h"

/* A mesh of more faces is parametrized and remeshed simplified to this
 * many (0: never), its reprojection passes and measures made on it whole
 * (host/mesh_encode.c): a 1.2M-face scan at 3 KB in 31 s for 113, 70.16
 * dB for 69.95 (BENCHMARKS.md, "Encoder speed and scale"); a 513 x 513
 * image holds no more.  Every mesh of the bench has fewer. */
#define SGI_PARAM_FACES 100000
/* A parametrization whose first coding measures more than this (dB)
 * under the closest one's codes no reprojection pass, and the closest
 * takes both cores (host/mesh_encode.c).  The passes can turn the order
 * round: on 12 meshes at 1.5 / 3 / 12 KB and the 1.2M-face bunny at 3 KB,
 * the one behind at first was kept in 4 of 37 cases, at most 1.59 dB
 * behind (diplodocus at 12 KB, 0.37 ahead at the end: a swing of 1.96 dB,
 * the largest), so the margin stands just past that (BENCHMARKS.md). */
#define SGI_DROP_MARGIN 2.0

typedef struct {
    int size;              /* samples per side, 2^k+1 from 65 to 1025 (default 513) */
    sgi_octa_options octa; /* domain and grid-to-sphere map */
    sgi_param_options param; /* its progress callback reports both stages */
    long param_faces;      /* SGI_PARAM_FACES by default */
    int serve_cuts;        /* 1 (default): the reprojection passes serve the
                            * stream's cuts too (host/reproject.h); 0: its
                            * whole length alone */
    double drop_margin;    /* SGI_DROP_MARGIN by default: a
                            * parametrization coded this many dB under the
                            * closest one codes no reprojection pass */
} sgi_gim_options;

typedef struct {
    sgi_param_stats param;
    sgi_remesh_stats remesh;
    double seconds_remesh;
} sgi_gim_stats;

void sgi_gim_defaults(sgi_gim_options *o);

/* Parametrize m on the sphere (sphere[3 nv]) and prepare its remeshing
 * under the `rotations` best rotations of the sphere (remesh.h); stats
 * cover both.  Returns 0, or -1 with err (r then needs no free). */
int sgi_mesh_to_remesher(const sgi_trimesh *m, const sgi_gim_options *o, int rotations,
                         double *sphere, sgi_remesher *r, sgi_gim_stats *stats, char *err,
                         size_t errlen);

/* r's image under rotation i into xyz[3 size^2] (and, face not NULL, the
 * mesh face of each sample into face[size^2]), its time and rotation
 * added to stats.  Returns 0, or -1 with err. */
int sgi_gim_image(sgi_remesher *r, int i, float *xyz, int *face, sgi_gim_stats *stats, char *err,
                  size_t errlen);

/* Parametrize m on the sphere (sphere[3 nv], may be NULL) and resample it
 * into xyz[3 size^2] under the best rotation.  Returns 0, or -1 with err. */
int sgi_mesh_to_gim(const sgi_trimesh *m, const sgi_gim_options *o, float *xyz, double *sphere,
                    sgi_gim_stats *stats, char *err, size_t errlen);

#endif
