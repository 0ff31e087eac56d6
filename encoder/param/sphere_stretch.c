/* sphere_stretch.c - L2 stretch of a spherical triangle's map to the surface. */
#include "sphere_stretch.h"

#include <math.h>
#include <stddef.h>

#include "spherical.h"

#define LARGE_CHORD2 0.25 /* a face with a longer arc is cut into four first */
#define MAX_DEPTH 4
/* A face is measured directly when its longest arc's sagitta is under 3%
 * of its height, else split in two.  On 200,000 random small faces against
 * the subdivided reference, the direct measure's worst relative error up to
 * 3% is 4.5e-4, the split's 6.2e-4 (at 1%: 5e-5 both); most of the
 * parametrization's faces are split at 1%, and the splits took two thirds
 * of its time. */
#define FLAT_SAGITTA 0.03
/* spherical area by series below this circumradius^2: the same worst
 * errors as with 1e-3 on those faces, and a tenth of the arctangents */
#define SERIES_R2 1e-2

static double dist2(const double *a, const double *b)
{
    double x = a[0] - b[0], y = a[1] - b[1], z = a[2] - b[2];
    return x * x + y * y + z * z;
}

void sgi_tri_surface_of(const double *qa, const double *qb, const double *qc, const double *na,
                        const double *nb, const double *nc, sgi_tri_surface *S)
{
    S->area = sg_tri_area(qa, qb, qc);
    S->e2[0] = dist2(qb, qc), S->e2[1] = dist2(qc, qa), S->e2[2] = dist2(qa, qb);
    if (na)
        S->n2[0] = dist2(nb, nc), S->n2[1] = dist2(nc, na), S->n2[2] = dist2(na, nb);
    else
        S->n2[0] = S->n2[1] = S->n2[2] = 0;
}

/* S with its corners turned by k: corner i of the result is corner i + k */
static sgi_tri_surface turned(const sgi_tri_surface *S, int k)
{
    sgi_tri_surface r = {S->area, {0, 0, 0}, {0, 0, 0}};
    for (int i = 0; i < 3; i++)
        r.e2[i] = S->e2[(i + k) % 3], r.n2[i] = S->n2[(i + k) % 3];
    return r;
}

/* E of the piece (a, b, c) -> S, given its chord triangle's area and
 * squared edges L (opposite each corner): the map taken as the central
 * projection onto the piece's own chord plane, then the affine map:
 * Sander's stretch of the chord-to-surface map, rescaled from chord to
 * spherical area, times the surface area.  The normals' edges count as
 * three more coordinates of the surface points; the barrier sees the
 * points alone. */
