/* orient.c - the rotation of the sphere that the grid samples best. */
#include "orient.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "gim_stretch.h"
#include "grid_twins.h"
#include "sgi_grid.h"
#include "spherical.h"

#define CANDIDATES 64 /* quasi-uniform rotations scored on the coarse image */
#define REFINED 3     /* the best ones refined */

typedef struct {
    sgi_locator *L;
    double *dir;  /* m x m grid directions */
    float *xyz;   /* its geometry image */
    int m;
    int evaluations;
} scorer;

void sgi_rotate(const double R[9], const double *p, double *out)
{
    for (int i = 0; i < 3; i++)
        out[i] = R[3 * i] * p[0] + R[3 * i + 1] * p[1] + R[3 * i + 2] * p[2];
}

int sgi_locate_grid(sgi_locator *L, const double R[9], const double *dir, int n, float *xyz,
                    int *face, int bad[2])
{
    /* each sample's walk starts from the face of the one before it, each
     * row's from the face of the row above's first sample (from the row
     * above's last it crossed the sphere) */
    int row = -1;
    for (int y = 0; y < n; y++) {
        int hint = row, first = 1;
        for (int x = 0; x < n; x++) {
            if (sgi_grid_is_copy(n, x, y))
                continue;
            double s[3], q[3];
            sgi_rotate(R, dir + 3 * ((size_t)y * n + x), s);
            if (sgi_locate(L, s, &hint, q) < 0) {
                bad[0] = x, bad[1] = y;
                return -1;
            }
            if (first)
                row = hint, first = 0;
            for (int k = 0; k < 3; k++)
                xyz[3 * ((size_t)y * n + x) + k] = (float)q[k];
            if (face)
                face[(size_t)y * n + x] = hint;
        }
    }
    sgi_grid_copy_twins(xyz, n, 3 * sizeof(float));
    if (face)
        sgi_grid_copy_twins(face, n, sizeof(int));
    return 0;
}

/* unit quaternion (w, x, y, z) to a rotation matrix */
static void from_quaternion(const double q[4], double R[9])
{
    double w = q[0], x = q[1], y = q[2], z = q[3];
    double M[9] = {1 - 2 * (y * y + z * z), 2 * (x * y - z * w),     2 * (x * z + y * w),
                   2 * (x * y + z * w),     1 - 2 * (x * x + z * z), 2 * (y * z - x * w),
                   2 * (x * z - y * w),     2 * (y * z + x * w),     1 - 2 * (x * x + y * y)};
    memcpy(R, M, sizeof M);
}

/* the i-th of a quasi-uniform sequence of rotations (Shoemake's map from
 * the unit cube, fed by a Halton sequence in bases 2, 3, 5) */
static void candidate(int i, double R[9])
{
    const int base[3] = {2, 3, 5};
    double u[3];
    for (int k = 0; k < 3; k++) {
        double f = 1, r = 0;
        for (int j = i + 1; j > 0; j /= base[k]) {
            f /= base[k];
            r += f * (j % base[k]);
        }
        u[k] = r;
    }
    double a = sqrt(1 - u[0]), b = sqrt(u[0]);
    double q[4] = {a * sin(2 * M_PI * u[1]), a * cos(2 * M_PI * u[1]), b * sin(2 * M_PI * u[2]),
                   b * cos(2 * M_PI * u[2])};
    from_quaternion(q, R);
}

/* R = rotation by angle about coordinate axis k, times R */
static void turn(double R[9], int k, double angle)
{
    double c = cos(angle), s = sin(angle), T[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1}, out[9];
    int i = (k + 1) % 3, j = (k + 2) % 3;
    T[3 * i + i] = c, T[3 * i + j] = -s, T[3 * j + i] = s, T[3 * j + j] = c;
    for (int r = 0; r < 3; r++)
        for (int col = 0; col < 3; col++)
            out[3 * r + col] = T[3 * r] * R[col] + T[3 * r + 1] * R[3 + col] + T[3 * r + 2] * R[6 + col];
    memcpy(R, out, sizeof out);
}

static int scorer_init(scorer *S, sgi_locator *L, const double *dir, int n, int m)
{
    S->L = L;
    S->m = m = m < n ? m : n;
    S->evaluations = 0;
    S->dir = malloc(sizeof(double) * 3 * (size_t)m * m);
    S->xyz = malloc(sizeof(float) * 3 * (size_t)m * m);
    if (!S->dir || !S->xyz)
        return -1;
    int stride = (n - 1) / (m - 1);
    for (int y = 0; y < m; y++)
        for (int x = 0; x < m; x++)
            memcpy(S->dir + 3 * ((size_t)y * m + x), dir + 3 * ((size_t)y * stride * n + x * stride),
                   3 * sizeof(double));
    return 0;
}

