/* hole_mask.c - the samples in a part's holes, grown until the rest of the
 * grid is a surface. */
#include "hole_mask.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "sgi_grid.h"
#include "surface_distance.h"

/* A patch sample `keep` sample spacings from the rim or nearer is kept:
 * the triangles between the last kept sample and the first hole sample
 * are dropped, so with half a spacing a coarse decode fell short of the
 * rim and measured farther, while a fine one, close to the rim, measured
 * farther with a whole spacing of patch beyond it (BENCHMARKS.md, "Holes
 * and parts"): a spacing up to 3000 bytes, half from 12000 on, between
 * them by the budget's logarithm. */
double sgi_rim_keep(size_t share)
{
    double t = log((double)share / 3000.0) / log(4.0);
    return t <= 0 ? 1.0 : t >= 1 ? 0.5 : 1.0 - 0.5 * t;
}

/* The grid's triangles over canonical samples (boundary twins as one
 * vertex), and each vertex's triangles. */
typedef struct {
    int n, nt;
    int *tri;         /* nt x 3 sample indices, canonical */
    int *first, *inc; /* triangles of vertex v: inc[first[v] .. first[v + 1]) */
} grid_mesh;

static int canonical(int n, int x, int y)
{
    sgi_grid_canonical(n, &x, &y);
    return y * n + x;
}

static void grid_mesh_free(grid_mesh *g)
{
    free(g->tri);
    free(g->first);
    free(g->inc);
}

static int grid_mesh_init(grid_mesh *g, int n)
{
    size_t nn = (size_t)n * n;
    g->n = n;
    g->nt = 2 * (n - 1) * (n - 1);
    g->tri = malloc(sizeof(int) * 3 * (size_t)g->nt);
    g->first = calloc(nn + 1, sizeof(int));
    g->inc = malloc(sizeof(int) * 3 * (size_t)g->nt);
    if (!g->tri || !g->first || !g->inc) {
        grid_mesh_free(g);
        return -1;
    }
    int *t = g->tri;
    for (int y = 0; y < n - 1; y++)
        for (int x = 0; x < n - 1; x++) {
            int a = canonical(n, x, y), b = canonical(n, x + 1, y), c = canonical(n, x, y + 1),
                d = canonical(n, x + 1, y + 1);
            int q[6] = {a, c, b, b, c, d}, r[6] = {a, c, d, a, d, b};
            memcpy(t, sgi_grid_cell_slash(n, x, y) ? q : r, sizeof q);
            t += 6;
        }
    for (int i = 0; i < 3 * g->nt; i++)
        g->first[g->tri[i] + 1]++;
    for (size_t v = 0; v < nn; v++)
        g->first[v + 1] += g->first[v];
    int *fill = malloc(sizeof(int) * nn);
    if (!fill) {
        grid_mesh_free(g);
        return -1;
    }
    memcpy(fill, g->first, sizeof(int) * nn);
    for (int i = 0; i < 3 * g->nt; i++)
        g->inc[fill[g->tri[i]]++] = i / 3;
    free(fill);
    return 0;
}

static int kept(const grid_mesh *g, const uint8_t *hole, int t)
{
    const int *v = g->tri + 3 * t;
    return !hole[v[0]] && !hole[v[1]] && !hole[v[2]];
}

static int shares_other(const grid_mesh *g, int t, int u, int v)
{
    const int *a = g->tri + 3 * t, *b = g->tri + 3 * u;
    for (int i = 0; i < 3; i++)
        if (a[i] != v && (a[i] == b[0] || a[i] == b[1] || a[i] == b[2]))
            return 1;
    return 0;
}

static int root(int *p, int i)
{
    while (p[i] != i)
        i = p[i] = p[p[i]];
    return i;
}

/* fans of kept triangles around vertex v: 0, 1, or more (a pinch) */
static int fans(const grid_mesh *g, const uint8_t *hole, int v)
{
    int t[16], k = 0, p[16];
    for (int i = g->first[v]; i < g->first[v + 1] && k < 16; i++)
        if (kept(g, hole, g->inc[i]))
            t[k++] = g->inc[i];
    for (int i = 0; i < k; i++)
        p[i] = i;
    for (int i = 0; i < k; i++)
        for (int j = i + 1; j < k; j++)
            if (shares_other(g, t[i], t[j], v))
                p[root(p, i)] = root(p, j);
    int count = 0;
    for (int i = 0; i < k; i++)
        count += root(p, i) == i;
    return count;
}

