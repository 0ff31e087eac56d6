/* octa_map.c - grid-to-sphere maps and their stretch optimisation. */
#include "octa_map.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "grid_twins.h"
#include "sgi_grid.h"
#include "spherical.h"

void sgi_octa_defaults(sgi_octa_options *o)
{
    o->domain = SGI_DOMAIN_FLAT;
    o->optimize = 1;
    o->coarse = 65;
    o->sweeps = 6;
    o->orient = 1;
}

void sgi_octahedron_point(double n1, double gx, double gy, double p[3])
{
    double u = 2.0 * gx / n1 - 1.0, v = 2.0 * gy / n1 - 1.0;
    double z = 1.0 - fabs(u) - fabs(v);
    if (z < 0) {
        double a = (1.0 - fabs(v)) * (u < 0 ? -1 : 1), b = (1.0 - fabs(u)) * (v < 0 ? -1 : 1);
        u = a;
        v = b;
    }
    p[0] = u;
    p[1] = v;
    p[2] = z;
}

/* ---- the coarse grid as a welded mesh ------------------------------------ */
typedef struct {
    int n, nv, nf;
    int *id;       /* grid sample -> vertex */
    int *f;        /* faces */
    double *dom;   /* domain position per face corner: 9 per face */
    double *s;     /* sphere position per vertex */
    int *vf, *vfo; /* faces around each vertex (CSR) */
} grid_mesh;

/* the quad (x, y)-(x+1, y+1) split along the octahedron's edges */
static void quad(int n, int x, int y, int t[2][3][2])
{
    int a[2] = {x, y}, b[2] = {x + 1, y}, c[2] = {x, y + 1}, d[2] = {x + 1, y + 1};
    int (*q)[3][2] = t;
    if (sgi_grid_cell_slash(n, x, y)) {
        memcpy(q[0][0], a, sizeof a), memcpy(q[0][1], c, sizeof a), memcpy(q[0][2], b, sizeof a);
        memcpy(q[1][0], b, sizeof a), memcpy(q[1][1], c, sizeof a), memcpy(q[1][2], d, sizeof a);
    } else {
        memcpy(q[0][0], a, sizeof a), memcpy(q[0][1], c, sizeof a), memcpy(q[0][2], d, sizeof a);
        memcpy(q[1][0], a, sizeof a), memcpy(q[1][1], d, sizeof a), memcpy(q[1][2], b, sizeof a);
    }
}

static void domain_point(sgi_domain d, int n, int x, int y, double p[3])
{
    if (d == SGI_DOMAIN_FLAT) {
        p[0] = 2.0 * x / (n - 1);
        p[1] = 2.0 * y / (n - 1);
        p[2] = 0;
    } else {
        sgi_octahedron_point(n - 1, x, y, p);
    }
}

static void grid_free(grid_mesh *g)
{
    free(g->id);
    free(g->f);
    free(g->dom);
    free(g->s);
    free(g->vf);
    free(g->vfo);
}