static void scorer_free(scorer *S)
{
    free(S->dir);
    free(S->xyz);
}

/* the efficiency of the m x m image sampled at R s; -1 if a point could not
 * be located */
static double score(scorer *S, const double R[9])
{
    int bad[2];
    S->evaluations++;
    if (sgi_locate_grid(S->L, R, S->dir, S->m, S->xyz, NULL, bad) < 0)
        return -1;
    return sgi_gim_stretch_efficiency(S->xyz, S->m);
}

/* pattern search: small turns about each axis, halving when none helps */
static double refine(scorer *S, double R[9], double best)
{
    for (double angle = 0.12; angle > 0.01; angle *= 0.5) {
        int improved = 1;
        while (improved) {
            improved = 0;
            for (int k = 0; k < 6; k++) {
                double T[9];
                memcpy(T, R, sizeof T);
                turn(T, k / 2, k % 2 ? -angle : angle);
                double e = score(S, T);
                if (e > best) {
                    best = e;
                    memcpy(R, T, sizeof T);
                    improved = 1;
                }
            }
        }
    }
    return best;
}

/* the angle of the rotation that takes A to B */
static double angle_between(const double A[9], const double B[9])
{
    double t = 0; /* trace(A^T B) = 1 + 2 cos(angle) */
    for (int i = 0; i < 9; i++)
        t += A[i] * B[i];
    double c = (t - 1) / 2;
    return acos(c > 1 ? 1 : c < -1 ? -1 : c);
}

void sgi_rotation_list_add(double (*R)[9], double *eff, int *count, int k, const double C[9],
                           double e)
{
    for (int j = 0; j < *count; j++)
        if (angle_between(R[j], C) < SGI_ORIENT_SAME) {
            if (e <= eff[j])
                return;
            memmove(R + j, R + j + 1, sizeof R[0] * (size_t)(*count - 1 - j));
            memmove(eff + j, eff + j + 1, sizeof eff[0] * (size_t)(*count - 1 - j));
            (*count)--;
            break;
        }
    int j = *count;
    while (j > 0 && e > eff[j - 1])
        j--;
    if (j >= k)
        return;
    int tail = *count < k ? *count - j : k - 1 - j;
    memmove(R + j + 1, R + j, sizeof R[0] * (size_t)tail);
    memmove(eff + j + 1, eff + j, sizeof eff[0] * (size_t)tail);
    memcpy(R[j], C, sizeof R[0]);
    eff[j] = e;
    if (*count < k)
        (*count)++;
}

int sgi_orient_sphere(sgi_locator *L, const double *dir, int n, int k, double (*R)[9], double *eff,
                      sgi_orient_stats *st)
{
    static const double identity[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
    scorer coarse, fine;
    int rc = -1;
    memset(&coarse, 0, sizeof coarse);
    memset(&fine, 0, sizeof fine);
    memset(st, 0, sizeof *st);
    if (k < 1 || k > SGI_ORIENT_MAX)
        return -1;
    if (scorer_init(&coarse, L, dir, n, 65) < 0 || scorer_init(&fine, L, dir, n, 129) < 0)
        goto done;
    /* the best few of the candidates (the identity first) on the coarse image */
    double top[REFINED][9], top_e[REFINED];
    for (int i = 0; i < REFINED; i++)
        top_e[i] = -2;
    for (int i = 0; i <= CANDIDATES; i++) {
        double C[9];
        if (i == 0)
            memcpy(C, identity, sizeof C);
        else
            candidate(i, C);
        double e = score(&coarse, C);
        if (e < -0.5)
            goto done;
        for (int j = 0; j < REFINED; j++)
            if (e > top_e[j]) {
                memmove(top[j + 1], top[j], sizeof top[0] * (REFINED - 1 - j));
                memmove(top_e + j + 1, top_e + j, sizeof top_e[0] * (REFINED - 1 - j));
                memcpy(top[j], C, sizeof C);
                top_e[j] = e;
                break;
            }
    }
    /* the identity unrefined, then each refined candidate */
    st->before = score(&fine, identity);
    rc = 0;
    sgi_rotation_list_add(R, eff, &rc, k, identity, st->before);
    for (int j = 0; j < REFINED; j++) {
        double e = refine(&fine, top[j], score(&fine, top[j]));
        sgi_rotation_list_add(R, eff, &rc, k, top[j], e);
    }
    st->after = eff[0];
    st->evaluations = coarse.evaluations + fine.evaluations;
done:
    scorer_free(&coarse);
    scorer_free(&fine);
    return rc;
}
