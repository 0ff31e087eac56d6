/* sphere_param.c - coarse-to-fine spherical embedding with stretch
 * minimisation inside the kernel of every vertex's 1-ring. */
#include "sphere_param.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "density.h"
#include "spherical.h"
#include "sphere_stretch.h"
#include "timer.h"

#define MAX_RING 256

typedef struct {
    const sgi_trimesh *m;
    const sgi_param_options *o;
    sgi_pm *pm;
    double *p;     /* sphere positions */
    int *order;    /* inserted vertices, in insertion order */
    int count;
    int *faces;    /* scratch: the current mesh's faces */
    sgi_barrier barrier;
    double *rho;   /* sampling density asked of each vertex (density.h) */
    double *n;     /* the scaled normal of each vertex, or NULL (o->normals 0) */
} embed;

void sgi_param_defaults(sgi_param_options *o)
{
    o->growth = 1.5;
    o->tolerance = 1e-3;
    o->max_sweeps = 20;
    o->final_sweeps = 3;
    o->barrier = 5e-6;
    o->density = SGI_DENSITY_EXPONENT;
    o->normals = SGI_NORMAL_SCALE;
    o->progress = NULL;
    o->progress_ctx = NULL;
}

/* a face is usable while it is positively oriented, relative to its size
 * (the orientation determinant is twice the chord triangle's area) */
static int oriented(const double *a, const double *b, const double *c, double *l2)
{
    double n[3];
    sg_tri_normal(a, b, c, n);
    double o = sg_dot(n, a), l = sg_dot(n, n);
    *l2 = l; /* (twice the chord triangle's area)^2 */
    return o > 0 && o * o > 1e-24 * l;
}

static int positive(const double *a, const double *b, const double *c)
{
    double l2;
    return oriented(a, b, c, &l2);
}

/* a vertex's 1-ring, with the surface side of each face around it
 * (v, ring[i], ring[i + 1]) and its weight: the part of the energy that
 * moving v does not change */
typedef struct {
    int v, n;
    int ring[MAX_RING];
    sgi_tri_surface s[MAX_RING];
    double w[MAX_RING];
} vertex_ring;

/* the surface side and weight of face (ia, ib, ic): a face asking for
 * density r wants r times the sphere area its surface area alone would
 * get, so its energy is weighted by r^2 */
static double face_surface(const embed *e, int ia, int ib, int ic, sgi_tri_surface *S)
{
    const double *q = e->m->v, *n = e->n;
    sgi_tri_surface_of(q + 3 * ia, q + 3 * ib, q + 3 * ic, n ? n + 3 * ia : NULL,
                       n ? n + 3 * ib : NULL, n ? n + 3 * ic : NULL, S);
    double r = (e->rho[ia] + e->rho[ib] + e->rho[ic]) / 3;
    return r * r;
}

/* the weighted energy of face (a, b, c) against its surface side S
 * (INFINITY if it folds) */
static double face_energy(const embed *e, const double *a, const double *b, const double *c,
                          double w, const sgi_tri_surface *S)
{
    double l2; /* the orientation test's cross product gives the chord area too */
    return oriented(a, b, c, &l2) ? w * sgi_tri_energy_chord(&e->barrier, a, b, c, S, 0.5 * sqrt(l2))
                                  : INFINITY;
}

/* v's ring, or 0 if it has fewer than three vertices */
static int ring_of(const embed *e, int v, vertex_ring *R)
{
    R->v = v;
    R->n = sgi_pm_ring(e->pm, v, R->ring, MAX_RING);
    if (R->n < 3)
        return 0;
    for (int i = 0; i < R->n; i++)
        R->w[i] = face_surface(e, v, R->ring[i], R->ring[(i + 1) % R->n], &R->s[i]);
    return 1;
}

