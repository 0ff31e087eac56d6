/*
 * octa_map.h - the map from the geometry-image grid to the sphere.
 *
 * Grid sample (x, y) of an n x n image lies on the unfolded octahedron
 * (one pole at the centre, the other at the corners).  Two domains
 * (Hoppe & Praun 2003, Fig. 1): the flat octahedron (the square itself,
 * sampled bilinearly, for image wavelets) and the regular octahedron
 * (sampled by the 3-tap triangle filter over its faces, for spherical
 * wavelets).  The map to the sphere starts as the normalised octahedron
 * point and is then optimised for the stretch of the domain-to-sphere map,
 * on a coarse grid whose samples are interpolated with the domain's filter.
 */
#ifndef SGI_OCTA_MAP_H
#define SGI_OCTA_MAP_H

typedef enum { SGI_DOMAIN_FLAT = 0, SGI_DOMAIN_OCTA = 1 } sgi_domain;

typedef struct {
    sgi_domain domain;
    int optimize;    /* 0: the normalised octahedron point */
    int coarse;      /* grid of the optimisation, 2^k+1 (default 65) */
    int sweeps;      /* optimisation passes at each grid of the coarse-to-fine
                      * run, 9 x 9 up to coarse (default 6) */
    int orient;      /* rotate the sphere under the grid for the most even
                      * sampling of the surface (orient.h; default 1) */
} sgi_octa_options;

void sgi_octa_defaults(sgi_octa_options *o);

/* The point of the unfolded octahedron |x| + |y| + |z| = 1 that grid point
 * (gx, gy) of an image with n1 + 1 samples per side stands for (gx, gy in
 * [0, n1]): the square's centre at the +z pole, its corners at -z, the
 * midpoints of its sides on the equator; normalised, the sample's
 * direction on the sphere before any optimisation. */
void sgi_octahedron_point(double n1, double gx, double gy, double p[3]);

/* Sphere point of every sample of an n x n grid: dir[3 (y n + x) ..].
 * Boundary twins get identical points.  Returns 0, -1 out of memory.
 * *efficiency (if not NULL) receives the stretch efficiency of the
 * domain-to-sphere map on the coarse grid. */
int sgi_octa_map(int n, const sgi_octa_options *o, double *dir, double *efficiency);

#endif
