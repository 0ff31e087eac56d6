/* mesh.c - geometry image to a closed, consistently oriented mesh. */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "gim.h"
#include "grid_twins.h"
#include "sgi_decoder.h"
#include "sgi_grid.h"

static void add_tri(gim_mesh *m, const int *id, int n, int a, int b, int c)
{
    int *f = m->f + 3 * m->nf++;
    f[0] = id[a];
    f[1] = id[b];
    f[2] = id[c];
    (void)n;
}

static double signed_volume(const gim_mesh *m)
{
    double v = 0;
    for (int i = 0; i < m->nf; i++) {
        const float *a = m->v + 3 * m->f[3 * i], *b = m->v + 3 * m->f[3 * i + 1],
                    *c = m->v + 3 * m->f[3 * i + 2];
        v += a[0] * ((double)b[1] * c[2] - (double)b[2] * c[1]) -
             a[1] * ((double)b[0] * c[2] - (double)b[2] * c[0]) +
             a[2] * ((double)b[0] * c[1] - (double)b[1] * c[0]);
    }
    return v / 6;
}

/* Leave out the vertices no face uses, renumbering the faces' */
static void drop_unused(gim_mesh *m)
{
    int *map = calloc((size_t)m->nv + 1, sizeof *map);
    if (!map)
        return; /* the unused vertices stay: still the same surface */
    for (int i = 0; i < 3 * m->nf; i++)
        map[m->f[i]] = 1;
    int nv = 0;
    for (int v = 0; v < m->nv; v++)
        if (map[v]) {
            memmove(m->v + 3 * nv, m->v + 3 * v, 3 * sizeof(float));
            map[v] = nv++;
        }
    for (int i = 0; i < 3 * m->nf; i++)
        m->f[i] = map[m->f[i]];
    m->nv = nv;
    free(map);
}

static int in_hole(const gim_mesh *m, const int *id, int s)
{
    return isnan(m->v[3 * id[s]]);
}

int gim_to_mesh(const gim *g, gim_mesh *m)
{
    int n = g->n;
    memset(m, 0, sizeof *m);
    int *id = malloc((size_t)n * n * sizeof *id);
    m->v = malloc((size_t)n * n * 3 * sizeof(float));
    m->f = malloc((size_t)(n - 1) * (n - 1) * 6 * sizeof(int));
    if (!id || !m->v || !m->f) {
        free(id);
        gim_mesh_free(m);
        return -1;
    }
    /* one vertex per canonical sample; copies share their twin's vertex */
    for (int y = 0; y < n; y++)
        for (int x = 0; x < n; x++)
            if (!sgi_grid_is_copy(n, x, y)) {
                memcpy(m->v + 3 * m->nv, g->xyz + ((size_t)y * n + x) * 3, 3 * sizeof(float));
                id[y * n + x] = m->nv++;
            }
    sgi_grid_copy_twins(id, n, sizeof id[0]);
    int holes = 0;
    for (int y = 0; y < n - 1; y++)
        for (int x = 0; x < n - 1; x++) {
            int a = y * n + x, b = a + 1, c = a + n, d = c + 1;
            int t[6] = {a, c, b, b, c, d}, u[6] = {a, c, d, a, d, b};
            const int *q = sgi_grid_cell_slash(n, x, y) ? t : u;
            for (int k = 0; k < 6; k += 3) {
                if (in_hole(m, id, q[k]) || in_hole(m, id, q[k + 1]) || in_hole(m, id, q[k + 2]))
                    holes = 1;
                else
                    add_tri(m, id, n, q[k], q[k + 1], q[k + 2]);
            }
        }
    free(id);
    /* The spherical map keeps the mesh's orientation (sphere_param.c) and
     * the grid's triangles run against it, so an image with holes, whose
     * volume says nothing, is turned as every closed one is. */
    if (holes)
        drop_unused(m);
    if (holes || signed_volume(m) < 0)
        for (int i = 0; i < m->nf; i++) {
            int t = m->f[3 * i + 1];
            m->f[3 * i + 1] = m->f[3 * i + 2];
            m->f[3 * i + 2] = t;
        }
    return 0;
}

void gim_mesh_free(gim_mesh *m)
{
    free(m->v);
    free(m->f);
    memset(m, 0, sizeof *m);
}

static const char *ext_of(const char *path)
{
    const char *d = strrchr(path, '.');
    return d ? d + 1 : "";
}

