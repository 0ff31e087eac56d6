/* surface_distance.c - uniform area sampling, a triangle grid, and exact
 * point-to-triangle distances. */
#include "surface_distance.h"

#include <limits.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

/* A bounding-box tree over the triangles, for the points the grid finds
 * no triangle near: node i's children are 2i+1 and 2i+2 of a complete
 * binary tree over the triangles sorted along it, leaves of up to
 * TREE_LEAF triangles. */
enum { TREE_LEAF = 4 };
typedef struct {
    double lo[3], hi[3];
} box;
typedef struct {
    int *tri;     /* triangle indices, in the tree's order */
    box *node;    /* complete binary tree, node 0 the root */
    int nodes;    /* node count: 2 leaves - 1 */
    int leaves;   /* a power of two, each leaf TREE_LEAF triangles or fewer */
    int built;    /* 0: not yet (built at the first far point), -1: out of memory */
} tri_tree;

typedef struct {
    const sgi_trimesh *m;
    double lo[3], cell;
    int g[3];
    int *start, *items; /* CSR: triangles per cell */
    float *ball;        /* per triangle: a bounding sphere's centre and radius */
    tri_tree tree;
} tri_grid;

/* shells of grid cells searched around a point before the tree takes over
 * (a point r cells off the surface searched O(r^3) cells: the camel
 * against the bunny's decode took 69 s for 20,000 samples) */
enum { GRID_SHELLS = 3 };

static void sub(const double *a, const double *b, double *c)
{
    c[0] = a[0] - b[0], c[1] = a[1] - b[1], c[2] = a[2] - b[2];
}

static double dot(const double *a, const double *b)
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

/* squared distance from p to triangle abc, and the closest point (Ericson,
 * Real-Time Collision Detection, 5.1.5): q is p minus the closest point */
static double closest_point_triangle(const double *p, const double *a, const double *b,
                                     const double *c, double *closest)
{
    double ab[3], ac[3], ap[3], bp[3], cp[3], q[3];
    double d2;
    sub(b, a, ab), sub(c, a, ac), sub(p, a, ap);
    double d1 = dot(ab, ap), d2a = dot(ac, ap);
    if (d1 <= 0 && d2a <= 0) {
        memcpy(q, ap, sizeof q);
        goto done;
    }
    sub(p, b, bp);
    double d3 = dot(ab, bp), d4 = dot(ac, bp);
    if (d3 >= 0 && d4 <= d3) {
        memcpy(q, bp, sizeof q);
        goto done;
    }
    double vc = d1 * d4 - d3 * d2a;
    if (vc <= 0 && d1 >= 0 && d3 <= 0) {
        double v = d1 / (d1 - d3);
        for (int k = 0; k < 3; k++)
            q[k] = ap[k] - v * ab[k];
        goto done;
    }
    sub(p, c, cp);
    double d5 = dot(ab, cp), d6 = dot(ac, cp);
    if (d6 >= 0 && d5 <= d6) {
        memcpy(q, cp, sizeof q);
        goto done;
    }
    double vb = d5 * d2a - d1 * d6;
    if (vb <= 0 && d2a >= 0 && d6 <= 0) {
        double w = d2a / (d2a - d6);
        for (int k = 0; k < 3; k++)
            q[k] = ap[k] - w * ac[k];
        goto done;
    }
    double va = d3 * d6 - d5 * d4;
    if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
        double w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
        for (int k = 0; k < 3; k++)
            q[k] = bp[k] - w * (c[k] - b[k]);
        goto done;
    }
    double den = 1.0 / (va + vb + vc), v = vb * den, w = vc * den;
    for (int k = 0; k < 3; k++)
        q[k] = ap[k] - ab[k] * v - ac[k] * w;
done:
    d2 = dot(q, q);
    for (int k = 0; k < 3; k++)
        closest[k] = p[k] - q[k];
    return d2;
}

static int cell_index(const tri_grid *g, int x, int y, int z)
{
    return (z * g->g[1] + y) * g->g[0] + x;
}

