/* creature.c - procedural limbed test shapes (creature.h). */
#include "creature.h"

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define MAX_CAPSULES 96
#define MAX_ATTEMPTS 8

/* ---- the shape: an ellipsoid and tapered capsules, smoothly joined ---- */

typedef struct {
    double a[3], b[3], ra, rb;
} capsule;

typedef struct {
    double r[3];        /* the body's radii */
    capsule c[MAX_CAPSULES];
    int nc;
    double phase[6];    /* the skin's bumps */
} creature;

static uint64_t rng_next(uint64_t *s) /* splitmix64 */
{
    uint64_t z = (*s += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
}
static double uniform(uint64_t *s, double lo, double hi)
{
    return lo + (hi - lo) * (double)(rng_next(s) >> 11) * (1.0 / 9007199254740992.0);
}
static double dot3(const double *a, const double *b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
static void normalize3(double *v)
{
    double l = sqrt(dot3(v, v));
    for (int i = 0; i < 3; i++)
        v[i] /= l;
}
static void random_dir(uint64_t *s, double *d)
{
    do {
        for (int i = 0; i < 3; i++)
            d[i] = uniform(s, -1, 1);
    } while (dot3(d, d) > 1 || dot3(d, d) < 1e-4);
    normalize3(d);
}

/* d bent by about `amount` (0: straight) towards a random side, kept at
 * least `min_out` along `out` so that a limb never turns back on the body */
static void bend(uint64_t *s, double *d, double amount, const double *out, double min_out)
{
    double t[3], e[3];
    for (int tries = 0; tries < 64; tries++) {
        random_dir(s, e);
        for (int i = 0; i < 3; i++)
            t[i] = d[i] + amount * e[i];
        normalize3(t);
        if (dot3(t, out) >= min_out)
            break;
    }
    if (dot3(t, out) >= min_out)
        memcpy(d, t, sizeof t);
}

/* one limb from p along d, `len` long, its radius from r0 to r1, `segs`
 * segments, forking into two at the second joint when `fork` */
static void grow(creature *c, uint64_t *s, const double *p0, const double *d0, double len, double r0,
                 double r1, int segs, int fork, const double *out)
{
    double p[3], d[3];
    memcpy(p, p0, sizeof p);
    memcpy(d, d0, sizeof d);
    for (int k = 0; k < segs && c->nc < MAX_CAPSULES; k++) {
        capsule *q = &c->c[c->nc++];
        double step = len / segs;
        memcpy(q->a, p, sizeof p);
        for (int i = 0; i < 3; i++)
            p[i] += step * d[i];
        memcpy(q->b, p, sizeof p);
        q->ra = r0 + (r1 - r0) * k / segs;
        q->rb = r0 + (r1 - r0) * (k + 1) / segs;
        if (fork && k == 1 && segs - k - 1 > 0 && c->nc + 2 * (segs - k) <= MAX_CAPSULES) {
            /* two branches diverging from the joint */
            double rest = len * (segs - k - 1) / segs * uniform(s, 0.8, 1.1), e[3], a[3], b[3];
            random_dir(s, e);
            double ed = dot3(e, d);
            for (int i = 0; i < 3; i++)
                e[i] -= ed * d[i];
            normalize3(e);
            for (int i = 0; i < 3; i++) {
                a[i] = d[i] + 0.45 * e[i];
                b[i] = d[i] - 0.45 * e[i];
            }
            normalize3(a);
            normalize3(b);
            grow(c, s, p, a, rest, q->rb * 0.9, r1, segs - k - 1, 0, out);
            grow(c, s, p, b, rest, q->rb * 0.9, r1, segs - k - 1, 0, out);
            return;
        }
        bend(s, d, 0.5, out, 0.45);
    }
}

static void creature_draw(creature *c, uint64_t *s)
{
    memset(c, 0, sizeof *c);
    c->r[0] = 1.0;
    c->r[1] = uniform(s, 0.6, 0.9);
    c->r[2] = uniform(s, 0.5, 0.8);
    for (int i = 0; i < 6; i++)
        c->phase[i] = uniform(s, 0, 6.283185307179586);
    int nl = 4 + (int)(rng_next(s) % 5);
    double dirs[8][3];
    for (int l = 0; l < nl; l++) {
        /* limbs at least 40 degrees apart */
        for (int tries = 0; tries < 500; tries++) {
            random_dir(s, dirs[l]);
            int ok = 1;
            for (int m = 0; m < l; m++)
                ok &= dot3(dirs[l], dirs[m]) < 0.766;
            if (ok)
                break;
        }
        double *d = dirs[l], q[3], p[3];
        for (int i = 0; i < 3; i++)
            q[i] = d[i] / c->r[i];
        double k = 1 / sqrt(dot3(q, q)) - 0.1; /* just inside the body */
        for (int i = 0; i < 3; i++)
            p[i] = k * d[i];
        double len = uniform(s, 1.1, 2.2), r0 = uniform(s, 0.13, 0.22), r1 = uniform(s, 0.045, 0.07);
        grow(c, s, p, d, len, r0, r1, 3, uniform(s, 0, 1) < 0.45, d);
    }
}

static double capsule_dist(const capsule *q, const double *p)
{
    double ba[3], pa[3];
    for (int i = 0; i < 3; i++) {
        ba[i] = q->b[i] - q->a[i];
        pa[i] = p[i] - q->a[i];
    }
    double t = dot3(pa, ba) / dot3(ba, ba);
    t = t < 0 ? 0 : t > 1 ? 1 : t;
    for (int i = 0; i < 3; i++)
        pa[i] -= t * ba[i];
    return sqrt(dot3(pa, pa)) - (q->ra + t * (q->rb - q->ra));
}

static double smooth_min(double a, double b, double k)
{
    double h = k - fabs(a - b);
    return (a < b ? a : b) - (h > 0 ? h * h / (4 * k) : 0);
}

/* negative inside, positive outside, about the distance near the surface */
static double field(const creature *c, const double *p)
{
    double q0[3], q1[3];
    for (int i = 0; i < 3; i++) {
        q0[i] = p[i] / c->r[i];
        q1[i] = p[i] / (c->r[i] * c->r[i]);
    }
    double k0 = sqrt(dot3(q0, q0)), k1 = sqrt(dot3(q1, q1));
    double d = k1 > 0 ? k0 * (k0 - 1) / k1 : -c->r[2];
    for (int i = 0; i < c->nc; i++)
        d = smooth_min(d, capsule_dist(&c->c[i], p), 0.12);
    const double *ph = c->phase;
    d += 0.012 * sin(9 * p[0] + ph[0]) * sin(9 * p[1] + ph[1]) * sin(9 * p[2] + ph[2]) +
         0.006 * sin(17 * p[0] + ph[3]) * sin(17 * p[1] + ph[4]) * sin(17 * p[2] + ph[5]);
    return d;
}

/* ---- marching tetrahedra ---------------------------------------------- */

typedef struct {
    double *v; /* in double until the end: orientation from nearly coincident points */
    int nv, cap_v;
    int *f;
    int nf, cap_f;
    uint64_t *keys; /* grid edge (i < j) -> vertex, open addressing */
    int *vals;
    size_t cap_h;
} builder;

/* *p holding at least `need` items of `size` bytes, doubled from `first` */
static int reserve(void **p, int *cap, int need, int first, size_t size)
{
    if (need <= *cap)
        return 0;
    int n = *cap ? 2 * *cap : first;
    void *q = realloc(*p, size * (size_t)n);
    if (!q)
        return -1;
    *p = q;
    *cap = n;
    return 0;
}

/* room for one more vertex and two more triangles */
static int grow_arrays(builder *b)
{
    void *v = b->v, *f = b->f;
    int rc = reserve(&v, &b->cap_v, b->nv + 1, 4096, 3 * sizeof(double)) |
             reserve(&f, &b->cap_f, b->nf + 2, 8192, 3 * sizeof(int));
    b->v = v, b->f = f;
    return rc < 0 ? -1 : 0;
}

static size_t hash_slot(const builder *b, uint64_t key)
{
    size_t h = (size_t)((key * 0x9E3779B97F4A7C15ULL) >> 17) & (b->cap_h - 1);
    while (b->keys[h] && b->keys[h] != key)
        h = (h + 1) & (b->cap_h - 1);
    return h;
}

static int rehash(builder *b)
{
    size_t old = b->cap_h, n = old ? 2 * old : 1 << 16;
    uint64_t *ok = b->keys;
    int *ov = b->vals;
    b->keys = calloc(n, sizeof *b->keys);
    b->vals = malloc(n * sizeof *b->vals);
    if (!b->keys || !b->vals) {
        free(b->keys);
        free(b->vals);
        b->keys = ok;
        b->vals = ov;
        return -1;
    }
    b->cap_h = n;
    for (size_t i = 0; i < old; i++)
        if (ok[i]) {
            size_t h = hash_slot(b, ok[i]);
            b->keys[h] = ok[i];
            b->vals[h] = ov[i];
        }
    free(ok);
    free(ov);
    return 0;
}

/* the vertex where the surface crosses grid edge (i, j) */
static int edge_vertex(builder *b, size_t i, size_t j, const double *pi, const double *pj, double fi,
                       double fj)
{
    if (i > j) {
        size_t t = i;
        i = j;
        j = t;
    }
    uint64_t key = ((uint64_t)i << 32 | (uint64_t)j) + 1;
    if (2 * (size_t)(b->nv + 1) > b->cap_h && rehash(b) < 0)
        return -1;
    size_t h = hash_slot(b, key);
    if (b->keys[h])
        return b->vals[h];
    if (grow_arrays(b) < 0)
        return -1;
    double t = fi / (fi - fj);
    for (int k = 0; k < 3; k++)
        b->v[3 * b->nv + k] = pi[k] + t * (pj[k] - pi[k]);
    b->keys[h] = key;
    b->vals[h] = b->nv;
    return b->nv++;
}

static void add_triangle(builder *b, int x, int y, int z, const double *outward)
{
    const double *p = b->v + 3 * x, *q = b->v + 3 * y, *r = b->v + 3 * z;
    double e1[3], e2[3], n[3];
    for (int k = 0; k < 3; k++) {
        e1[k] = q[k] - p[k];
        e2[k] = r[k] - p[k];
    }
    n[0] = e1[1] * e2[2] - e1[2] * e2[1];
    n[1] = e1[2] * e2[0] - e1[0] * e2[2];
    n[2] = e1[0] * e2[1] - e1[1] * e2[0];
    int *f = b->f + 3 * b->nf++;
    f[0] = x;
    f[1] = dot3(n, outward) >= 0 ? y : z;
    f[2] = dot3(n, outward) >= 0 ? z : y;
}

/* the Kuhn triangulation of a cube, corners by bit (x 1, y 2, z 4): it
 * splits every cube face along the same diagonal as its neighbour does */
static const int kuhn[6][4] = {{0, 1, 3, 7}, {0, 1, 5, 7}, {0, 2, 3, 7},
                               {0, 2, 6, 7}, {0, 4, 5, 7}, {0, 4, 6, 7}};

static int march_tet(builder *b, const size_t *id, double (*pos)[3], const double *val)
{
    int in[4], out[4], ni = 0, no = 0;
    for (int k = 0; k < 4; k++) {
        if (val[k] < 0)
            in[ni++] = k;
        else
            out[no++] = k;
    }
    if (ni == 0 || no == 0)
        return 0;
    double g[3] = {0, 0, 0}; /* inside towards outside */
    for (int k = 0; k < 3; k++) {
        for (int m = 0; m < no; m++)
            g[k] += pos[out[m]][k] / no;
        for (int m = 0; m < ni; m++)
            g[k] -= pos[in[m]][k] / ni;
    }
#define EV(a, c) edge_vertex(b, id[a], id[c], pos[a], pos[c], val[a], val[c])
    if (ni == 1 || no == 1) {
        int lone = ni == 1 ? in[0] : out[0], *rest = ni == 1 ? out : in, v[3];
        for (int m = 0; m < 3; m++)
            if ((v[m] = EV(lone, rest[m])) < 0)
                return -1;
        if (grow_arrays(b) < 0)
            return -1;
        add_triangle(b, v[0], v[1], v[2], g);
        return 0;
    }
    /* two in, two out: a quad around the four crossing edges */
    int v0 = EV(in[0], out[0]), v1 = EV(in[0], out[1]), v2 = EV(in[1], out[1]), v3 = EV(in[1], out[0]);
#undef EV
    if (v0 < 0 || v1 < 0 || v2 < 0 || v3 < 0 || grow_arrays(b) < 0)
        return -1;
    add_triangle(b, v0, v1, v2, g);
    add_triangle(b, v0, v2, v3, g);
    return 0;
}

static int march(builder *b, const creature *c, const double *lo, double h, const int *n)
{
    size_t sx = (size_t)n[0] + 1, sy = (size_t)n[1] + 1, np = sx * sy * ((size_t)n[2] + 1);
    double *val = malloc(np * sizeof *val);
    if (!val)
        return -1;
    for (int z = 0; z <= n[2]; z++)
        for (int y = 0; y <= n[1]; y++)
            for (int x = 0; x <= n[0]; x++) {
                double p[3] = {lo[0] + x * h, lo[1] + y * h, lo[2] + z * h};
                double f = field(c, p);
                val[(z * sy + y) * sx + x] = f == 0 ? 1e-12 : f; /* never on a corner */
            }
    int rc = 0;
    for (int z = 0; z < n[2] && !rc; z++)
        for (int y = 0; y < n[1] && !rc; y++)
            for (int x = 0; x < n[0] && !rc; x++) {
                size_t id[8];
                double pos[8][3], v[8];
                int neg = 0;
                for (int k = 0; k < 8; k++) {
                    int dx = k & 1, dy = k >> 1 & 1, dz = k >> 2 & 1;
                    id[k] = ((z + dz) * sy + (y + dy)) * sx + (x + dx);
                    pos[k][0] = lo[0] + (x + dx) * h;
                    pos[k][1] = lo[1] + (y + dy) * h;
                    pos[k][2] = lo[2] + (z + dz) * h;
                    v[k] = val[id[k]];
                    neg += v[k] < 0;
                }
                if (neg == 0 || neg == 8)
                    continue;
                for (int t = 0; t < 6 && !rc; t++) {
                    size_t tid[4];
                    double tpos[4][3], tv[4];
                    for (int m = 0; m < 4; m++) {
                        tid[m] = id[kuhn[t][m]];
                        memcpy(tpos[m], pos[kuhn[t][m]], sizeof tpos[m]);
                        tv[m] = v[kuhn[t][m]];
                    }
                    rc = march_tet(b, tid, tpos, tv);
                }
            }
    free(val);
    return rc;
}

/* ---- clean-up: relax along the surface, keep the largest piece ------ */

/* vertices moved halfway to their neighbours' centroid within the tangent
 * plane, then back onto the zero set: marching tetrahedra leaves slivers */
static int relax(gim_mesh *m, const creature *c, double h, int iterations)
{
    int *deg = calloc((size_t)m->nv + 1, sizeof *deg), *adj = malloc(sizeof(int) * 6 * (size_t)m->nf);
    double *acc = malloc(sizeof(double) * 3 * (size_t)m->nv);
    if (!deg || !adj || !acc) {
        free(deg);
        free(adj);
        free(acc);
        return -1;
    }
    for (int i = 0; i < 3 * m->nf; i++)
        deg[m->f[i] + 1] += 2;
    for (int i = 0; i < m->nv; i++)
        deg[i + 1] += deg[i];
    int *fill = calloc((size_t)m->nv, sizeof *fill);
    if (!fill) {
        free(deg);
        free(adj);
        free(acc);
        return -1;
    }
    for (int t = 0; t < m->nf; t++)
        for (int k = 0; k < 3; k++) {
            int a = m->f[3 * t + k];
            adj[deg[a] + fill[a]++] = m->f[3 * t + (k + 1) % 3];
            adj[deg[a] + fill[a]++] = m->f[3 * t + (k + 2) % 3];
        }
    free(fill);
    double e = 0.05 * h;
    for (int it = 0; it < iterations; it++) {
        for (int i = 0; i < m->nv; i++) {
            double q[3] = {0, 0, 0}, p[3], g[3];
            int nn = deg[i + 1] - deg[i];
            for (int k = deg[i]; k < deg[i + 1]; k++)
                for (int a = 0; a < 3; a++)
                    q[a] += m->v[3 * adj[k] + a] / nn;
            for (int a = 0; a < 3; a++)
                p[a] = m->v[3 * i + a];
            for (int a = 0; a < 3; a++) {
                double u[3], w[3];
                memcpy(u, p, sizeof u);
                memcpy(w, p, sizeof w);
                u[a] += e;
                w[a] -= e;
                g[a] = (field(c, u) - field(c, w)) / (2 * e);
            }
            double gg = dot3(g, g);
            if (gg < 1e-12)
                continue;
            double mv[3], mg;
            for (int a = 0; a < 3; a++)
                mv[a] = 0.5 * (q[a] - p[a]);
            mg = dot3(mv, g) / gg;
            for (int a = 0; a < 3; a++)
                p[a] += mv[a] - mg * g[a];
            for (int s = 0; s < 2; s++) { /* Newton steps onto f = 0 */
                double f = field(c, p);
                for (int a = 0; a < 3; a++)
                    p[a] -= f * g[a] / gg;
            }
            for (int a = 0; a < 3; a++)
                acc[3 * i + a] = p[a];
        }
        for (int i = 0; i < 3 * m->nv; i++)
            m->v[i] = (float)acc[i];
    }
    free(deg);
    free(adj);
    free(acc);
    return 0;
}

static int find_root(int *parent, int a)
{
    while (parent[a] != a)
        a = parent[a] = parent[parent[a]];
    return a;
}

/* keep the piece with the most faces; its genus in *genus */
static int keep_largest(gim_mesh *m, int *genus)
{
    int *parent = malloc(sizeof(int) * (size_t)m->nv), *count = calloc((size_t)m->nv, sizeof(int));
    if (!parent || !count) {
        free(parent);
        free(count);
        return -1;
    }
    for (int i = 0; i < m->nv; i++)
        parent[i] = i;
    for (int t = 0; t < m->nf; t++)
        for (int k = 1; k < 3; k++) {
            int a = find_root(parent, m->f[3 * t]), b = find_root(parent, m->f[3 * t + k]);
            parent[a] = b;
        }
    int best = 0;
    for (int t = 0; t < m->nf; t++) {
        int r = find_root(parent, m->f[3 * t]);
        if (++count[r] > count[best])
            best = r;
    }
    /* renumber the kept vertices (count reused as the new index) */
    for (int i = 0; i < m->nv; i++)
        count[i] = find_root(parent, i) == best ? 0 : -1;
    int nv = 0, nf = 0;
    for (int i = 0; i < m->nv; i++)
        if (count[i] == 0) {
            count[i] = nv;
            memmove(m->v + 3 * nv, m->v + 3 * i, 3 * sizeof(float));
            nv++;
        }
    for (int t = 0; t < m->nf; t++)
        if (count[m->f[3 * t]] >= 0) {
            for (int k = 0; k < 3; k++)
                m->f[3 * nf + k] = count[m->f[3 * t + k]];
            nf++;
        }
    m->nv = nv;
    m->nf = nf;
    /* closed manifold: E = 3F/2, so chi = V - F/2 */
    *genus = (2 - (nv - nf / 2)) / 2;
    free(parent);
    free(count);
    return 0;
}

static void box_add(double *lo, double *hi, const double *p, double r)
{
    for (int i = 0; i < 3; i++) {
        lo[i] = fmin(lo[i], p[i] - r);
        hi[i] = fmax(hi[i], p[i] + r);
    }
}

static int mesh_creature(const creature *c, int resolution, gim_mesh *m)
{
    double lo[3], hi[3], h = 0;
    for (int i = 0; i < 3; i++) {
        lo[i] = -c->r[i];
        hi[i] = c->r[i];
    }
    for (int i = 0; i < c->nc; i++) {
        box_add(lo, hi, c->c[i].a, c->c[i].ra);
        box_add(lo, hi, c->c[i].b, c->c[i].rb);
    }
    for (int i = 0; i < 3; i++) {
        lo[i] -= 0.1;
        hi[i] += 0.1;
        h = fmax(h, (hi[i] - lo[i]) / resolution);
    }
    int n[3];
    for (int i = 0; i < 3; i++)
        n[i] = (int)ceil((hi[i] - lo[i]) / h);
    builder b;
    memset(&b, 0, sizeof b);
    int rc = march(&b, c, lo, h, n);
    free(b.keys);
    free(b.vals);
    m->v = malloc(sizeof(float) * 3 * ((size_t)b.nv + 1));
    for (int i = 0; m->v && i < 3 * b.nv; i++)
        m->v[i] = (float)b.v[i];
    free(b.v);
    if (!m->v)
        rc = -1;
    m->f = b.f;
    m->nv = b.nv;
    m->nf = b.nf;
    if (rc == 0)
        rc = relax(m, c, h, 3);
    return rc;
}

int creature_make(const creature_params *p, gim_mesh *m, char *err, size_t errlen)
{
    memset(m, 0, sizeof *m);
    if (p->resolution < 32 || p->resolution > 400) {
        snprintf(err, errlen, "the grid resolution must be 32 to 400 cells (got %d)", p->resolution);
        return -1;
    }
    creature c; /* 7 KB */
    for (int attempt = 0; attempt < MAX_ATTEMPTS; attempt++) {
        uint64_t s = (uint64_t)p->seed * 0x2545F4914F6CDD1DULL + (uint64_t)attempt;
        creature_draw(&c, &s);
        int genus = 0;
        if (mesh_creature(&c, p->resolution, m) < 0 || keep_largest(m, &genus) < 0) {
            gim_mesh_free(m);
            snprintf(err, errlen, "out of memory");
            return -1;
        }
        if (genus == 0 && m->nf >= 4)
            return 0;
        gim_mesh_free(m); /* limbs that touched: draw them again */
    }
    snprintf(err, errlen, "seed %u gives no genus-0 creature in %d draws", p->seed, MAX_ATTEMPTS);
    return -1;
}