int gim_mesh_write(const char *path, const gim_mesh *m, char *err, size_t errlen)
{
    const char *e = ext_of(path);
    int kind = !strcmp(e, "ply") ? 0 : !strcmp(e, "obj") ? 1 : !strcmp(e, "off") ? 2 : -1;
    if (kind < 0) {
        snprintf(err, errlen, "%s: unknown mesh format '.%s' (use .ply, .obj or .off)", path, e);
        return -1;
    }
    FILE *f = cli_create(path, err, errlen);
    if (!f)
        return -1;
    int ok = 1;
    if (kind == 0) {
        uint16_t one = 1;
        ok = fprintf(f,
                     "ply\nformat binary_%s_endian 1.0\ncomment sgi decoded geometry image\n"
                     "element vertex %d\nproperty float x\nproperty float y\nproperty float z\n"
                     "element face %d\nproperty list uchar int vertex_indices\nend_header\n",
                     *(uint8_t *)&one ? "little" : "big", m->nv, m->nf) > 0;
        ok = ok && fwrite(m->v, sizeof(float), (size_t)m->nv * 3, f) == (size_t)m->nv * 3;
        for (int i = 0; ok && i < m->nf; i++) {
            uint8_t three = 3;
            ok = fwrite(&three, 1, 1, f) == 1 && fwrite(m->f + 3 * i, sizeof(int), 3, f) == 3;
        }
    } else {
        if (kind == 2)
            ok = fprintf(f, "OFF\n%d %d 0\n", m->nv, m->nf) > 0;
        for (int i = 0; ok && i < m->nv; i++)
            ok = fprintf(f, "%s%.9g %.9g %.9g\n", kind == 1 ? "v " : "", m->v[3 * i],
                         m->v[3 * i + 1], m->v[3 * i + 2]) > 0;
        for (int i = 0; ok && i < m->nf; i++) {
            const int *t = m->f + 3 * i, b = kind == 1;
            ok = (kind == 1 ? fprintf(f, "f %d %d %d\n", t[0] + b, t[1] + b, t[2] + b)
                            : fprintf(f, "3 %d %d %d\n", t[0], t[1], t[2])) > 0;
        }
    }
    return cli_close_written(f, ok, path, err, errlen);
}

int gim_write_output(const char *path, const gim *g, char *err, size_t errlen)
{
    if (!strcmp(cli_ext(path), "pfm"))
        return gim_write_pfm(path, g, err, errlen);
    gim_mesh m;
    int rc = gim_to_mesh(g, &m);
    if (rc < 0)
        snprintf(err, errlen, "out of memory");
    else
        rc = gim_mesh_write(path, &m, err, errlen);
    gim_mesh_free(&m);
    return rc;
}

int gim_parts_to_mesh(const gim *g, int np, gim_mesh *m)
{
    memset(m, 0, sizeof *m);
    for (int i = 0; i < np; i++) {
        gim_mesh p;
        if (gim_to_mesh(&g[i], &p) < 0) {
            gim_mesh_free(m);
            return -1;
        }
        float *v = realloc(m->v, sizeof(float) * 3 * ((size_t)m->nv + p.nv + 1));
        int *f = realloc(m->f, sizeof(int) * 3 * ((size_t)m->nf + p.nf + 1));
        if (v)
            m->v = v;
        if (f)
            m->f = f;
        if (!v || !f) {
            gim_mesh_free(&p);
            gim_mesh_free(m);
            return -1;
        }
        memcpy(m->v + 3 * m->nv, p.v, sizeof(float) * 3 * (size_t)p.nv);
        for (int k = 0; k < 3 * p.nf; k++)
            m->f[3 * m->nf + k] = p.f[k] + m->nv;
        m->nv += p.nv;
        m->nf += p.nf;
        gim_mesh_free(&p);
    }
    return 0;
}

int gim_mesh_to_trimesh(const gim_mesh *m, sgi_trimesh *t)
{
    memset(t, 0, sizeof *t);
    t->v = malloc(sizeof(double) * 3 * ((size_t)m->nv + 1));
    t->f = malloc(sizeof(int) * 3 * ((size_t)m->nf + 1));
    if (!t->v || !t->f) {
        sgi_trimesh_free(t);
        return -1;
    }
    t->nv = m->nv;
    t->nf = m->nf;
    for (int i = 0; i < 3 * m->nv; i++)
        t->v[i] = m->v[i];
    memcpy(t->f, m->f, sizeof(int) * 3 * (size_t)m->nf);
    return 0;
}

int gim_to_trimesh(const gim *g, sgi_trimesh *t)
{
    gim_mesh m;
    memset(t, 0, sizeof *t);
    if (gim_to_mesh(g, &m) < 0)
        return -1;
    int rc = gim_mesh_to_trimesh(&m, t);
    gim_mesh_free(&m);
    return rc;
}

int gim_decode(const uint8_t *s, size_t len, int n, gim *g)
{
    int32_t *buf = malloc(SGI_DECODER_BUFFER_SIZE((uint32_t)n));
    if (!buf)
        return -1;
    sgi_decoder d;
    sgi_image im;
    int rc = -1;
    g->n = 0, g->xyz = NULL;
    if (sgi_decoder_init(&d, buf, SGI_DECODER_BUFFER_SIZE((uint32_t)n), SGI_LEVEL_FINEST) >= 0 &&
        sgi_decoder_feed(&d, s, len) >= 0 && sgi_decoder_finish(&d, &im) >= 0) {
        const sgi_info *in = sgi_decoder_info(&d);
        rc = gim_from_decoded(im.samples, (int)im.grid, in->offset_bits, in->scale_bits, g);
    }
    free(buf);
    return rc;
}
