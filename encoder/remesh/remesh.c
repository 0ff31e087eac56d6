/* remesh.c - point location on the sphere and barycentric sampling. */
#include "remesh.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sgi_grid.h"
#include "spherical.h"

/* Seeds: for each cell of a latitude-longitude grid, a triangle near its
 * centre, so that every walk starts close to its target. */
#define SEED_LAT 64
#define SEED_LON 128

typedef struct {
    const sgi_trimesh *m;
    const double *p; /* sphere positions */
    int *adj;
    int seed[SEED_LAT * SEED_LON];
    unsigned rng;
    long steps;
} locator;

static int cell_of(const double *s)
{
    double lat = acos(fmax(-1.0, fmin(1.0, s[2]))), lon = atan2(s[1], s[0]) + M_PI;
    int i = (int)(lat / M_PI * SEED_LAT), j = (int)(lon / (2 * M_PI) * SEED_LON);
    i = i < 0 ? 0 : i >= SEED_LAT ? SEED_LAT - 1 : i;
    j = j < 0 ? 0 : j >= SEED_LON ? SEED_LON - 1 : j;
    return i * SEED_LON + j;
}

/* Stochastic visibility walk: cross an edge the target lies beyond,
 * choosing at random among several (this cannot cycle). */
static int walk(locator *L, int f, const double *s)
{
    const int *F = L->m->f;
    for (long it = 0; it < 4L * L->m->nf + 100; it++) {
        int out[3], no = 0;
        for (int i = 0; i < 3; i++) {
            const double *a = L->p + 3 * F[3 * f + i], *b = L->p + 3 * F[3 * f + (i + 1) % 3];
            double n[3];
            sg_cross(a, b, n);
            if (sg_dot(n, s) < 0)
                out[no++] = i;
        }
        L->steps++;
        if (!no)
            return f;
        L->rng = L->rng * 1664525u + 1013904223u;
        f = L->adj[3 * f + out[(L->rng >> 16) % (unsigned)no]];
    }
    return -1;
}

static int locator_init(locator *L, const sgi_trimesh *m, const double *p)
{
    L->m = m;
    L->p = p;
    L->rng = 1;
    L->steps = 0;
    L->adj = malloc(sizeof(int) * 3 * (size_t)m->nf);
    if (!L->adj || sgi_trimesh_face_adjacency(m, L->adj) < 0)
        return -1;
    int f = 0;
    for (int i = 0; i < SEED_LAT; i++)
        for (int j = 0; j < SEED_LON; j++) {
            double lat = (i + 0.5) * M_PI / SEED_LAT, lon = (j + 0.5) * 2 * M_PI / SEED_LON - M_PI;
            double s[3] = {sin(lat) * cos(lon), sin(lat) * sin(lon), cos(lat)};
            f = walk(L, f, s);
            if (f < 0)
                return -1;
            L->seed[i * SEED_LON + j] = f;
        }
    return 0;
}

/* the surface point over sphere point s in face f: central projection
 * onto the face's plane, then barycentric weights */
static void blend(const locator *L, int f, const double *s, float *out)
{
    const int *t = L->m->f + 3 * f;
    const double *a = L->p + 3 * t[0], *b = L->p + 3 * t[1], *c = L->p + 3 * t[2];
    double n[3], x[3];
    sg_tri_normal(a, b, c, n);
    double lam = sg_dot(n, a) / sg_dot(n, s), nn = sg_dot(n, n), bc[3];
    for (int k = 0; k < 3; k++)
        x[k] = lam * s[k];
    const double *v[3] = {a, b, c};
    for (int i = 0; i < 3; i++) {
        const double *p = v[(i + 1) % 3], *q = v[(i + 2) % 3];
        double e1[3], e2[3], cr[3];
        for (int k = 0; k < 3; k++) {
            e1[k] = p[k] - x[k];
            e2[k] = q[k] - x[k];
        }
        sg_cross(e1, e2, cr);
        bc[i] = sg_dot(cr, n) / nn;
    }
    double sum = bc[0] + bc[1] + bc[2];
    for (int k = 0; k < 3; k++) {
        double r = 0;
        for (int i = 0; i < 3; i++)
            r += bc[i] / sum * L->m->v[3 * t[i] + k];
        out[k] = (float)r;
    }
}

int sgi_remesh(const sgi_trimesh *m, const double *sphere, int n, const sgi_octa_options *o,
               float *xyz, sgi_remesh_stats *stats, char *err, size_t errlen)
{
    sgi_remesh_stats dummy;
    if (!stats)
        stats = &dummy;
    memset(stats, 0, sizeof *stats);
    double *dir = malloc(sizeof(double) * 3 * (size_t)n * n);
    locator L;
    memset(&L, 0, sizeof L);
    int rc = -1;
    if (!dir || sgi_octa_map(n, o, dir, &stats->octa_efficiency) < 0) {
        snprintf(err, errlen, "out of memory");
        goto done;
    }
    if (locator_init(&L, m, sphere) < 0) {
        snprintf(err, errlen, "point location failed: the spherical map is not a triangulation");
        goto done;
    }
    int f = 0;
    for (int y = 0; y < n; y++)
        for (int x = 0; x < n; x++) {
            if (sgi_grid_is_copy(n, x, y))
                continue;
            const double *s = dir + 3 * ((size_t)y * n + x);
            int g = walk(&L, x == 0 ? L.seed[cell_of(s)] : f, s);
            if (g < 0) {
                snprintf(err, errlen, "sample (%d, %d) could not be located on the sphere", x, y);
                goto done;
            }
            f = g;
            blend(&L, f, s, xyz + 3 * ((size_t)y * n + x));
        }
    for (int y = 0; y < n; y++)
        for (int x = 0; x < n; x++)
            if (sgi_grid_is_copy(n, x, y)) {
                int cx = x, cy = y;
                sgi_grid_canonical(n, &cx, &cy);
                memcpy(xyz + 3 * ((size_t)y * n + x), xyz + 3 * ((size_t)cy * n + cx), 3 * sizeof(float));
            }
    stats->walk_steps = L.steps;
    rc = 0;
done:
    free(L.adj);
    free(dir);
    return rc;
}