/* energy of the faces around R's vertex with it at x (INFINITY if any folds) */
static double vertex_energy(const embed *e, const double *x, const vertex_ring *R)
{
    double sum = 0;
    for (int i = 0; i < R->n && sum < INFINITY; i++) {
        const double *a = e->p + 3 * R->ring[i], *b = e->p + 3 * R->ring[(i + 1) % R->n];
        sum += face_energy(e, x, a, b, R->w[i], &R->s[i]);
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

/* One step for vertex v: a Newton step on the energy over the tangent
 * plane (gradient and Hessian by finite differences), halved until it
 * lowers the energy; a gradient step where the Hessian is not positive.
 * The energy is infinite outside the kernel, so no step leaves it. */
static int step_vertex(embed *e, const vertex_ring *R, double *e0)
{
    double *p = e->p + 3 * R->v, t1[3], t2[3], x[3];
    const int *ring = R->ring, n = R->n;
    double len = 0, mn = INFINITY;
    for (int i = 0; i < n; i++) {
        double d = sqrt((e->p[3 * ring[i]] - p[0]) * (e->p[3 * ring[i]] - p[0]) +
                        (e->p[3 * ring[i] + 1] - p[1]) * (e->p[3 * ring[i] + 1] - p[1]) +
                        (e->p[3 * ring[i] + 2] - p[2]) * (e->p[3 * ring[i] + 2] - p[2]));
        len += d / n;
        mn = d < mn ? d : mn;
    }
    if (!(mn > 0))
        return 0;
    tangent_basis(p, t1, t2);
    double h = 1e-4 * mn, E[2][2];
    for (int k = 0; k < 2; k++)
        for (int s = 0; s < 2; s++) {
            double d = s ? -h : h;
            moved(p, t1, t2, k ? 0 : d, k ? d : 0, x);
            E[k][s] = vertex_energy(e, x, R);
        }
    double g[2], H[3] = {0, 0, 0};
    int newton = 1;
    for (int k = 0; k < 2; k++) {
        if (isfinite(E[k][0]) && isfinite(E[k][1])) {
            g[k] = (E[k][0] - E[k][1]) / (2 * h);
            H[2 * k] = (E[k][0] - 2 * *e0 + E[k][1]) / (h * h);
        } else {
            g[k] = isfinite(E[k][0]) ? (E[k][0] - *e0) / h : isfinite(E[k][1]) ? (*e0 - E[k][1]) / h : 0;
            newton = 0;
        }
    }
    double gl = sqrt(g[0] * g[0] + g[1] * g[1]);
    if (!(gl > 0))
        return 0;
    double du, dv;
    if (newton) {
        moved(p, t1, t2, h, h, x);
        double ehh = vertex_energy(e, x, R);
        H[1] = (ehh - E[0][0] - E[1][0] + *e0) / (h * h);
        double det = H[0] * H[2] - H[1] * H[1];
        newton = isfinite(ehh) && H[0] > 0 && det > 0;
        if (newton) {
            du = -(H[2] * g[0] - H[1] * g[1]) / det;
            dv = -(H[0] * g[1] - H[1] * g[0]) / det;
        }
    }
    double dl;
    if (!newton || !((dl = sqrt(du * du + dv * dv)) > 0)) {
        du = -g[0] / gl * 0.25 * len, dv = -g[1] / gl * 0.25 * len;
        dl = 0.25 * len;
    }
    if (dl > 0.5 * len) { /* never more than half a ring edge at once */
        du *= 0.5 * len / dl, dv *= 0.5 * len / dl;
        dl = 0.5 * len;
    }
    for (; dl > 1e-7 * mn; dl *= 0.5, du *= 0.5, dv *= 0.5) {
        moved(p, t1, t2, du, dv, x);
        double e1 = vertex_energy(e, x, R);
        if (e1 < *e0) {
            /* the full step helped: a longer one may help more (far from
             * the minimum, as when a sliver opens, Newton steps are short) */
            double xb[3];
            while (dl < 0.25 * len) {
                dl *= 2, du *= 2, dv *= 2;
                moved(p, t1, t2, du, dv, xb);
                double e2 = vertex_energy(e, xb, R);
                if (!(e2 < e1))
                    break;
                e1 = e2;
                memcpy(x, xb, sizeof xb);
            }
            memcpy(p, x, sizeof x);
            *e0 = e1;
            return 1;
        }
    }
    return 0;
}

static void optimize_vertex(embed *e, int v, int iterations)
{
    vertex_ring R;
    if (!ring_of(e, v, &R))
        return;
    double e0 = vertex_energy(e, e->p + 3 * v, &R);
    if (!isfinite(e0))
        return;
    for (int i = 0; i < iterations && step_vertex(e, &R, &e0); i++)
        ;
}

static int feasible(const embed *e, const double *x, const int *ring, int n)
{
    for (int i = 0; i < n; i++)
        if (!positive(x, e->p + 3 * ring[i], e->p + 3 * ring[(i + 1) % n]))
            return 0;
    return 1;
}

/* a point just off ring vertex ring[at], inside the wedge between its two
 * ring edges; 0 if the kernel does not reach there */
static int place_near(const embed *e, const int *ring, int n, int at, double *x)
{
    const double *p1 = e->p + 3 * ring[at], *pa = e->p + 3 * ring[(at + n - 1) % n],
                 *pb = e->p + 3 * ring[(at + 1) % n];
    double ta[3], tb[3], d[3], c[3];
    for (int k = 0; k < 3; k++) {
        ta[k] = pa[k] - p1[k] * sg_dot(pa, p1);
        tb[k] = pb[k] - p1[k] * sg_dot(pb, p1);
    }
    sg_normalize(ta);
    sg_normalize(tb);
    /* ring order a, v1, b runs counter-clockwise around the new vertex:
     * the wedge is convex at v1 when a, v1, b turn left */
    double sign = sg_orient(pa, p1, pb) > 0 ? 1 : -1;
    for (int k = 0; k < 3; k++)
        d[k] = sign * (ta[k] + tb[k]);
    if (sqrt(sg_dot(d, d)) < 1e-12) /* straight: go sideways */
        sg_cross(p1, ta, d);
    sg_normalize(d);
    double len = fmin(sqrt((pa[0] - p1[0]) * (pa[0] - p1[0]) + (pa[1] - p1[1]) * (pa[1] - p1[1]) +
                           (pa[2] - p1[2]) * (pa[2] - p1[2])),
                      sqrt((pb[0] - p1[0]) * (pb[0] - p1[0]) + (pb[1] - p1[1]) * (pb[1] - p1[1]) +
                           (pb[2] - p1[2]) * (pb[2] - p1[2])));
    /* down to 1e-15 of the edge: a neighbouring face squeezed to an
     * orientation of 1e-9 (small patched parts of boeing, mushroom) leaves a
     * wedge that thin */
    for (double t = 0.25 * len; t > 1e-15 * len; t *= 0.5) {
        for (int k = 0; k < 3; k++)
            c[k] = p1[k] + t * d[k];
        sg_normalize(c);
        if (feasible(e, c, ring, n)) {
            memcpy(x, c, sizeof c);
            return 1;
        }
    }
    return 0;
}

/* A point inside the kernel of v0's ring: the ring's centroid when that
 * works, else a point just off v1 inside the wedge between its ring edges
 * (the kernel is never empty next to v1), else next to another ring
 * vertex. */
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
    int at = 0;
    for (int i = 0; i < n; i++)
        if (ring[i] == s->v1)
            at = i;
    for (int i = 0; i < n; i++)
        if (place_near(e, ring, n, (at + i) % n, x))
            return 0;
    return -1;
}

static void progress(const sgi_param_options *o, int done, int total)
{
    if (o->progress)
        o->progress(o->progress_ctx, "parametrization", done, total);
}

/* the energy of the current mesh */
static double level_energy(embed *e)
{
    int nf = sgi_pm_faces(e->pm, e->faces, 2 * e->m->nv);
    double sum = 0;
    const double *p = e->p;
    for (int i = 0; i < nf; i++) {
        const int *t = e->faces + 3 * i;
        const double *a = p + 3 * t[0], *b = p + 3 * t[1], *c = p + 3 * t[2];
        sgi_tri_surface S;
        double w = face_surface(e, t[0], t[1], t[2], &S);
        sum += face_energy(e, a, b, c, w, &S);
    }
    return sum;
}

/* Global passes over every vertex inserted so far, until a pass lowers the
 * energy by less than the tolerance. */
static void global_passes(embed *e, int max_sweeps)
{
    /* the barrier's scale follows the current mesh's area */
    int nf = sgi_pm_faces(e->pm, e->faces, 2 * e->m->nv);
    double area = 0;
    const double *q = e->m->v;
    for (int i = 0; i < nf; i++)
        area += sg_tri_area(q + 3 * e->faces[3 * i], q + 3 * e->faces[3 * i + 1], q + 3 * e->faces[3 * i + 2]);
    e->barrier.s2 = area / (4 * M_PI);
    double before = level_energy(e);
    for (int k = 0; k < max_sweeps; k++) {
        for (int i = 0; i < e->count; i++)
            optimize_vertex(e, e->order[i], 2);
        double after = level_energy(e);
        if (!(before - after > e->o->tolerance * after))
            break;
        before = after;
    }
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

/* Replays the vertex splits; returns 0, or -1 with err. */
static int embed_all(embed *e, char *err, size_t errlen)
{
    const sgi_param_options *o = e->o;
    int next_global = 6, ns = sgi_pm_num_splits(e->pm);
    place_base(e);
    global_passes(e, o->max_sweeps);
    for (int i; (i = sgi_pm_refine(e->pm)) >= 0;) {
        sgi_vsplit s = sgi_pm_split(e->pm, i);
        if (place(e, &s) < 0) {
            snprintf(err, errlen, "no point inside the kernel of vertex %d's 1-ring (split %d of %d)",
                     s.v0, i, ns);
            return -1;
        }
        e->order[e->count++] = s.v0;
        /* local: the new vertex and its neighbours */
        int ring[MAX_RING];
        int n = sgi_pm_ring(e->pm, s.v0, ring, MAX_RING);
        for (int pass = 0; pass < 2; pass++) {
            optimize_vertex(e, s.v0, 3);
            for (int j = 0; j < n; j++)
                optimize_vertex(e, ring[j], 1);
        }
        if (e->count >= next_global) {
            global_passes(e, o->max_sweeps);
            next_global = (int)(e->count * o->growth) + 1;
            progress(o, e->count, e->m->nv);
        }
    }
    global_passes(e, o->final_sweeps);
    progress(o, e->count, e->m->nv);
    if (e->count != e->m->nv) {
        snprintf(err, errlen, "%d of %d vertices reached the sphere", e->count, e->m->nv);
        return -1;
    }
    return 0;
}

int sgi_sphere_parametrize(const sgi_trimesh *m, const sgi_param_options *o, double *sphere,
                           sgi_param_stats *stats, char *err, size_t errlen)
{
    sgi_param_stats dummy;
    if (!stats)
        stats = &dummy;
    memset(stats, 0, sizeof *stats);
    if (!(o->barrier >= 0 && o->barrier < INFINITY && o->density >= 0 && o->density < INFINITY &&
          o->normals >= 0 && o->normals < INFINITY)) {
        snprintf(err, errlen, "parametrization options: barrier %g, density %g, normals %g (each "
                 "finite, 0 or more)", o->barrier, o->density, o->normals);
        return -1;
    }
    double t0 = sgi_seconds();
    sgi_pm *pm = sgi_pm_build(m, err, errlen);
    if (!pm)
        return -1;
    double t1 = sgi_seconds();
    embed e = {m, o, pm, sphere, malloc(sizeof(int) * (size_t)m->nv), 0,
               malloc(sizeof(int) * 6 * (size_t)m->nv), {o->barrier, 1},
               malloc(sizeof(double) * (size_t)m->nv),
               o->normals > 0 ? malloc(sizeof(double) * 3 * (size_t)m->nv) : NULL};
    int rc = -1;
    if (!e.order || !e.faces || !e.rho || sgi_sampling_density(m, o->density, e.rho) < 0 ||
        (o->normals > 0 && (!e.n || sgi_normal_field(m, o->normals, e.n) < 0)))
        snprintf(err, errlen, "out of memory");
    else if (embed_all(&e, err, errlen) == 0) {
        if (sgi_sphere_check(m, sphere, stats) < 0)
            snprintf(err, errlen,
                     "the spherical map is not one-to-one (smallest orientation %g, area error %g)",
                     stats->min_orientation, stats->area_error);
        else
            rc = 0;
    }
    stats->seconds_simplify = t1 - t0;
    stats->seconds_embed = sgi_seconds() - t1;
    if (rc == 0)
        stats->stretch_efficiency = sgi_sphere_stretch_efficiency(m, sphere);
    free(e.order);
    free(e.faces);
    free(e.rho);
    free(e.n);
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
    const double *q = m->v;
    for (int f = 0; f < m->nf; f++) {
        const int *t = m->f + 3 * f;
        num += sgi_tri_stretch(p + 3 * t[0], p + 3 * t[1], p + 3 * t[2], q + 3 * t[0], q + 3 * t[1],
                               q + 3 * t[2]);
        area += sg_tri_area(q + 3 * t[0], q + 3 * t[1], q + 3 * t[2]);
    }
    return num > 0 ? area * area / (4 * M_PI * num) : 0;
}
