/* sphere_stretch.c - L2 stretch of a spherical triangle's map to the surface. */
#include "sphere_stretch.h"

#include <math.h>
#include <stddef.h>

#include "spherical.h"

#define LARGE_CHORD2 0.25 /* a face with a longer arc is cut into four first */
#define MAX_DEPTH 4
#define FLAT_SAGITTA 0.01 /* measured directly when the sagitta is < 1% of the height */
#define SERIES_R2 1e-3    /* spherical area by series below this circumradius^2 */

static double dist2(const double *a, const double *b)
{
    double x = a[0] - b[0], y = a[1] - b[1], z = a[2] - b[2];
    return x * x + y * y + z * z;
}

/* E of the piece (a, b, c) -> (qa, qb, qc), the map taken as the central
 * projection onto the piece's own chord plane, then the affine map:
 * Sander's stretch of the chord-to-surface map, rescaled from chord to
 * spherical area, times the surface area.  The normals na, nb, nc (or
 * NULL) count as three more coordinates of the surface points; the
 * barrier sees the points alone. */
static double piece(const sgi_barrier *B, const double *a, const double *b, const double *c,
                    const double *qa, const double *qb, const double *qc, const double *na,
                    const double *nb, const double *nc)
{
    double srf = sg_tri_area(qa, qb, qc);
    if (!(srf > 0))
        return 0;
    double chord = sg_tri_area(a, b, c);
    if (!(chord > 0))
        return INFINITY;
    double lab = dist2(a, b), lbc = dist2(b, c), lca = dist2(c, a);
    /* circumradius^2 of the chord triangle: (|ab| |bc| |ca| / 4 A)^2 */
    double r2 = lab * lbc * lca / (16 * chord * chord), sph;
    if (r2 < SERIES_R2) /* solid angle of the gnomonic image, to O(R^4) */
        sph = chord * (1 + (lab + lbc + lca) / 8 - r2 / 2);
    else
        sph = sg_sphere_area(a, b, c);
    if (!(sph > 0))
        return INFINITY;
    /* sum over corners of (edge vectors' dot product at the corner) times
     * (opposite surface edge)^2, over 8 A^2: Sander's (a + c) / 2 */
    const double *d[3] = {a, b, c}, *s[3] = {qa, qb, qc}, *nn[3] = {na, nb, nc};
    double sum = 0, nsum = 0;
    for (int k = 0; k < 3; k++) {
        const double *dk = d[k], *di = d[(k + 1) % 3], *dj = d[(k + 2) % 3];
        double uv = (di[0] - dk[0]) * (dj[0] - dk[0]) + (di[1] - dk[1]) * (dj[1] - dk[1]) +
                    (di[2] - dk[2]) * (dj[2] - dk[2]);
        sum += uv * dist2(s[(k + 1) % 3], s[(k + 2) % 3]);
        if (na)
            nsum += uv * dist2(nn[(k + 1) % 3], nn[(k + 2) % 3]);
    }
    double st2 = sum / (8 * chord * chord) * (chord / sph);
    double e = (st2 + nsum / (8 * chord * chord) * (chord / sph)) * srf;
    if (B && B->eps > 0) {
        /* the Jacobian's singular values have sum of squares 2 st2 and
         * product srf / sph */
        double tr = 2 * st2, det = (srf / sph) * (srf / sph), disc = tr * tr - 4 * det;
        double smin2 = 2 * det / (tr + sqrt(disc > 0 ? disc : 0)), x = B->s2 / smin2;
        e += B->eps * sph * B->s2 * B->s2 * x * x * x;
    }
    return e;
}

/* the two pieces either side of the foot of a on arc bc (the longest) */
static double split(const sgi_barrier *B, const double *a, const double *b, const double *c,
                    const double *qa, const double *qb, const double *qc, const double *na,
                    const double *nb, const double *nc)
{
    /* m = al b + be c: a projected onto the plane of b and c */
    double bc = sg_dot(b, c), ab = sg_dot(a, b), ac = sg_dot(a, c), det = 1 - bc * bc;
    if (!(det > 0))
        return INFINITY;
    double al = (ab - ac * bc) / det, be = (ac - ab * bc) / det;
    al = al > 0 ? al : 0;
    be = be > 0 ? be : 0;
    if (!(al + be > 0))
        return INFINITY;
    /* the foot's gnomonic image lies on chord bc at t: its surface point */
    double t = be / (al + be), m[3], qm[3], nm[3];
    for (int k = 0; k < 3; k++) {
        m[k] = al * b[k] + be * c[k];
        qm[k] = (1 - t) * qb[k] + t * qc[k];
        if (na)
            nm[k] = (1 - t) * nb[k] + t * nc[k];
    }
    sg_normalize(m);
    const double *n = na ? nm : NULL;
    return piece(B, a, b, m, qa, qb, qm, na, nb, n) + piece(B, a, m, c, qa, qm, qc, na, n, nc);
}