static void cell_of(const tri_grid *g, const double *p, int c[3])
{
    for (int k = 0; k < 3; k++) {
        int i = (int)floor((p[k] - g->lo[k]) / g->cell);
        c[k] = i < 0 ? 0 : i >= g->g[k] ? g->g[k] - 1 : i;
    }
}

/* a sphere holding triangle f, in floats: about its corners' mean, out to
 * the farthest corner, and on by what rounding the centre to floats moved
 * it (under 2^-24 of its largest coordinate on each axis) */
static void triangle_ball(const sgi_trimesh *m, int f, float *b)
{
    const double *v[3] = {m->v + 3 * m->f[3 * f], m->v + 3 * m->f[3 * f + 1], m->v + 3 * m->f[3 * f + 2]};
    double c[3], r2 = 0, big = 0;
    for (int k = 0; k < 3; k++) {
        c[k] = (v[0][k] + v[1][k] + v[2][k]) / 3;
        b[k] = (float)c[k];
        big = fmax(big, fabs(c[k]));
    }
    for (int i = 0; i < 3; i++) {
        double d[3];
        sub(v[i], c, d);
        r2 = fmax(r2, dot(d, d));
    }
    double r = sqrt(r2) * (1 + 1e-6) + big * 0x1p-21;
    b[3] = nextafterf((float)r, INFINITY);
}

static int grid_build(tri_grid *g, const sgi_trimesh *m)
{
    memset(g, 0, sizeof *g);
    g->m = m;
    double hi[3];
    for (int k = 0; k < 3; k++)
        g->lo[k] = INFINITY, hi[k] = -INFINITY;
    for (int i = 0; i < m->nv; i++)
        for (int k = 0; k < 3; k++) {
            g->lo[k] = fmin(g->lo[k], m->v[3 * i + k]);
            hi[k] = fmax(hi[k], m->v[3 * i + k]);
        }
    double ext = fmax(hi[0] - g->lo[0], fmax(hi[1] - g->lo[1], hi[2] - g->lo[2]));
    /* cells a side: the surface crosses of the order of its square, so a
     * few triangles a cell (half the side, 0.63 nf^(1/3), took twice the
     * time per query on the bunny and its geometry image) */
    double target = 2 * cbrt((double)m->nf / 2.0) + 1;
    g->cell = ext > 0 ? ext / target : 1;
    long cells = 1;
    for (int k = 0; k < 3; k++) {
        g->g[k] = (int)((hi[k] - g->lo[k]) / g->cell) + 1;
        cells *= g->g[k];
    }
    g->start = calloc((size_t)cells + 1, sizeof(int));
    g->ball = malloc(sizeof(float) * 4 * (size_t)(m->nf ? m->nf : 1));
    if (!g->start || !g->ball)
        return -1;
    for (int f = 0; f < m->nf; f++) /* about the corners' mean */
        triangle_ball(m, f, g->ball + 4 * f);
    /* two passes: count, then fill */
    for (int pass = 0; pass < 2; pass++) {
        int *fill = pass ? calloc((size_t)cells, sizeof(int)) : NULL;
        if (pass && !fill)
            return -1;
        for (int f = 0; f < m->nf; f++) {
            int lo[3] = {1 << 30, 1 << 30, 1 << 30}, up[3] = {-1, -1, -1};
            for (int j = 0; j < 3; j++) {
                int c[3];
                cell_of(g, m->v + 3 * m->f[3 * f + j], c);
                for (int k = 0; k < 3; k++)
                    lo[k] = c[k] < lo[k] ? c[k] : lo[k], up[k] = c[k] > up[k] ? c[k] : up[k];
            }
            for (int z = lo[2]; z <= up[2]; z++)
                for (int y = lo[1]; y <= up[1]; y++)
                    for (int x = lo[0]; x <= up[0]; x++) {
                        int ci = cell_index(g, x, y, z);
                        if (pass)
                            g->items[g->start[ci] + fill[ci]++] = f;
                        else
                            g->start[ci + 1]++;
                    }
        }
        if (!pass) {
            for (long i = 0; i < cells; i++)
                g->start[i + 1] += g->start[i];
            g->items = malloc(sizeof(int) * (size_t)(g->start[cells] ? g->start[cells] : 1));
            if (!g->items)
                return -1;
        }
        free(fill);
    }
    return 0;
}

