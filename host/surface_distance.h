/*
 * surface_distance.h - surface-to-surface error, measured as Metro does:
 * points sampled uniformly by area on one surface, each one's exact
 * distance to the other surface (closest point on a triangle, found through
 * a uniform grid, and a bounding-box tree for points far from the surface),
 * in both directions.
 */
#ifndef SGI_SURFACE_DISTANCE_H
#define SGI_SURFACE_DISTANCE_H

#include "sgi_mesh.h"

typedef struct {
    double rms_ab, rms_ba;     /* RMS distance of A's samples to B, and B's to A */
    double max_ab, max_ba;     /* one-sided Hausdorff distances */
    double normal_ab, normal_ba; /* RMS angle (degrees) between the normal of A's
                                  * samples' triangles and of the nearest B triangles,
                                  * and the reverse: the ripples the distance misses */
    double normal;             /* the larger of the two */
    double rms;                /* symmetric: the larger RMS */
    double hausdorff;          /* the larger maximum */
    double diagonal;           /* bounding-box diagonal of A */
    double psnr;               /* 20 log10(diagonal / rms) */
    long samples;              /* per direction */
} sgi_surface_error;

/* Compare A and B with `samples` points per direction (deterministic for
 * a given seed).  Returns 0, or -1 when out of memory. */
int sgi_surface_distance(const sgi_trimesh *a, const sgi_trimesh *b, long samples,
                         unsigned seed, sgi_surface_error *out);

/* d[i]: the distance from point pts[3 i ..] to the surface m, for n points.
 * Returns 0, or -1 when out of memory. */
int sgi_point_distances(const sgi_trimesh *m, const double *pts, long n, double *d);

/* q[3 i ..]: the point of the surface m nearest to pts[3 i ..], for n
 * points (q may be pts).  Returns 0, or -1 when out of memory. */
int sgi_closest_points(const sgi_trimesh *m, const double *pts, long n, double *q);

/* A surface made ready for many queries: its grid and tree built once,
 * read-only after, so that threads may share it.  NULL when out of
 * memory. */
typedef struct sgi_surface sgi_surface;
sgi_surface *sgi_surface_new(const sgi_trimesh *m);
void sgi_surface_free(sgi_surface *s);

/* sgi_closest_points on a ready surface (q may be pts) */
void sgi_surface_closest(const sgi_surface *s, const double *pts, long n, double *q);

/* sgi_surface_distance from a ready surface A: the same distances, and
 * no normals' figures (normal_ab, normal_ba and normal 0) */
int sgi_surface_distance_from(const sgi_surface *a, const sgi_trimesh *b, long samples,
                              unsigned seed, sgi_surface_error *out);

#endif