/* the triangle across edge (a, b) from t, or -1 */
static int across(const grid_mesh *g, int t, int a, int b)
{
    for (int i = g->first[a]; i < g->first[a + 1]; i++) {
        int u = g->inc[i];
        const int *w = g->tri + 3 * u;
        if (u != t && (w[0] == b || w[1] == b || w[2] == b))
            return u;
    }
    return -1;
}

/* label[t]: the piece of kept triangle t (-1 for dropped); the count */
static int pieces_of(const grid_mesh *g, const uint8_t *hole, int *label, int *stack)
{
    int count = 0;
    for (int t = 0; t < g->nt; t++)
        label[t] = -1;
    for (int t0 = 0; t0 < g->nt; t0++) {
        if (label[t0] >= 0 || !kept(g, hole, t0))
            continue;
        int top = 0;
        stack[top++] = t0;
        label[t0] = count;
        while (top) {
            int t = stack[--top];
            for (int e = 0; e < 3; e++) {
                int u = across(g, t, g->tri[3 * t + e], g->tri[3 * t + (e + 1) % 3]);
                if (u >= 0 && label[u] < 0 && kept(g, hole, u)) {
                    label[u] = count;
                    stack[top++] = u;
                }
            }
        }
        count++;
    }
    return count;
}

/* Drop every vertex that no kept triangle of the largest piece uses, or
 * where two fans meet; returns how many changed. */
static long grow(const grid_mesh *g, uint8_t *hole, int *label, int *stack)
{
    int np = pieces_of(g, hole, label, stack);
    long changed = 0, *size = calloc((size_t)np + 1, sizeof(long));
    if (!size)
        return -1;
    for (int t = 0; t < g->nt; t++)
        if (label[t] >= 0)
            size[label[t]]++;
    int big = 0;
    for (int i = 1; i < np; i++)
        if (size[i] > size[big])
            big = i;
    free(size);
    size_t nn = (size_t)g->n * g->n;
    for (size_t v = 0; v < nn; v++) {
        if (hole[v] || g->first[v] == g->first[v + 1])
            continue;
        int in_big = 0;
        for (int i = g->first[v]; i < g->first[v + 1]; i++)
            in_big |= label[g->inc[i]] == big;
        if (!in_big || fans(g, hole, (int)v) > 1) {
            hole[v] = 1;
            changed++;
        }
    }
    return changed;
}

/* boundary loops of the kept triangles (a surface: one boundary cycle
 * through each boundary vertex) */
static int loops_of(const grid_mesh *g, const uint8_t *hole, int *p)
{
    size_t nn = (size_t)g->n * g->n;
    for (size_t v = 0; v < nn; v++)
        p[v] = -1;
    for (int t = 0; t < g->nt; t++) {
        if (!kept(g, hole, t))
            continue;
        for (int e = 0; e < 3; e++) {
            int a = g->tri[3 * t + e], b = g->tri[3 * t + (e + 1) % 3], u = across(g, t, a, b);
            if (u >= 0 && kept(g, hole, u))
                continue;
            if (p[a] < 0)
                p[a] = a;
            if (p[b] < 0)
                p[b] = b;
            p[root(p, a)] = root(p, b);
        }
    }
    int loops = 0;
    for (size_t v = 0; v < nn; v++)
        loops += p[v] == (int)v;
    return loops;
}

int sgi_grid_surface_counts(const uint8_t *hole_in, int n, int *loops, int *pieces)
{
    grid_mesh g;
    size_t nn = (size_t)n * n;
    uint8_t *hole = calloc(nn, 1);
    int *label = NULL, *stack = NULL, *p = NULL;
    if (!hole || grid_mesh_init(&g, n) < 0) {
        free(hole);
        return -1;
    }
    label = malloc(sizeof(int) * (size_t)g.nt);
    stack = malloc(sizeof(int) * (size_t)g.nt);
    p = malloc(sizeof(int) * nn);
    int rc = label && stack && p ? 0 : -1;
    if (rc == 0) {
        for (int y = 0; hole_in && y < n; y++)
            for (int x = 0; x < n; x++)
                hole[canonical(n, x, y)] |= hole_in[(size_t)y * n + x] != 0;
        *pieces = pieces_of(&g, hole, label, stack);
        *loops = loops_of(&g, hole, p);
    }
    free(hole);
    free(label);
    free(stack);
    free(p);
    grid_mesh_free(&g);
    return rc;
}