/* squared distance from p to cell (x, y, z); the items of a cell may reach
 * out of it, but a triangle that does is also listed in the cells it
 * reaches, so a cell farther than the best distance holds nothing closer
 * that another searched cell does not */
static double box_dist2(const tri_grid *g, const double *p, int x, int y, int z)
{
    int c[3] = {x, y, z};
    double d2 = 0;
    for (int k = 0; k < 3; k++) {
        double lo = g->lo[k] + c[k] * g->cell, hi = lo + g->cell, d = 0;
        if (c[k] == 0)
            lo = -INFINITY; /* edge cells hold what clamps into them */
        if (c[k] == g->g[k] - 1)
            hi = INFINITY;
        if (p[k] < lo)
            d = lo - p[k];
        else if (p[k] > hi)
            d = p[k] - hi;
        d2 += d * d;
    }
    return d2;
}

/* the nearest point found, and the triangle it lies on */
typedef struct {
    double p[3];
    int face;
} hit;

/* the best distance so far, squared and as it is (kept beside it, so that
 * the bounding-sphere test below needs no square root) */
typedef struct {
    double d2, d;
} best_so_far;

/* triangle f against the best distance so far: nearer, it becomes the
 * best, its nearest point put into h */
static void try_triangle(const tri_grid *g, int f, const double *p, best_so_far *best, hit *h)
{
    /* no nearer than its bounding sphere, |p - centre| - radius >= best
     * when |p - centre|^2 >= (radius + best)^2: most of a cell's triangles
     * are passed over on four products, with no square root */
    const float *b = g->ball + 4 * f;
    double x = p[0] - b[0], y = p[1] - b[1], z = p[2] - b[2], c2 = x * x + y * y + z * z;
    double reach = (double)b[3] + best->d;
    if (c2 >= reach * reach)
        return;
    const sgi_trimesh *m = g->m;
    const int *t = m->f + 3 * f;
    double near[3];
    double d = closest_point_triangle(p, m->v + 3 * t[0], m->v + 3 * t[1], m->v + 3 * t[2], near);
    if (d < best->d2) {
        best->d2 = d, best->d = sqrt(d);
        memcpy(h->p, near, sizeof near);
        h->face = f;
    }
}

/* ---- the tree, for points far from the surface --------------------------- */

static double point_box2(const box *b, const double *p)
{
    double d2 = 0;
    for (int k = 0; k < 3; k++) {
        double d = p[k] < b->lo[k] ? b->lo[k] - p[k] : p[k] > b->hi[k] ? p[k] - b->hi[k] : 0;
        d2 += d * d;
    }
    return d2;
}

/* triangles [a, b) of leaf j: the leaves share the triangles out evenly */
static long leaf_first(const tri_tree *t, int nf, long j)
{
    return j * nf / t->leaves;
}

/* reorder tri[a, b) so that the k - a with the least key come first
 * (Hoare's selection) */
static void select_keys(int *tri, double *key, long a, long b, long k)
{
    while (b - a > 1) {
        double pivot = key[(a + b) / 2];
        long i = a, j = b - 1;
        while (i <= j) {
            while (key[i] < pivot)
                i++;
            while (key[j] > pivot)
                j--;
            if (i <= j) {
                double kt = key[i];
                int tt = tri[i];
                key[i] = key[j], tri[i] = tri[j], key[j] = kt, tri[j] = tt;
                i++, j--;
            }
        }
        if (k <= j)
            b = j + 1;
        else if (k >= i)
            a = i;
        else
            return;
    }
}

/* node i over leaves [la, lb): split at the middle leaf along the longest
 * side of its triangles' centroids */