static int grid_build(grid_mesh *g, int n, sgi_domain dom)
{
    memset(g, 0, sizeof *g);
    g->n = n;
    g->id = malloc(sizeof(int) * (size_t)n * n);
    g->f = malloc(sizeof(int) * 6 * (size_t)(n - 1) * (n - 1));
    g->dom = malloc(sizeof(double) * 18 * (size_t)(n - 1) * (n - 1));
    g->s = malloc(sizeof(double) * 3 * (size_t)n * n);
    if (!g->id || !g->f || !g->dom || !g->s)
        return -1;
    for (int y = 0; y < n; y++)
        for (int x = 0; x < n; x++)
            if (!sgi_grid_is_copy(n, x, y)) {
                double *s = g->s + 3 * g->nv;
                sgi_octahedron_point(n - 1, x, y, s);
                sg_normalize(s);
                g->id[y * n + x] = g->nv++;
            }
    sgi_grid_copy_twins(g->id, n, sizeof g->id[0]);
    for (int y = 0; y < n - 1; y++)
        for (int x = 0; x < n - 1; x++) {
            int t[2][3][2];
            quad(n, x, y, t);
            for (int i = 0; i < 2; i++, g->nf++)
                for (int k = 0; k < 3; k++) {
                    g->f[3 * g->nf + k] = g->id[t[i][k][1] * n + t[i][k][0]];
                    domain_point(dom, n, t[i][k][0], t[i][k][1], g->dom + 9 * g->nf + 3 * k);
                }
        }
    /* orient the faces outward on the sphere */
    for (int f = 0; f < g->nf; f++) {
        int *t = g->f + 3 * f;
        if (sg_orient(g->s + 3 * t[0], g->s + 3 * t[1], g->s + 3 * t[2]) < 0) {
            int a = t[1];
            t[1] = t[2];
            t[2] = a;
            double tmp[3];
            memcpy(tmp, g->dom + 9 * f + 3, sizeof tmp);
            memcpy(g->dom + 9 * f + 3, g->dom + 9 * f + 6, sizeof tmp);
            memcpy(g->dom + 9 * f + 6, tmp, sizeof tmp);
        }
    }
    /* faces around each vertex */
    g->vfo = calloc((size_t)g->nv + 1, sizeof(int));
    g->vf = malloc(sizeof(int) * 3 * (size_t)g->nf);
    if (!g->vfo || !g->vf)
        return -1;
    for (int i = 0; i < 3 * g->nf; i++)
        g->vfo[g->f[i] + 1]++;
    for (int v = 0; v < g->nv; v++)
        g->vfo[v + 1] += g->vfo[v];
    int *fill = calloc((size_t)g->nv, sizeof(int));
    if (!fill)
        return -1;
    for (int i = 0; i < 3 * g->nf; i++) {
        int v = g->f[i];
        g->vf[g->vfo[v] + fill[v]++] = i / 3;
    }
    free(fill);
    return 0;
}

/* stretch of the domain-to-sphere map over one face, weighted by its
 * spherical area (Sander's L2 with the sphere as the surface) */
static double face_energy(const grid_mesh *g, int f, int v, const double *x)
{
    const double *s[3], *d[3];
    for (int k = 0; k < 3; k++) {
        int w = g->f[3 * f + k];
        s[k] = w == v ? x : g->s + 3 * w;
        d[k] = g->dom + 9 * f + 3 * k;
    }
    if (!(sg_orient(s[0], s[1], s[2]) > 1e-15))
        return INFINITY;
    double chord = sg_tri_area(s[0], s[1], s[2]), sph = sg_sphere_area(s[0], s[1], s[2]);
    return sg_stretch2(d, s) * (sph / chord) * sph;
}

static double vertex_energy(const grid_mesh *g, int v, const double *x)
{
    double e = 0;
    for (int i = g->vfo[v]; i < g->vfo[v + 1] && e < INFINITY; i++)
        e += face_energy(g, g->vf[i], v, x);
    return e;
}

static void optimize_vertex(grid_mesh *g, int v, double step)
{
    double *p = g->s + 3 * v, t1[3], t2[3], x[3], a[3] = {1, 0, 0};
    if (fabs(p[0]) > 0.6)
        a[0] = 0, a[1] = 1;
    sg_cross(p, a, t1);
    sg_normalize(t1);
    sg_cross(p, t1, t2);
    double e0 = vertex_energy(g, v, p), h = 1e-3 * step, gr[2];
    for (int k = 0; k < 2; k++) {
        double e[2];
        for (int sgn = 0; sgn < 2; sgn++) {
            double d = sgn ? -h : h;
            for (int c = 0; c < 3; c++)
                x[c] = p[c] + d * (k ? t2[c] : t1[c]);
            sg_normalize(x);
            e[sgn] = vertex_energy(g, v, x);
        }
        gr[k] = isfinite(e[0]) && isfinite(e[1]) ? (e[0] - e[1]) / (2 * h) : 0;
    }
    double gl = sqrt(gr[0] * gr[0] + gr[1] * gr[1]);
    if (!(gl > 0))
        return;
    for (double s = step; s > step * 1e-3; s *= 0.5) {
        for (int c = 0; c < 3; c++)
            x[c] = p[c] - s * (gr[0] * t1[c] + gr[1] * t2[c]) / gl;
        sg_normalize(x);
        if (vertex_energy(g, v, x) < e0) {
            memcpy(p, x, sizeof x);
            return;
        }
    }
}