static double tri(const sgi_barrier *B, const double *a, const double *b, const double *c,
                  const double *qa, const double *qb, const double *qc, const double *na,
                  const double *nb, const double *nc, int depth)
{
    const double *P[3] = {a, b, c}, *Q[3] = {qa, qb, qc}, *N[3] = {na, nb, nc};
    double l[3] = {dist2(b, c), dist2(c, a), dist2(a, b)}; /* opposite each corner */
    int k = l[0] >= l[1] && l[0] >= l[2] ? 0 : l[1] >= l[2] ? 1 : 2;
    if (l[k] >= LARGE_CHORD2 && depth > 0) {
        /* the normalised midpoint of an arc projects onto the chord's
         * midpoint, so the quarters' surface points are exact */
        double m[3][3], r[3][3], g[3][3];
        for (int i = 0; i < 3; i++) {
            for (int x = 0; x < 3; x++) {
                m[i][x] = P[i][x] + P[(i + 1) % 3][x];
                r[i][x] = 0.5 * (Q[i][x] + Q[(i + 1) % 3][x]);
                g[i][x] = na ? 0.5 * (N[i][x] + N[(i + 1) % 3][x]) : 0;
            }
            sg_normalize(m[i]);
        }
        const double *g0 = na ? g[0] : NULL, *g1 = na ? g[1] : NULL, *g2 = na ? g[2] : NULL;
        return tri(B, a, m[0], m[2], qa, r[0], r[2], na, g0, g2, depth - 1) +
               tri(B, m[0], b, m[1], r[0], qb, r[1], g0, nb, g1, depth - 1) +
               tri(B, m[2], m[1], c, r[2], r[1], qc, g2, g1, nc, depth - 1) +
               tri(B, m[0], m[1], m[2], r[0], r[1], r[2], g0, g1, g2, depth - 1);
    }
    /* fat and small: the chord triangle is the spherical one when the
     * longest arc's sagitta l^2 / 8 is small against the height 2 A / l,
     * i.e. l^6 < (16 F A)^2 */
    double fa = 16 * FLAT_SAGITTA * sg_tri_area(a, b, c);
    if (l[k] * l[k] * l[k] < fa * fa)
        return piece(B, a, b, c, qa, qb, qc, na, nb, nc);
    return split(B, P[k], P[(k + 1) % 3], P[(k + 2) % 3], Q[k], Q[(k + 1) % 3], Q[(k + 2) % 3], N[k],
                 N[(k + 1) % 3], N[(k + 2) % 3]);
}

double sgi_tri_stretch(const double *a, const double *b, const double *c, const double *qa,
                       const double *qb, const double *qc)
{
    return tri(NULL, a, b, c, qa, qb, qc, NULL, NULL, NULL, MAX_DEPTH);
}

double sgi_tri_energy(const sgi_barrier *B, const double *a, const double *b, const double *c,
                      const double *qa, const double *qb, const double *qc, const double *na,
                      const double *nb, const double *nc)
{
    return tri(B, a, b, c, qa, qb, qc, na, nb, nc, MAX_DEPTH);
}

double sgi_tri_stretch_fine(const double *a, const double *b, const double *c, const double *qa,
                            const double *qb, const double *qc, int k)
{
    double sum = 0;
    for (int i = 0; i < k; i++)
        for (int j = 0; i + j < k; j++)
            for (int up = 0; up < 2; up++) {
                if (up && i + j + 1 >= k)
                    continue;
                /* corners in steps of 1/k towards b (i) and c (j) */
                int ci[3][2] = {{i, j}, {i + 1, j}, {i, j + 1}};
                if (up)
                    ci[0][0] = i + 1, ci[0][1] = j + 1;
                double P[3][3], Q[3][3];
                for (int v = 0; v < 3; v++) {
                    double wb = (double)ci[v][0] / k, wc = (double)ci[v][1] / k, wa = 1 - wb - wc;
                    for (int x = 0; x < 3; x++) {
                        P[v][x] = wa * a[x] + wb * b[x] + wc * c[x];
                        Q[v][x] = wa * qa[x] + wb * qb[x] + wc * qc[x];
                    }
                    sg_normalize(P[v]);
                }
                sum += sgi_tri_stretch(P[0], P[1], P[2], Q[0], Q[1], Q[2]);
            }
    return sum;
}