static void tree_node(tri_tree *t, const sgi_trimesh *m, const double *cent, double *key, int i,
                      long la, long lb)
{
    long a = leaf_first(t, m->nf, la), b = leaf_first(t, m->nf, lb);
    box *bx = &t->node[i];
    if (lb - la == 1) {
        for (int k = 0; k < 3; k++)
            bx->lo[k] = INFINITY, bx->hi[k] = -INFINITY;
        for (long f = a; f < b; f++)
            for (int j = 0; j < 3; j++)
                for (int k = 0; k < 3; k++) {
                    double v = m->v[3 * m->f[3 * t->tri[f] + j] + k];
                    bx->lo[k] = fmin(bx->lo[k], v), bx->hi[k] = fmax(bx->hi[k], v);
                }
        return;
    }
    double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
    for (long f = a; f < b; f++)
        for (int k = 0; k < 3; k++)
            lo[k] = fmin(lo[k], cent[3 * t->tri[f] + k]), hi[k] = fmax(hi[k], cent[3 * t->tri[f] + k]);
    int axis = 0;
    for (int k = 1; k < 3; k++)
        if (hi[k] - lo[k] > hi[axis] - lo[axis])
            axis = k;
    for (long f = a; f < b; f++)
        key[f] = cent[3 * t->tri[f] + axis];
    long lm = (la + lb) / 2;
    select_keys(t->tri, key, a, b, leaf_first(t, m->nf, lm));
    tree_node(t, m, cent, key, 2 * i + 1, la, lm);
    tree_node(t, m, cent, key, 2 * i + 2, lm, lb);
    for (int k = 0; k < 3; k++) {
        bx->lo[k] = fmin(t->node[2 * i + 1].lo[k], t->node[2 * i + 2].lo[k]);
        bx->hi[k] = fmax(t->node[2 * i + 1].hi[k], t->node[2 * i + 2].hi[k]);
    }
}

/* the tree, built the first time a point needs it; 0, or -1 when out of
 * memory (the grid then searches on alone) */
static int tree_ready(tri_grid *g)
{
    tri_tree *t = &g->tree;
    const sgi_trimesh *m = g->m;
    if (t->built || m->nf == 0)
        return t->built > 0 ? 0 : -1;
    t->built = -1;
    t->leaves = 1;
    while ((long)t->leaves * TREE_LEAF < m->nf)
        t->leaves *= 2;
    t->nodes = 2 * t->leaves - 1;
    t->tri = malloc(sizeof(int) * (size_t)m->nf);
    t->node = malloc(sizeof(box) * (size_t)t->nodes);
    double *cent = malloc(sizeof(double) * 3 * (size_t)m->nf);
    double *key = malloc(sizeof(double) * (size_t)m->nf);
    if (t->tri && t->node && cent && key) {
        for (int f = 0; f < m->nf; f++) {
            t->tri[f] = f;
            for (int k = 0; k < 3; k++)
                cent[3 * f + k] = (m->v[3 * m->f[3 * f] + k] + m->v[3 * m->f[3 * f + 1] + k] +
                                   m->v[3 * m->f[3 * f + 2] + k]) / 3;
        }
        tree_node(t, m, cent, key, 0, 0, t->leaves);
        t->built = 1;
    }
    free(cent), free(key);
    return t->built > 0 ? 0 : -1;
}

/* the nearest triangle closer than best, into best and closest; nearer
 * child first, boxes farther than the best skipped */
static void tree_nearest(const tri_grid *g, const double *p, best_so_far *best, hit *closest)
{
    const tri_tree *t = &g->tree;
    const sgi_trimesh *m = g->m;
    int stack[64], sp = 0; /* one entry more a level at most: 31 levels for 2^31 leaves */
    stack[sp++] = 0;
    while (sp) {
        int i = stack[--sp];
        if (point_box2(&t->node[i], p) > best->d2)
            continue;
        int leaf = i - (t->nodes - t->leaves);
        if (leaf >= 0) {
            for (long f = leaf_first(t, m->nf, leaf); f < leaf_first(t, m->nf, leaf + 1); f++)
                try_triangle(g, t->tri[f], p, best, closest);
            continue;
        }
        int l = 2 * i + 1, r = 2 * i + 2;
        int nearer = point_box2(&t->node[l], p) <= point_box2(&t->node[r], p) ? l : r;
        stack[sp++] = nearer == l ? r : l;
        stack[sp++] = nearer;
    }
}

static void grid_free(tri_grid *g)
{
    free(g->start), free(g->items), free(g->ball), free(g->tree.tri), free(g->tree.node);
}