static double efficiency(const grid_mesh *g)
{
    double e = 0, dom = 0;
    for (int f = 0; f < g->nf; f++) {
        e += face_energy(g, f, -1, NULL);
        dom += sg_tri_area(g->dom + 9 * f, g->dom + 9 * f + 3, g->dom + 9 * f + 6);
    }
    /* ideal: uniform, L2^2 = 4 pi / domain area */
    return (4 * M_PI / dom) / (e / (4 * M_PI));
}

/* interpolate the coarse map at fine grid point (fx, fy) in coarse units */
static void interpolate(const grid_mesh *g, sgi_domain dom, double fx, double fy, double out[3])
{
    int n = g->n;
    int x = (int)floor(fx), y = (int)floor(fy);
    if (x >= n - 1)
        x = n - 2;
    if (y >= n - 1)
        y = n - 2;
    double a = fx - x, b = fy - y, w[4];
    const double *p[4] = {g->s + 3 * g->id[y * n + x], g->s + 3 * g->id[y * n + x + 1],
                          g->s + 3 * g->id[(y + 1) * n + x], g->s + 3 * g->id[(y + 1) * n + x + 1]};
    if (dom == SGI_DOMAIN_FLAT) { /* bilinear */
        w[0] = (1 - a) * (1 - b), w[1] = a * (1 - b), w[2] = (1 - a) * b, w[3] = a * b;
    } else if (sgi_grid_cell_slash(n, x, y)) { /* triangle filter, "/" diagonal */
        if (a + b <= 1)
            w[0] = 1 - a - b, w[1] = a, w[2] = b, w[3] = 0;
        else
            w[0] = 0, w[1] = 1 - b, w[2] = 1 - a, w[3] = a + b - 1;
    } else { /* "\" diagonal */
        if (a >= b)
            w[0] = 1 - a, w[1] = a - b, w[2] = 0, w[3] = b;
        else
            w[0] = 1 - b, w[1] = 0, w[2] = b - a, w[3] = a;
    }
    for (int k = 0; k < 3; k++)
        out[k] = w[0] * p[0][k] + w[1] * p[1][k] + w[2] * p[2][k] + w[3] * p[3][k];
    sg_normalize(out);
}

/* g built at size c, optimised coarse to fine: each grid from 9 samples a
 * side up starts from the one before, interpolated, so that its sweeps have
 * only its own finer detail left to smooth (Gauss-Seidel alone is slow on
 * the broad shape) */
static int optimized_grid(grid_mesh *g, int c, const sgi_octa_options *o)
{
    int k = o->optimize && c > 9 ? 9 : c;
    if (grid_build(g, k, o->domain) < 0)
        return -1;
    for (;;) {
        double step = 2.0 / (k - 1);
        for (int s = 0; o->optimize && s < o->sweeps; s++)
            for (int v = 0; v < g->nv; v++)
                optimize_vertex(g, v, step);
        if (k >= c)
            return 0;
        grid_mesh prev = *g;
        k = 2 * k - 1 < c ? 2 * k - 1 : c;
        int rc = grid_build(g, k, o->domain);
        double to_prev = (double)(prev.n - 1) / (k - 1);
        for (int y = 0; rc == 0 && y < k; y++)
            for (int x = 0; x < k; x++)
                if (!sgi_grid_is_copy(k, x, y))
                    interpolate(&prev, o->domain, x * to_prev, y * to_prev, g->s + 3 * g->id[y * k + x]);
        grid_free(&prev);
        if (rc < 0)
            return -1;
    }
}

int sgi_octa_map(int n, const sgi_octa_options *o, double *dir, double *eff)
{
    int c = o->coarse < n ? o->coarse : n;
    grid_mesh g;
    if (optimized_grid(&g, c, o) < 0) {
        grid_free(&g);
        return -1;
    }
    if (eff)
        *eff = efficiency(&g);
    double scale = (double)(c - 1) / (n - 1);
    for (int y = 0; y < n; y++)
        for (int x = 0; x < n; x++) {
            if (sgi_grid_is_copy(n, x, y))
                continue;
            interpolate(&g, o->domain, x * scale, y * scale, dir + 3 * ((size_t)y * n + x));
        }
    /* twins take their canonical sample's point exactly */
    sgi_grid_copy_twins(dir, n, 3 * sizeof(double));
    grid_free(&g);
    return 0;
}
