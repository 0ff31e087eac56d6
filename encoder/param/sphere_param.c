/* sphere_param.c - coarse-to-fine spherical embedding with stretch
 * minimisation inside the kernel of every vertex's 1-ring. */
#include "sphere_param.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "timer.h"
#include <unistd.h>

#include "spherical.h"

#define MAX_RING 256
#define MIN_ORIENT 1e-17 /* smallest accepted triangle orientation */

typedef struct {
    const sgi_trimesh *m;
    sgi_pm *pm;
    double *p;      /* sphere positions */
    char *present;  /* inserted so far */
    int *order;     /* inserted vertices, in insertion order */
    int count;
} embed;

void sgi_param_defaults(sgi_param_options *o)
{
    o->final_sweeps = 12;
    o->verbose = 0;
}

/* stretch energy of one face: squared L2 stretch of the sphere-to-surface
 * map, measured per unit of spherical area, times the surface area */
static double face_energy(const double *a, const double *b, const double *c, const double *qa,
                          const double *qb, const double *qc)
{
    if (!(sg_orient(a, b, c) > MIN_ORIENT))
        return INFINITY;
    const double *d[3] = {a, b, c}, *s[3] = {qa, qb, qc};
    double chord = sg_tri_area(a, b, c), sph = sg_sphere_area(a, b, c);
    return sg_stretch2(d, s) * (chord / sph) * sg_tri_area(qa, qb, qc);
}

/* energy of the faces around v with v at x (INFINITY if any folds) */
static double vertex_energy(const embed *e, int v, const double *x, const int *ring, int n)
{
    const double *q = e->m->v;
    double sum = 0;
    for (int i = 0; i < n; i++) {
        int a = ring[i], b = ring[(i + 1) % n];
        sum += face_energy(x, e->p + 3 * a, e->p + 3 * b, q + 3 * v, q + 3 * a, q + 3 * b);
        if (sum == INFINITY)
            break;
    }
    return sum;
}

static void tangent_basis(const double *p, double t1[3], double t2[3])
{
    double a[3] = {1, 0, 0};
    if (fabs(p[0]) > 0.6)
        a[0] = 0, a[1] = 1;
    sg_cross(p, a, t1);
    sg_normalize(t1);
    sg_cross(p, t1, t2);
}

/* x = normalize(p + u t1 + v t2) */
static void moved(const double *p, const double *t1, const double *t2, double u, double v,
                  double *x)
{
    for (int k = 0; k < 3; k++)
        x[k] = p[k] + u * t1[k] + v * t2[k];
    sg_normalize(x);
}

/* Gradient steps with a backtracking line search that never leaves the
 * kernel (any point with all faces positive keeps the map one-to-one). */
static void optimize_vertex(embed *e, int v, int iterations)
{
    int ring[MAX_RING];
    int n = sgi_pm_ring(e->pm, v, ring, MAX_RING);
    if (n < 3)
        return;
    double *p = e->p + 3 * v, t1[3], t2[3], x[3];
    double e0 = vertex_energy(e, v, p, ring, n);
    if (!isfinite(e0))
        return;
    for (int iter = 0; iter < iterations; iter++) {
        double len = 0, mn = INFINITY;
        for (int i = 0; i < n; i++) {
            const double *w = e->p + 3 * ring[i];
            double d = sqrt((w[0] - p[0]) * (w[0] - p[0]) + (w[1] - p[1]) * (w[1] - p[1]) +
                            (w[2] - p[2]) * (w[2] - p[2]));
            len += d / n;
            mn = d < mn ? d : mn;
        }
        if (!(mn > 0))
            return;
        tangent_basis(p, t1, t2);
        double h = 1e-4 * mn, g[2];
        for (int k = 0; k < 2; k++) {
            moved(p, t1, t2, k == 0 ? h : 0, k == 1 ? h : 0, x);
            double ep = vertex_energy(e, v, x, ring, n);
            moved(p, t1, t2, k == 0 ? -h : 0, k == 1 ? -h : 0, x);
            double em = vertex_energy(e, v, x, ring, n);
            if (!isfinite(ep) || !isfinite(em))
                g[k] = isfinite(ep) ? (ep - e0) / h : isfinite(em) ? (e0 - em) / h : 0;
            else
                g[k] = (ep - em) / (2 * h);
        }
        double gl = sqrt(g[0] * g[0] + g[1] * g[1]);
        if (!(gl > 0))
            return;
        int moved_ok = 0;
        for (double s = 0.5 * len; s > 1e-6 * mn; s *= 0.5) {
            moved(p, t1, t2, -s * g[0] / gl, -s * g[1] / gl, x);
            double e1 = vertex_energy(e, v, x, ring, n);
            if (e1 < e0) {
                memcpy(p, x, sizeof x);
                e0 = e1;
                moved_ok = 1;
                break;
            }
        }
        if (!moved_ok)
            return;
    }
}