/* ---- the nearest point ------------------------------------------------------ */

/* distance to the nearest triangle, and the nearest point (into
 * closest): cells in growing shells until the shell is farther than the
 * best distance found, or the tree after GRID_SHELLS shells */
static double nearest(tri_grid *g, const double *p, hit *closest)
{
    int c[3];
    cell_of(g, p, c);
    best_so_far best = {INFINITY, INFINITY};
    int maxr = g->g[0] + g->g[1] + g->g[2];
    for (int r = 0; r <= maxr; r++) {
        /* each cell of shell r lies r cells from p's along some axis k, on
         * a side where the grid has cells, and inside the grid's box along
         * the others: no closer than p's distance to that side's face of
         * the box of shells 0..r-1 along k, and to the grid's box along the
         * others (without the second part, or with sides outside the grid,
         * a point off the grid searched every cell of it for every query) */
        if (r > 0) {
            double out2[3], all2 = 0, reach2 = INFINITY;
            for (int k = 0; k < 3; k++) {
                double lo = g->lo[k], hi = lo + g->g[k] * g->cell;
                double d = p[k] < lo ? lo - p[k] : p[k] > hi ? p[k] - hi : 0;
                out2[k] = d * d, all2 += out2[k];
            }
            for (int k = 0; k < 3; k++) {
                double rest = all2 - out2[k], d;
                if (c[k] - r >= 0) {
                    d = fmax(0, p[k] - (g->lo[k] + (c[k] - r + 1) * g->cell));
                    reach2 = fmin(reach2, rest + d * d);
                }
                if (c[k] + r < g->g[k]) {
                    d = fmax(0, g->lo[k] + (c[k] + r) * g->cell - p[k]);
                    reach2 = fmin(reach2, rest + d * d);
                }
            }
            if (reach2 > best.d2)
                break; /* no cell left (INFINITY), or none closer */
            if (r > GRID_SHELLS && tree_ready(g) == 0) {
                tree_nearest(g, p, &best, closest);
                return best.d;
            }
        }
        for (int z = c[2] - r; z <= c[2] + r; z++)
            for (int y = c[1] - r; y <= c[1] + r; y++)
                for (int x = c[0] - r; x <= c[0] + r; x++) {
                    if (abs(x - c[0]) != r && abs(y - c[1]) != r && abs(z - c[2]) != r)
                        continue;
                    if (x < 0 || y < 0 || z < 0 || x >= g->g[0] || y >= g->g[1] || z >= g->g[2])
                        continue;
                    if (box_dist2(g, p, x, y, z) > best.d2)
                        continue;
                    int ci = cell_index(g, x, y, z);
                    for (int i = g->start[ci]; i < g->start[ci + 1]; i++)
                        try_triangle(g, g->items[i], p, &best, closest);
                }
    }
    return best.d;
}

/* twice triangle f's area times its unit normal */
static double tri_cross(const sgi_trimesh *m, int f, double *n)
{
    const double *a = m->v + 3 * m->f[3 * f], *b = m->v + 3 * m->f[3 * f + 1], *c = m->v + 3 * m->f[3 * f + 2];
    double u[3], w[3];
    sub(b, a, u), sub(c, a, w);
    n[0] = u[1] * w[2] - u[2] * w[1], n[1] = u[2] * w[0] - u[0] * w[2], n[2] = u[0] * w[1] - u[1] * w[0];
    return sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
}

/* the unit normal of triangle f (zero for a degenerate one) */
static void face_normal(const sgi_trimesh *m, int f, double *n)
{
    double l = tri_cross(m, f, n);
    for (int k = 0; k < 3; k++)
        n[k] = l > 0 ? n[k] / l : 0;
}

static double tri_area(const sgi_trimesh *m, int f)
{
    double n[3];
    return 0.5 * tri_cross(m, f, n);
}

static double next01(unsigned long long *s)
{
    *s = *s * 6364136223846793005ULL + 1442695040888963407ULL;
    return (double)(*s >> 11) * (1.0 / 9007199254740992.0);
}