/* the area of the part's closed mesh, which the image samples */
static double closed_area(const sgi_mesh_part *p)
{
    const sgi_trimesh *m = &p->mesh;
    double area = 0;
    for (int f = 0; f < m->nf; f++) {
        const double *a = m->v + 3 * m->f[3 * f], *b = m->v + 3 * m->f[3 * f + 1],
                     *c = m->v + 3 * m->f[3 * f + 2];
        double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]},
               w[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
        double x = u[1] * w[2] - u[2] * w[1], y = u[2] * w[0] - u[0] * w[2],
               z = u[0] * w[1] - u[1] * w[0];
        area += 0.5 * sqrt(x * x + y * y + z * z);
    }
    return area;
}

static int cmp_edge(const void *a, const void *b)
{
    const int *e = a, *f = b;
    return e[0] != f[0] ? (e[0] > f[0]) - (e[0] < f[0]) : (e[1] > f[1]) - (e[1] < f[1]);
}

/* The rim of the holes: the edges of the part's own faces that no other
 * own face shares, as vertex pairs into *rim; their count, or -1 when out
 * of memory. */
static long rim_edges(const sgi_mesh_part *p, int **rim)
{
    const int *f = p->mesh.f;
    long ne = 3L * p->nf_own, nr = 0;
    int *e = malloc(sizeof(int) * 2 * (size_t)(ne + 1));
    if (!e)
        return -1;
    for (long i = 0; i < ne; i++) {
        int a = f[i], b = f[i % 3 == 2 ? i - 2 : i + 1];
        e[2 * i] = a < b ? a : b, e[2 * i + 1] = a < b ? b : a;
    }
    qsort(e, (size_t)ne, 2 * sizeof(int), cmp_edge);
    for (long i = 0; i < ne; i++) {
        int twin = (i > 0 && !cmp_edge(e + 2 * i, e + 2 * i - 2)) ||
                   (i + 1 < ne && !cmp_edge(e + 2 * i, e + 2 * i + 2));
        if (!twin)
            e[2 * nr] = e[2 * i], e[2 * nr + 1] = e[2 * i + 1], nr++;
    }
    *rim = e;
    return nr;
}

/* whether point q lies within sqrt(r2) of one of the nr rim edges */
static int near_rim(const double *v, const int *rim, long nr, const float *q, double r2)
{
    for (long i = 0; i < nr; i++) {
        const double *a = v + 3 * rim[2 * i], *b = v + 3 * rim[2 * i + 1];
        double ab[3], aq[3], l = 0, t = 0, d = 0;
        for (int k = 0; k < 3; k++) {
            ab[k] = b[k] - a[k], aq[k] = q[k] - a[k];
            l += ab[k] * ab[k], t += ab[k] * aq[k];
        }
        t = l > 0 ? fmin(1, fmax(0, t / l)) : 0;
        for (int k = 0; k < 3; k++)
            d += (aq[k] - t * ab[k]) * (aq[k] - t * ab[k]);
        if (d <= r2)
            return 1;
    }
    return 0;
}

/* hole[] over canonical samples, with no faces: far from the part's own
 * faces */
static int far_from_own(const sgi_mesh_part *p, const float *xyz, int n, double far, uint8_t *hole)
{
    size_t nn = (size_t)n * n;
    double *pts = malloc(sizeof(double) * 3 * nn), *d = malloc(sizeof(double) * nn);
    int rc = pts && d ? 0 : -1;
    for (size_t i = 0; rc == 0 && i < 3 * nn; i++)
        pts[i] = xyz[i];
    sgi_trimesh own = sgi_part_own(p);
    if (rc == 0)
        rc = sgi_point_distances(&own, pts, (long)nn, d);
    for (size_t i = 0; rc == 0 && i < nn; i++)
        if (d[i] > far)
            hole[canonical(n, (int)(i % (size_t)n), (int)(i / (size_t)n))] = 1;
    free(pts);
    free(d);
    return rc;
}

/* hole[] over canonical samples: in a patch face and more than `keep` off
 * the rim */
static int in_patches(const sgi_mesh_part *p, const float *xyz, const int *face, int n, double keep,
                      uint8_t *hole)
{
    int *rim;
    long nr = rim_edges(p, &rim);
    if (nr < 0)
        return -1;
    for (int y = 0; y < n; y++)
        for (int x = 0; x < n; x++) {
            size_t i = (size_t)y * n + x;
            if (face[i] >= p->nf_own && !near_rim(p->mesh.v, rim, nr, xyz + 3 * i, keep * keep))
                hole[canonical(n, x, y)] = 1;
        }
    free(rim);
    return 0;
}

/* hole[] over canonical samples: in the patches (in_patches, or without
 * faces far_from_own), and the sample nearest each patch's centre, whose
 * canonical index goes into centre[h] */
