/* sphere_locate.c - point location on the sphere and the barycentric blend. */
#include "sphere_locate.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "spherical.h"

/* the seed cell of a latitude-longitude table that s falls in */
static int cell_of(const double *s)
{
    double lat = acos(fmax(-1.0, fmin(1.0, s[2]))), lon = atan2(s[1], s[0]) + M_PI;
    int i = (int)(lat / M_PI * SGI_SEED_LAT), j = (int)(lon / (2 * M_PI) * SGI_SEED_LON);
    i = i < 0 ? 0 : i >= SGI_SEED_LAT ? SGI_SEED_LAT - 1 : i;
    j = j < 0 ? 0 : j >= SGI_SEED_LON ? SGI_SEED_LON - 1 : j;
    return i * SGI_SEED_LON + j;
}

/* Stochastic visibility walk: cross an edge the target lies beyond,
 * choosing at random among several (this cannot cycle). */
static int walk(sgi_locator *L, int f, const double *s)
{
    for (long it = 0; it < 4L * L->m->nf + 100; it++) {
        int out[3], no = 0;
        for (int i = 0; i < 3; i++)
            if (sg_dot(L->edge_n + 9 * f + 3 * i, s) < 0)
                out[no++] = i;
        L->steps++;
        if (!no)
            return f;
        L->rng = L->rng * 1664525u + 1013904223u;
        f = L->adj[3 * f + out[(L->rng >> 16) % (unsigned)no]];
    }
    return -1;
}

int sgi_locator_init(sgi_locator *L, const sgi_trimesh *m, const double *p)
{
    memset(L, 0, sizeof *L);
    L->m = m;
    L->p = p;
    L->rng = 1;
    L->adj = malloc(sizeof(int) * 3 * (size_t)m->nf);
    L->edge_n = malloc(sizeof(double) * 9 * (size_t)m->nf);
    if (!L->adj || !L->edge_n || sgi_trimesh_face_adjacency(m, L->adj) < 0)
        return -1;
    for (int f = 0; f < m->nf; f++)
        for (int i = 0; i < 3; i++)
            sg_cross(p + 3 * m->f[3 * f + i], p + 3 * m->f[3 * f + (i + 1) % 3], L->edge_n + 9 * f + 3 * i);
    int f = 0;
    for (int i = 0; i < SGI_SEED_LAT; i++)
        for (int j = 0; j < SGI_SEED_LON; j++) {
            double lat = (i + 0.5) * M_PI / SGI_SEED_LAT, lon = (j + 0.5) * 2 * M_PI / SGI_SEED_LON - M_PI;
            double s[3] = {sin(lat) * cos(lon), sin(lat) * sin(lon), cos(lat)};
            f = walk(L, f, s);
            if (f < 0)
                return -1;
            L->seed[i * SGI_SEED_LON + j] = f;
        }
    return 0;
}

void sgi_locator_free(sgi_locator *L)
{
    free(L->adj);
    free(L->edge_n);
    L->adj = NULL;
    L->edge_n = NULL;
}

/* the surface point over sphere point s in face f: central projection
 * onto the face's plane, then barycentric weights */
static void blend(const sgi_locator *L, int f, const double *s, double *out)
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
        out[k] = r;
    }
}

int sgi_locate(sgi_locator *L, const double s[3], int *hint, double q[3])
{
    int f = walk(L, *hint >= 0 ? *hint : L->seed[cell_of(s)], s);
    if (f < 0)
        return -1;
    *hint = f;
    blend(L, f, s, q);
    return 0;
}