/* order[0 .. n): the sample indices sorted by their cells (cell[i], of
 * `cells`), each cell's in increasing order (a counting sort); 0, or -1
 * when out of memory or past int */
static int sort_by_cell(const int *cell, long n, long cells, int *order)
{
    int *first = n <= INT_MAX ? calloc((size_t)cells + 1, sizeof(int)) : NULL;
    if (!first)
        return -1;
    for (long i = 0; i < n; i++)
        first[cell[i] + 1]++;
    for (long c = 0; c < cells; c++)
        first[c + 1] += first[c];
    for (long i = 0; i < n; i++)
        order[first[cell[i]]++] = (int)i;
    free(first);
    return 0;
}

/* RMS and maximum distance of `samples` area-uniform points of a to b.
 * The points are drawn first and queried in the order of their cells in
 * b's grid: neighbouring queries then read the same triangles (the bunny
 * against its 3 KB decode, 100,000 samples a way: 0.69 -> 0.45 s). */
static int one_way(const sgi_trimesh *a, tri_grid *gb, long samples, unsigned seed,
                   double *rms, double *mx, double *nrms)
{
    double *cdf = malloc(sizeof(double) * (size_t)a->nf);
    double *pts = malloc(sizeof(double) * 3 * (size_t)samples);
    int *order = malloc(sizeof(int) * (size_t)samples);
    int *face = malloc(sizeof(int) * (size_t)samples), *cell = malloc(sizeof(int) * (size_t)samples);
    if (!cdf || !pts || !order || !face || !cell) {
        free(cdf), free(pts), free(order), free(face), free(cell);
        return -1;
    }
    double acc = 0;
    for (int f = 0; f < a->nf; f++)
        cdf[f] = acc += tri_area(a, f);
    unsigned long long s = 0x9E3779B97F4A7C15ULL ^ seed;
    for (long i = 0; i < samples; i++) {
        double r = next01(&s) * acc;
        int lo = 0, hi = a->nf - 1;
        while (lo < hi) {
            int mid = (lo + hi) / 2;
            if (cdf[mid] < r)
                lo = mid + 1;
            else
                hi = mid;
        }
        double u = sqrt(next01(&s)), v = next01(&s), *p = pts + 3 * i;
        const int *t = a->f + 3 * lo;
        face[i] = lo;
        for (int k = 0; k < 3; k++)
            p[k] = (1 - u) * a->v[3 * t[0] + k] + u * (1 - v) * a->v[3 * t[1] + k] + u * v * a->v[3 * t[2] + k];
        int c[3];
        cell_of(gb, p, c);
        cell[i] = cell_index(gb, c[0], c[1], c[2]);
    }
    long cells = (long)gb->g[0] * gb->g[1] * gb->g[2];
    if (sort_by_cell(cell, samples, cells, order) < 0) {
        free(cdf), free(pts), free(order), free(face), free(cell);
        return -1;
    }
    double sum = 0, m = 0, nsum = 0;
    for (long i = 0; i < samples; i++) {
        hit q;
        double d = nearest(gb, pts + 3 * order[i], &q);
        sum += d * d;
        if (nrms) {
            double na[3], nb[3], c;
            face_normal(a, face[order[i]], na);
            face_normal(gb->m, q.face, nb);
            c = na[0] * nb[0] + na[1] * nb[1] + na[2] * nb[2];
            c = c > 1 ? 1 : c < -1 ? -1 : c;
            nsum += acos(c) * acos(c);
        }
        if (d > m)
            m = d;
    }
    free(cdf), free(pts), free(order), free(face), free(cell);
    *rms = sqrt(sum / (double)samples);
    *mx = m;
    if (nrms)
        *nrms = sqrt(nsum / (double)samples) * 57.29577951308232; /* degrees */
    return 0;
}

int sgi_point_distances(const sgi_trimesh *m, const double *pts, long n, double *d)
{
    tri_grid g;
    int rc = grid_build(&g, m);
    hit q;
    for (long i = 0; rc == 0 && i < n; i++)
        d[i] = nearest(&g, pts + 3 * i, &q);
    grid_free(&g);
    return rc;
}

