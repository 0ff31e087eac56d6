/*
 * sphere_stretch.h - the stretch of the map from a spherical triangle to its
 * surface triangle: the energy the spherical parametrization minimises, and
 * the figure it reports.
 *
 * Inside a face, the map from the sphere to the surface is the one the
 * remesher samples: a sphere point is projected centrally onto the plane of
 * the face's chord triangle, then mapped affinely onto the surface
 * triangle.  Its L2 stretch (Sander et al. 2001) over the face, weighted by
 * surface area, is
 *
 *     E(T) = integral over the surface triangle of (G^2 + g^2) / 2
 *
 * with G >= g the singular values of the sphere-to-surface Jacobian; the
 * map's efficiency is A^2 / (4 pi sum E(T)), 1 for a map uniform up to
 * scale.
 *
 * Measuring E on the chord triangle alone is wrong for slivers on the
 * sphere: three points close to a great circle span a fat chord triangle,
 * so the chord stretch stays moderate while the true one grows without
 * bound.  sgi_tri_stretch therefore splits a spherical triangle at the point
 * of its longest arc nearest the opposite vertex and sums the two pieces,
 * whose chord triangles collapse when the spherical one does; triangles
 * with a long arc (the coarsest levels) are first cut into four at their
 * arcs' midpoints.  Small fat triangles, whose chord triangle is the
 * spherical one to within a percent of its height, are measured directly.
 */
#ifndef SGI_SPHERE_STRETCH_H
#define SGI_SPHERE_STRETCH_H

/* E(T) of spherical triangle (a, b, c) (unit vectors, counter-clockwise
 * seen from outside) mapped to surface triangle (qa, qb, qc); INFINITY if
 * the spherical triangle is degenerate and the surface one is not. */
double sgi_tri_stretch(const double *a, const double *b, const double *c, const double *qa,
                       const double *qb, const double *qc);

/* The energy the parametrization minimises: E(T) plus a barrier against
 * extreme compression, eps * A_sph * s^4 * (s^2 / g^2)^3 over each piece,
 * where g is the smaller singular value of the sphere-to-surface Jacobian
 * and s^2 = (surface area) / 4 pi is g^2 for a map uniform up to scale.
 * Stretch alone lets the optimizer buy a little stretch elsewhere by
 * squeezing a region to nothing, which then samples badly in one
 * direction; the barrier is steep enough to stop that and negligible
 * elsewhere.  It is not part of the reported figure.
 *
 * With na, nb, nc (else NULL) the stretch is that of the map to the
 * surface's points and their normals scaled by a length, (q, lambda n) in
 * R^6, linear over each piece (Sander et al.'s signal-specialised stretch,
 * the signal being the normal): a face across which the surface turns is
 * stretched in the direction it turns, and only in that one, so the
 * optimum samples a limb more finely around it than along it.  The barrier
 * still measures the map to the points alone. */
typedef struct {
    double eps; /* 0: no barrier */
    double s2;  /* surface area / 4 pi of the mesh being mapped */
} sgi_barrier;

double sgi_tri_energy(const sgi_barrier *B, const double *a, const double *b, const double *c,
                      const double *qa, const double *qb, const double *qc, const double *na,
                      const double *nb, const double *nc);

/* What the stretch needs of a surface triangle: its area and, opposite each
 * corner, the squared length of its edge in points and in normals (0
 * without normals).  The parametrization computes it once per face of a
 * ring and measures many trial positions of the ring's vertex against it. */
typedef struct {
    double area, e2[3], n2[3];
} sgi_tri_surface;

void sgi_tri_surface_of(const double *qa, const double *qb, const double *qc, const double *na,
                        const double *nb, const double *nc, sgi_tri_surface *S);

/* sgi_tri_energy against a precomputed surface side, given the chord
 * triangle's area sg_tri_area(a, b, c) (a caller that tested the face's
 * orientation has its cross product) */
double sgi_tri_energy_chord(const sgi_barrier *B, const double *a, const double *b, const double *c,
                            const sgi_tri_surface *S, double chord);

/* The same measured on a k x k subdivision of the chord triangle, each
 * piece by sgi_tri_stretch: a slower reference that converges to the
 * exact integral (used to test the fast one). */
double sgi_tri_stretch_fine(const double *a, const double *b, const double *c, const double *qa,
                            const double *qb, const double *qc, int k);

#endif