static int feasible(const embed *e, const double *x, const int *ring, int n)
{
    for (int i = 0; i < n; i++)
        if (!(sg_orient(x, e->p + 3 * ring[i], e->p + 3 * ring[(i + 1) % n]) > MIN_ORIENT))
            return 0;
    return 1;
}

/* A point inside the kernel of v0's ring: the ring's centroid when that
 * works, else a point just off v1 inside the wedge between the ring edges
 * at v1 (the kernel is never empty next to v1). */
static int place(embed *e, const sgi_vsplit *s)
{
    int ring[MAX_RING];
    int n = sgi_pm_ring(e->pm, s->v0, ring, MAX_RING);
    if (n < 3)
        return -1;
    double *x = e->p + 3 * s->v0, c[3] = {0, 0, 0};
    for (int i = 0; i < n; i++)
        for (int k = 0; k < 3; k++)
            c[k] += e->p[3 * ring[i] + k];
    sg_normalize(c);
    if (feasible(e, c, ring, n)) {
        memcpy(x, c, sizeof c);
        return 0;
    }
    int at = -1;
    for (int i = 0; i < n; i++)
        if (ring[i] == s->v1)
            at = i;
    if (at < 0)
        return -1;
    const double *p1 = e->p + 3 * s->v1, *pa = e->p + 3 * ring[(at + n - 1) % n],
                 *pb = e->p + 3 * ring[(at + 1) % n];
    double ta[3], tb[3], d[3];
    for (int k = 0; k < 3; k++) {
        ta[k] = pa[k] - p1[k] * sg_dot(pa, p1);
        tb[k] = pb[k] - p1[k] * sg_dot(pb, p1);
    }
    sg_normalize(ta);
    sg_normalize(tb);
    /* ring order a, v1, b runs counter-clockwise around v0: the wedge is
     * convex at v1 when a, v1, b turn left */
    double sign = sg_orient(pa, p1, pb) > 0 ? 1 : -1;
    for (int k = 0; k < 3; k++)
        d[k] = sign * (ta[k] + tb[k]);
    if (sqrt(sg_dot(d, d)) < 1e-12) { /* straight: go sideways */
        sg_cross(p1, ta, d);
    }
    sg_normalize(d);
    double len = fmin(sqrt((pa[0] - p1[0]) * (pa[0] - p1[0]) + (pa[1] - p1[1]) * (pa[1] - p1[1]) +
                           (pa[2] - p1[2]) * (pa[2] - p1[2])),
                      sqrt((pb[0] - p1[0]) * (pb[0] - p1[0]) + (pb[1] - p1[1]) * (pb[1] - p1[1]) +
                           (pb[2] - p1[2]) * (pb[2] - p1[2])));
    for (double t = 0.25 * len; t > 1e-12 * len; t *= 0.5) {
        for (int k = 0; k < 3; k++)
            c[k] = p1[k] + t * d[k];
        sg_normalize(c);
        if (feasible(e, c, ring, n)) {
            memcpy(x, c, sizeof c);
            return 0;
        }
    }
    return -1;
}

/* progress on stderr: a running count on a terminal, quarters otherwise */
static void progress(const sgi_param_options *o, int done, int total)
{
    static int quarter;
    if (!o->verbose)
        return;
    if (isatty(2)) {
        fprintf(stderr, "\rsgi-encode: parametrization %d/%d vertices", done, total);
    } else if (4L * done >= (long)(quarter + 1) * total && quarter < 3) {
        quarter = (int)(4L * done / total);
        fprintf(stderr, "sgi-encode: parametrization %d/%d vertices\n", done, total);
    }
}

static void sweep(embed *e)
{
    for (int i = 0; i < e->count; i++)
        optimize_vertex(e, e->order[i], 2);
}

/* the base tetrahedron on a regular tetrahedron, positively oriented */
static void place_base(embed *e)
{
    int bv[4], bf[12];
    sgi_pm_base(e->pm, bv, bf);
    static const double t[4][3] = {{1, 1, 1}, {1, -1, -1}, {-1, 1, -1}, {-1, -1, 1}};
    for (int i = 0; i < 4; i++) {
        for (int k = 0; k < 3; k++)
            e->p[3 * bv[i] + k] = t[i][k] / sqrt(3.0);
        e->present[bv[i]] = 1;
        e->order[e->count++] = bv[i];
    }
    const double *a = e->p + 3 * bf[0], *b = e->p + 3 * bf[1], *c = e->p + 3 * bf[2];
    if (sg_orient(a, b, c) < 0) { /* mirror: swap two vertices */
        for (int k = 0; k < 3; k++) {
            double tmp = e->p[3 * bv[0] + k];
            e->p[3 * bv[0] + k] = e->p[3 * bv[1] + k];
            e->p[3 * bv[1] + k] = tmp;
        }
    }
}

