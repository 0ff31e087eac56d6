/*
 * spherical.h - small geometry on the unit sphere, and the L2 stretch of a
 * triangle map (Sander et al. 2001).  Shared by the parametrization and the
 * octahedron-to-sphere map.
 */
#ifndef SGI_SPHERICAL_H
#define SGI_SPHERICAL_H

#include <math.h>

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

static inline double sg_dot(const double *a, const double *b)
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

static inline void sg_cross(const double *a, const double *b, double *c)
{
    c[0] = a[1] * b[2] - a[2] * b[1];
    c[1] = a[2] * b[0] - a[0] * b[2];
    c[2] = a[0] * b[1] - a[1] * b[0];
}

static inline void sg_normalize(double *v)
{
    double l = sqrt(sg_dot(v, v));
    if (l > 0)
        for (int k = 0; k < 3; k++)
            v[k] /= l;
}

/* (b - a) x (c - a): twice the area along the triangle's normal */
static inline void sg_tri_normal(const double *a, const double *b, const double *c, double *n)
{
    double u[3], w[3];
    for (int k = 0; k < 3; k++) {
        u[k] = b[k] - a[k];
        w[k] = c[k] - a[k];
    }
    sg_cross(u, w, n);
}

/* Orientation of a spherical triangle seen from outside: > 0 when a, b, c
 * run counter-clockwise (computed on edge vectors, for small triangles). */
static inline double sg_orient(const double *a, const double *b, const double *c)
{
    double n[3];
    sg_tri_normal(a, b, c, n);
    return sg_dot(n, a);
}

/* Area of the spherical triangle (Van Oosterom & Strackee; the same
 * excess as L'Huilier's formula, stabler for small triangles). */
static inline double sg_sphere_area(const double *a, const double *b, const double *c)
{
    double n[3];
    sg_cross(b, c, n);
    double det = fabs(sg_dot(a, n));
    return 2.0 * atan2(det, 1.0 + sg_dot(a, b) + sg_dot(b, c) + sg_dot(c, a));
}

static inline double sg_tri_area(const double *a, const double *b, const double *c)
{
    double n[3];
    sg_tri_normal(a, b, c, n);
    return 0.5 * sqrt(sg_dot(n, n));
}

/* Squared L2 stretch (a + c) / 2 of the affine map taking the domain
 * triangle d[0..2] to the triangle s[0..2] (both given as 3D points). */
static inline double sg_stretch2(const double *const d[3], const double *const s[3])
{
    double A = sg_tri_area(d[0], d[1], d[2]);
    if (!(A > 0))
        return INFINITY;
    double sum = 0;
    for (int k = 0; k < 3; k++) {
        const double *dk = d[k], *di = d[(k + 1) % 3], *dj = d[(k + 2) % 3];
        const double *si = s[(k + 1) % 3], *sj = s[(k + 2) % 3];
        double uv = 0, ds = 0;
        for (int x = 0; x < 3; x++) {
            uv += (di[x] - dk[x]) * (dj[x] - dk[x]);
            ds += (si[x] - sj[x]) * (si[x] - sj[x]);
        }
        sum += uv * ds;
    }
    return sum / (8.0 * A * A);
}

#endif