static void closest_in(tri_grid *g, const double *pts, long n, double *q)
{
    for (long i = 0; i < n; i++) {
        hit c;
        nearest(g, pts + 3 * i, &c);
        memcpy(q + 3 * i, c.p, sizeof c.p);
    }
}

int sgi_closest_points(const sgi_trimesh *m, const double *pts, long n, double *q)
{
    tri_grid g;
    int rc = grid_build(&g, m);
    if (rc == 0)
        closest_in(&g, pts, n, q);
    grid_free(&g);
    return rc;
}

/* ---- a surface made ready once, for many queries ----------------------------- */

struct sgi_surface {
    tri_grid g; /* its tree built too: nothing in it is written again */
    double diagonal;
};

static double diagonal_of(const sgi_trimesh *a)
{
    double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
    for (int i = 0; i < a->nv; i++)
        for (int k = 0; k < 3; k++)
            lo[k] = fmin(lo[k], a->v[3 * i + k]), hi[k] = fmax(hi[k], a->v[3 * i + k]);
    return sqrt((hi[0] - lo[0]) * (hi[0] - lo[0]) + (hi[1] - lo[1]) * (hi[1] - lo[1]) +
                (hi[2] - lo[2]) * (hi[2] - lo[2]));
}

sgi_surface *sgi_surface_new(const sgi_trimesh *m)
{
    sgi_surface *s = calloc(1, sizeof *s);
    if (!s)
        return NULL;
    if (grid_build(&s->g, m) < 0 || (m->nf > 0 && tree_ready(&s->g) < 0)) {
        sgi_surface_free(s);
        return NULL;
    }
    s->diagonal = diagonal_of(m);
    return s;
}

void sgi_surface_free(sgi_surface *s)
{
    if (s)
        grid_free(&s->g);
    free(s);
}

/* the ready grid, for the searches that read it: its tree is built, so
 * tree_ready writes nothing and threads may share it */
static tri_grid *ready_grid(const sgi_surface *s)
{
    return (tri_grid *)&s->g;
}

void sgi_surface_closest(const sgi_surface *s, const double *pts, long n, double *q)
{
    closest_in(ready_grid(s), pts, n, q);
}

/* both ways between A (its grid ga, bounding-box diagonal diag) and b;
 * the normals' figures only if asked (they cost an encoder's measure a
 * tenth of its time, and its choices read the distance alone) */
static int distance_both(tri_grid *ga, double diag, const sgi_trimesh *b, long samples,
                         unsigned seed, int normals, sgi_surface_error *out)
{
    tri_grid gb;
    int rc = -1;
    memset(out, 0, sizeof *out);
    if (grid_build(&gb, b) == 0 &&
        one_way(ga->m, &gb, samples, seed, &out->rms_ab, &out->max_ab,
                normals ? &out->normal_ab : NULL) == 0 &&
        one_way(b, ga, samples, seed + 1, &out->rms_ba, &out->max_ba,
                normals ? &out->normal_ba : NULL) == 0)
        rc = 0;
    grid_free(&gb);
    out->diagonal = diag;
    out->rms = fmax(out->rms_ab, out->rms_ba);
    out->hausdorff = fmax(out->max_ab, out->max_ba);
    out->normal = fmax(out->normal_ab, out->normal_ba);
    out->psnr = out->rms > 0 ? 20 * log10(out->diagonal / out->rms) : INFINITY;
    out->samples = samples;
    return rc;
}

int sgi_surface_distance_from(const sgi_surface *a, const sgi_trimesh *b, long samples,
                              unsigned seed, sgi_surface_error *out)
{
    return distance_both(ready_grid(a), a->diagonal, b, samples, seed, 0, out);
}

int sgi_surface_distance(const sgi_trimesh *a, const sgi_trimesh *b, long samples,
                         unsigned seed, sgi_surface_error *out)
{
    tri_grid ga;
    int rc = grid_build(&ga, a) == 0 ? distance_both(&ga, diagonal_of(a), b, samples, seed, 1, out) : -1;
    if (rc < 0)
        memset(out, 0, sizeof *out), out->diagonal = diagonal_of(a);
    grid_free(&ga);
    return rc;
}