int sgi_sphere_parametrize(const sgi_trimesh *m, const sgi_param_options *o, double *sphere,
                           sgi_param_stats *stats, char *err, size_t errlen)
{
    sgi_param_stats dummy;
    if (!stats)
        stats = &dummy;
    memset(stats, 0, sizeof *stats);
    double t0 = sgi_seconds();
    sgi_pm *pm = sgi_pm_build(m, err, errlen);
    if (!pm)
        return -1;
    double t1 = sgi_seconds();
    embed e = {m, pm, sphere, calloc((size_t)m->nv, 1), malloc(sizeof(int) * (size_t)m->nv), 0};
    int rc = -1;
    if (!e.present || !e.order) {
        snprintf(err, errlen, "out of memory");
        goto done;
    }
    place_base(&e);
    int next_global = 6, ns = sgi_pm_num_splits(pm);
    for (int i; (i = sgi_pm_refine(pm)) >= 0;) {
        sgi_vsplit s = sgi_pm_split(pm, i);
        if (place(&e, &s) < 0) {
            snprintf(err, errlen, "no point inside the kernel of vertex %d's 1-ring (split %d of %d)",
                     s.v0, i, ns);
            goto done;
        }
        e.present[s.v0] = 1;
        e.order[e.count++] = s.v0;
        /* local: the new vertex and its neighbours */
        int ring[MAX_RING];
        int n = sgi_pm_ring(pm, s.v0, ring, MAX_RING);
        for (int pass = 0; pass < 2; pass++) {
            optimize_vertex(&e, s.v0, 3);
            for (int j = 0; j < n; j++)
                optimize_vertex(&e, ring[j], 1);
        }
        if (e.count >= next_global) {
            sweep(&e);
            next_global = (int)(e.count * 1.5) + 1;
            progress(o, e.count, m->nv);
        }
    }
    for (int k = 0; k < o->final_sweeps; k++)
        sweep(&e);
    if (o->verbose)
        fprintf(stderr, "%ssgi-encode: parametrization %d/%d vertices, done\n",
                isatty(2) ? "\r" : "", e.count, m->nv);
    if (e.count != m->nv) {
        snprintf(err, errlen, "%d of %d vertices reached the sphere", e.count, m->nv);
        goto done;
    }
    if (sgi_sphere_check(m, sphere, stats) < 0) {
        snprintf(err, errlen,
                 "the spherical map is not one-to-one (smallest orientation %g, area error %g)",
                 stats->min_orientation, stats->area_error);
        goto done;
    }
    stats->stretch_efficiency = sgi_sphere_stretch_efficiency(m, sphere);
    rc = 0;
done:
    stats->seconds_simplify = t1 - t0;
    stats->seconds_embed = sgi_seconds() - t1;
    free(e.present);
    free(e.order);
    sgi_pm_free(pm);
    return rc;
}

int sgi_sphere_check(const sgi_trimesh *m, const double *p, sgi_param_stats *stats)
{
    double area = 0, mn = INFINITY;
    for (int f = 0; f < m->nf; f++) {
        const double *a = p + 3 * m->f[3 * f], *b = p + 3 * m->f[3 * f + 1], *c = p + 3 * m->f[3 * f + 2];
        double o = sg_orient(a, b, c);
        if (o < mn)
            mn = o;
        area += sg_sphere_area(a, b, c);
    }
    stats->min_orientation = mn;
    stats->area_error = fabs(area - 4 * M_PI);
    return mn > 0 && stats->area_error < 1e-6 ? 0 : -1;
}

double sgi_sphere_stretch_efficiency(const sgi_trimesh *m, const double *p)
{
    double num = 0, area = 0;
    for (int f = 0; f < m->nf; f++) {
        const int *t = m->f + 3 * f;
        const double *q = m->v;
        double e = face_energy(p + 3 * t[0], p + 3 * t[1], p + 3 * t[2], q + 3 * t[0], q + 3 * t[1],
                               q + 3 * t[2]);
        num += e;
        area += sg_tri_area(q + 3 * t[0], q + 3 * t[1], q + 3 * t[2]);
    }
    double l2 = sqrt(num / area);
    return sqrt(area / (4 * M_PI)) / l2;
}