static double piece(const sgi_barrier *B, const double *a, const double *b, const double *c,
                    const sgi_tri_surface *S, double chord, const double L[3])
{
    double srf = S->area;
    if (!(srf > 0))
        return 0;
    if (!(chord > 0))
        return INFINITY;
    /* circumradius^2 of the chord triangle: (|ab| |bc| |ca| / 4 A)^2 */
    double r2 = L[0] * L[1] * L[2] / (16 * chord * chord), sph;
    if (r2 < SERIES_R2) /* solid angle of the gnomonic image, to O(R^4) */
        sph = chord * (1 + (L[0] + L[1] + L[2]) / 8 - r2 / 2);
    else
        sph = sg_sphere_area(a, b, c);
    if (!(sph > 0))
        return INFINITY;
    /* sum over corners of (edge vectors' dot product at the corner) times
     * (opposite surface edge)^2, over 8 A^2: Sander's (a + c) / 2; the dot
     * product at corner k is (L[k+1] + L[k+2] - L[k]) / 2 */
    double sum = 0, nsum = 0;
    for (int k = 0; k < 3; k++) {
        double uv = 0.5 * (L[(k + 1) % 3] + L[(k + 2) % 3] - L[k]);
        sum += uv * S->e2[k];
        nsum += uv * S->n2[k];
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

/* a piece measured from its corners alone */
static double piece_of(const sgi_barrier *B, const double *a, const double *b, const double *c,
                       const sgi_tri_surface *S)
{
    double L[3] = {dist2(b, c), dist2(c, a), dist2(a, b)};
    return piece(B, a, b, c, S, sg_tri_area(a, b, c), L);
}

/* The two pieces either side of the foot of a on arc bc (the longest).
 * The foot's gnomonic image lies on chord bc at t, so its surface point
 * is (1 - t) qb + t qc: the pieces' surface areas are t and 1 - t of S's,
 * and their new edge from qa has Stewart's length. */
static double split(const sgi_barrier *B, const double *a, const double *b, const double *c,
                    const sgi_tri_surface *S)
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
    double t = be / (al + be), u = 1 - t, m[3];
    for (int k = 0; k < 3; k++)
        m[k] = al * b[k] + be * c[k];
    sg_normalize(m);
    double am = u * S->e2[2] + t * S->e2[1] - t * u * S->e2[0];
    double an = u * S->n2[2] + t * S->n2[1] - t * u * S->n2[0];
    sgi_tri_surface s1 = {t * S->area, {t * t * S->e2[0], am > 0 ? am : 0, S->e2[2]},
                          {t * t * S->n2[0], an > 0 ? an : 0, S->n2[2]}};
    sgi_tri_surface s2 = {u * S->area, {u * u * S->e2[0], S->e2[1], s1.e2[1]},
                          {u * u * S->n2[0], S->n2[1], s1.n2[1]}};
    return piece_of(B, a, b, m, &s1) + piece_of(B, a, m, c, &s2);
}

static double tri(const sgi_barrier *B, const double *a, const double *b, const double *c,
                  const sgi_tri_surface *S, int depth);

/* tri() given the chord triangle's area when the caller has it (its
 * orientation test made the same cross product), else chord < 0 */
static double tri_chord(const sgi_barrier *B, const double *a, const double *b, const double *c,
                        const sgi_tri_surface *S, int depth, double known)
{
    const double *P[3] = {a, b, c};
    double l[3] = {dist2(b, c), dist2(c, a), dist2(a, b)}; /* opposite each corner */
    int k = l[0] >= l[1] && l[0] >= l[2] ? 0 : l[1] >= l[2] ? 1 : 2;
    if (l[k] >= LARGE_CHORD2 && depth > 0) {
        /* the normalised midpoint of an arc projects onto the chord's
         * midpoint, so the quarters' surface edges are half S's: the
         * corners' in S's order, the middle one's turned */
        double m[3][3];
        for (int i = 0; i < 3; i++) {
            for (int x = 0; x < 3; x++)
                m[i][x] = P[i][x] + P[(i + 1) % 3][x];
            sg_normalize(m[i]);
        }
        sgi_tri_surface q = {S->area / 4, {0, 0, 0}, {0, 0, 0}};
        for (int i = 0; i < 3; i++)
            q.e2[i] = S->e2[i] / 4, q.n2[i] = S->n2[i] / 4;
        sgi_tri_surface mid = turned(&q, 2);
        return tri(B, a, m[0], m[2], &q, depth - 1) + tri(B, m[0], b, m[1], &q, depth - 1) +
               tri(B, m[2], m[1], c, &q, depth - 1) + tri(B, m[0], m[1], m[2], &mid, depth - 1);
    }
    /* fat and small: the chord triangle is the spherical one when the
     * longest arc's sagitta l^2 / 8 is small against the height 2 A / l,
     * i.e. l^6 < (16 F A)^2 */
    double chord = known >= 0 ? known : sg_tri_area(a, b, c), fa = 16 * FLAT_SAGITTA * chord;
    if (l[k] * l[k] * l[k] < fa * fa)
        return piece(B, a, b, c, S, chord, l);
    sgi_tri_surface r = turned(S, k);
    return split(B, P[k], P[(k + 1) % 3], P[(k + 2) % 3], &r);
}

static double tri(const sgi_barrier *B, const double *a, const double *b, const double *c,
                  const sgi_tri_surface *S, int depth)
{
    return tri_chord(B, a, b, c, S, depth, -1);
}

double sgi_tri_energy_chord(const sgi_barrier *B, const double *a, const double *b, const double *c,
                            const sgi_tri_surface *S, double chord)
{
    return tri_chord(B, a, b, c, S, MAX_DEPTH, chord);
}

double sgi_tri_stretch(const double *a, const double *b, const double *c, const double *qa,
                       const double *qb, const double *qc)
{
    sgi_tri_surface S;
    sgi_tri_surface_of(qa, qb, qc, NULL, NULL, NULL, &S);
    return tri(NULL, a, b, c, &S, MAX_DEPTH);
}

double sgi_tri_energy(const sgi_barrier *B, const double *a, const double *b, const double *c,
                      const double *qa, const double *qb, const double *qc, const double *na,
                      const double *nb, const double *nc)
{
    sgi_tri_surface S;
    sgi_tri_surface_of(qa, qb, qc, na, nb, nc, &S);
    return tri(B, a, b, c, &S, MAX_DEPTH);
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
