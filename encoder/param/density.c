/* density.c - a sampling density per vertex from the surface's curvature. */
#include "density.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "spherical.h"

static int by_value(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}

/* area-weighted unit normals of m's vertices into n[3 nv] */
static void vertex_normals(const sgi_trimesh *m, double *n)
{
    memset(n, 0, sizeof(double) * 3 * (size_t)m->nv);
    for (int f = 0; f < m->nf; f++) {
        const int *t = m->f + 3 * f;
        double fn[3];
        sg_tri_normal(m->v + 3 * t[0], m->v + 3 * t[1], m->v + 3 * t[2], fn);
        for (int j = 0; j < 3; j++)
            for (int c = 0; c < 3; c++)
                n[3 * t[j] + c] += fn[c];
    }
    for (int i = 0; i < m->nv; i++)
        sg_normalize(n + 3 * i);
}

/* k[v]: the normal's change per unit length, averaged over v's edges (each
 * edge seen from both its faces) */
static void edge_curvature(const sgi_trimesh *m, const double *n, double *k, double *count)
{
    memset(k, 0, sizeof(double) * (size_t)m->nv);
    memset(count, 0, sizeof(double) * (size_t)m->nv);
    for (int f = 0; f < m->nf; f++)
        for (int j = 0; j < 3; j++) {
            int a = m->f[3 * f + j], b = m->f[3 * f + (j + 1) % 3];
            double dn = 0, dp = 0;
            for (int c = 0; c < 3; c++) {
                double x = n[3 * a + c] - n[3 * b + c], y = m->v[3 * a + c] - m->v[3 * b + c];
                dn += x * x, dp += y * y;
            }
            double e = dp > 0 ? sqrt(dn / dp) : 0;
            k[a] += e, k[b] += e, count[a] += 1, count[b] += 1;
        }
    for (int i = 0; i < m->nv; i++)
        k[i] = count[i] > 0 ? k[i] / count[i] : 0;
}

/* one pass: each value halfway to the mean of its neighbours' */
static void smooth(const sgi_trimesh *m, double *k, double *sum, double *count)
{
    memset(sum, 0, sizeof(double) * (size_t)m->nv);
    memset(count, 0, sizeof(double) * (size_t)m->nv);
    for (int f = 0; f < m->nf; f++)
        for (int j = 0; j < 3; j++) {
            int a = m->f[3 * f + j], b = m->f[3 * f + (j + 1) % 3];
            sum[a] += k[b], sum[b] += k[a], count[a] += 1, count[b] += 1;
        }
    for (int i = 0; i < m->nv; i++)
        if (count[i] > 0)
            k[i] = 0.5 * k[i] + 0.5 * sum[i] / count[i];
}

int sgi_sampling_density(const sgi_trimesh *m, double exponent, double *rho)
{
    int nv = m->nv;
    if (exponent == 0) {
        for (int i = 0; i < nv; i++)
            rho[i] = 1;
        return 0;
    }
    double *n = malloc(sizeof(double) * 3 * (size_t)nv);
    double *a = malloc(sizeof(double) * (size_t)nv), *b = malloc(sizeof(double) * (size_t)nv);
    int rc = -1;
    if (n && a && b) {
        vertex_normals(m, n);
        edge_curvature(m, n, rho, a);
        for (int i = 0; i < SGI_DENSITY_SMOOTHING; i++)
            smooth(m, rho, a, b);
        memcpy(a, rho, sizeof(double) * (size_t)nv);
        qsort(a, (size_t)nv, sizeof *a, by_value);
        double median = a[nv / 2];
        for (int i = 0; i < nv; i++) {
            double r = median > 0 ? pow(rho[i] / median, exponent) : 1;
            rho[i] = r < 1 ? 1 : r > SGI_DENSITY_MAX ? SGI_DENSITY_MAX : r;
        }
        rc = 0;
    }
    free(n), free(a), free(b);
    return rc;
}

/* the mesh's area over 4 pi: the squared radius of a sphere of that area */
static double area_radius2(const sgi_trimesh *m)
{
    double a = 0;
    for (int f = 0; f < m->nf; f++) {
        const int *t = m->f + 3 * f;
        a += sg_tri_area(m->v + 3 * t[0], m->v + 3 * t[1], m->v + 3 * t[2]);
    }
    return a / (4 * M_PI);
}

int sgi_normal_field(const sgi_trimesh *m, double scale, double *n)
{
    int nv = m->nv;
    double *c = malloc(sizeof(double) * (size_t)nv), *a = malloc(sizeof(double) * (size_t)nv);
    double *b = malloc(sizeof(double) * (size_t)nv);
    int rc = -1;
    if (c && a && b) {
        vertex_normals(m, n);
        for (int x = 0; x < 3; x++) { /* each component smoothed as the curvature is */
            for (int i = 0; i < nv; i++)
                c[i] = n[3 * i + x];
            for (int p = 0; p < SGI_DENSITY_SMOOTHING; p++)
                smooth(m, c, a, b);
            for (int i = 0; i < nv; i++)
                n[3 * i + x] = c[i];
        }
        double len = scale * sqrt(area_radius2(m));
        for (int i = 0; i < nv; i++) {
            sg_normalize(n + 3 * i);
            for (int x = 0; x < 3; x++)
                n[3 * i + x] *= len;
        }
        rc = 0;
    }
    free(c), free(a), free(b);
    return rc;
}