static int hole_samples(const sgi_mesh_part *p, const float *xyz, const int *face, int n, double keep,
                        uint8_t *hole, int *centre)
{
    double spacing = sqrt(closed_area(p)) / (n - 1);
    int rc = face ? in_patches(p, xyz, face, n, keep * spacing, hole)
                  : far_from_own(p, xyz, n, 0.5 * spacing, hole);
    /* the sample nearest each patch's centre, so that no hole is lost */
    size_t nn = (size_t)n * n;
    for (int h = 0; rc == 0 && h < p->holes; h++) {
        const double *c = p->mesh.v + 3 * p->centre[h];
        double best = INFINITY;
        size_t at = 0;
        for (size_t i = 0; i < nn; i++) {
            double dx = xyz[3 * i] - c[0], dy = xyz[3 * i + 1] - c[1], dz = xyz[3 * i + 2] - c[2],
                   e = dx * dx + dy * dy + dz * dz;
            if (e < best) {
                best = e;
                at = i;
            }
        }
        centre[h] = canonical(n, (int)(at % (size_t)n), (int)(at / (size_t)n));
        hole[centre[h]] = 1;
    }
    return rc;
}

/* Unmark every piece of hole samples (joined by the grid's edges) that
 * holds no patch centre: samples of a patch face apart from their patch
 * (a wall thinner than a spacing puts some of the far side's there), each
 * of which would open a hole the mesh does not have.  p: n * n ints. */
static void drop_islands(const grid_mesh *g, uint8_t *hole, const int *centre, int holes, int *p)
{
    size_t nn = (size_t)g->n * g->n;
    for (size_t v = 0; v < nn; v++)
        p[v] = (int)v;
    for (int t = 0; t < g->nt; t++)
        for (int e = 0; e < 3; e++) {
            int a = g->tri[3 * t + e], b = g->tri[3 * t + (e + 1) % 3];
            if (hole[a] && hole[b])
                p[root(p, a)] = root(p, b);
        }
    for (int h = 0; h < holes; h++) /* 2 at the root of a piece with a centre */
        hole[root(p, centre[h])] = 2;
    for (size_t v = 0; v < nn; v++)
        if (hole[v] && hole[root(p, (int)v)] != 2)
            hole[v] = 0;
    for (size_t v = 0; v < nn; v++)
        hole[v] = hole[v] != 0;
}

/* grow until the grid is a surface; its boundary loops, or -1 when out of
 * memory */
static int grown_loops(const grid_mesh *g, uint8_t *hole, int *label, int *stack)
{
    long changed = 1;
    while (changed > 0)
        if ((changed = grow(g, hole, label, stack)) < 0)
            return -1;
    return loops_of(g, hole, label); /* label: n * n ints fit in 2 (n-1)^2 */
}

int sgi_hole_mask(const sgi_mesh_part *p, const float *xyz, const int *face, int n, double keep,
                  uint8_t *hole, sgi_hole_mask_stats *st)
{
    size_t nn = (size_t)n * n;
    grid_mesh g;
    memset(hole, 0, nn);
    if (grid_mesh_init(&g, n) < 0)
        return -1;
    int *label = malloc(sizeof(int) * (size_t)g.nt), *stack = malloc(sizeof(int) * (size_t)g.nt);
    int *centre = malloc(sizeof(int) * (size_t)(p->holes + 1));
    uint8_t *first = malloc(nn), *grown = malloc(nn);
    int rc = label && stack && centre && first && grown
                 ? hole_samples(p, xyz, face, n, keep, hole, centre) : -1;
    if (rc == 0)
        memcpy(first, hole, nn);
    if (rc == 0 && (st->holes = grown_loops(&g, hole, label, stack)) < 0)
        rc = -1;
    /* more loops than holes: again from the first marks without the
     * samples apart from every patch centre, kept when that comes closer */
    if (rc == 0 && st->holes > p->holes) {
        memcpy(grown, hole, nn);
        memcpy(hole, first, nn);
        drop_islands(&g, hole, centre, p->holes, label);
        int loops = grown_loops(&g, hole, label, stack);
        if (loops < 0)
            rc = -1;
        else if (abs(loops - p->holes) < abs(st->holes - p->holes))
            st->holes = loops;
        else
            memcpy(hole, grown, nn);
    }
    free(label);
    free(stack);
    free(centre);
    free(first);
    free(grown);
    grid_mesh_free(&g);
    /* every twin as its canonical sample */
    st->masked = 0;
    for (int y = 0; rc == 0 && y < n; y++)
        for (int x = 0; x < n; x++) {
            uint8_t *h = hole + (size_t)y * n + x;
            *h = hole[canonical(n, x, y)];
            st->masked += *h;
        }
    return rc;
}
