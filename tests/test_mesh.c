/* test_mesh - decoded meshes are closed genus-0 2-manifolds. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "helpers.h"
#include "remesh.h"
#include "sgi_mesh.h"

typedef struct {
    int a, b, count, forward;
} edge;

static int cmp_edge(const void *x, const void *y)
{
    const edge *p = x, *q = y;
    return p->a != q->a ? (p->a > q->a) - (p->a < q->a) : (p->b > q->b) - (p->b < q->b);
}

/* Every edge in exactly two faces, used once in each direction; V - E + F
 * = 2; no degenerate face. */
static void check_closed_genus0(const gim_mesh *m)
{
    size_t ne = (size_t)m->nf * 3;
    edge *e = malloc(ne * sizeof *e);
    for (int f = 0; f < m->nf; f++)
        for (int k = 0; k < 3; k++) {
            int u = m->f[3 * f + k], v = m->f[3 * f + (k + 1) % 3];
            assert_true(u != v);
            edge *x = &e[3 * f + k];
            x->a = u < v ? u : v;
            x->b = u < v ? v : u;
            x->forward = u < v;
        }
    qsort(e, ne, sizeof *e, cmp_edge);
    size_t unique = 0;
    for (size_t i = 0; i < ne;) {
        size_t j = i;
        int fw = 0;
        while (j < ne && e[j].a == e[i].a && e[j].b == e[i].b)
            fw += e[j++].forward;
        assert_int_equal(j - i, 2); /* manifold, closed */
        assert_int_equal(fw, 1);    /* consistently oriented */
        unique++;
        i = j;
    }
    assert_int_equal((long)m->nv - (long)unique + m->nf, 2);
    free(e);
}

static void decoded_mesh_is_watertight(void **state)
{
    (void)state;
    int sizes[] = {5, 9, 33, 129};
    for (size_t i = 0; i < sizeof sizes / sizeof *sizes; i++) {
        size_t len;
        uint8_t *st = th_encode_shape(GIM_SUPERQUADRIC, sizes[i], 2000, 1, &len);
        th_decode_result r = th_decode(st, len, SGI_LEVEL_FINEST, 0, 0);
        assert_int_equal(r.status, SGI_OK);
        gim_mesh m;
        assert_int_equal(gim_to_mesh(&r.image, &m), 0);
        int n = sizes[i];
        assert_int_equal(m.nf, 2 * (n - 1) * (n - 1));
        assert_int_equal(m.nv, n * n - (4 * ((n - 1) / 2) - 1));
        check_closed_genus0(&m);
        gim_mesh_free(&m);
        th_result_free(&r);
        free(st);
    }
}

/* Outward orientation: the signed volume of the unit sphere's mesh is
 * positive and close to 4/3 pi. */
static void outward_and_written(void **state)
{
    (void)state;
    gim g = th_shape(GIM_SPHERE, 65);
    gim_mesh m;
    assert_int_equal(gim_to_mesh(&g, &m), 0);
    double vol = 0;
    for (int i = 0; i < m.nf; i++) {
        const float *a = m.v + 3 * m.f[3 * i], *b = m.v + 3 * m.f[3 * i + 1], *c = m.v + 3 * m.f[3 * i + 2];
        vol += (a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) +
                a[2] * (b[0] * c[1] - b[1] * c[0])) / 6.0;
    }
    assert_true(vol > 4.0 && vol < 4.19);
    /* outward whatever the image's handedness and wherever the shape is:
     * mirrored, and far from the origin along each axis (where the volume
     * of a wrong orientation test is no longer the shape's) */
    for (int c = 0; c < 7; c++) {
        gim h = th_shape(GIM_SPHERE, 33);
        for (long i = 0; i < 33L * 33; i++) {
            if (c % 2)
                h.xyz[3 * i] = -h.xyz[3 * i];
            if (c > 0)
                h.xyz[3 * i + (c - 1) / 2] += c % 4 == 1 ? 40.0f : -25.0f;
        }
        gim_mesh hm;
        assert_int_equal(gim_to_mesh(&h, &hm), 0);
        double v = 0, o[3] = {0, 0, 0};
        for (int i = 0; i < hm.nv; i++)
            for (int k = 0; k < 3; k++)
                o[k] += hm.v[3 * i + k] / hm.nv;
        for (int i = 0; i < hm.nf; i++) { /* about the centroid: exact in doubles */
            double a[3], b[3], q[3];
            for (int k = 0; k < 3; k++)
                a[k] = hm.v[3 * hm.f[3 * i] + k] - o[k], b[k] = hm.v[3 * hm.f[3 * i + 1] + k] - o[k],
                q[k] = hm.v[3 * hm.f[3 * i + 2] + k] - o[k];
            v += (a[0] * (b[1] * q[2] - b[2] * q[1]) - a[1] * (b[0] * q[2] - b[2] * q[0]) +
                  a[2] * (b[0] * q[1] - b[1] * q[0])) / 6.0;
        }
        if (!(v > 3.9 && v < 4.19))
            fail_msg("case %d: volume %g, want about 4/3 pi", c, v);
        gim_mesh_free(&hm);
        gim_free(&h);
    }
    char err[1024], path[1024];
    const char *names[] = {"mesh.ply", "mesh.obj", "mesh.off"};
    for (int i = 0; i < 3; i++) {
        /* written, then read back as an input: the same vertices and faces,
         * every index valid, a closed genus-0 surface (sgi_mesh_load checks) */
        snprintf(path, sizeof path, "%s", th_tmp(names[i]));
        assert_int_equal(gim_mesh_write(path, &m, err, sizeof err), 0);
        sgi_trimesh back;
        if (sgi_mesh_load(path, &back, NULL, err, sizeof err) != 0)
            fail_msg("%s read back: %s", names[i], err);
        assert_int_equal(back.nv, m.nv);
        assert_int_equal(back.nf, m.nf);
        for (int v = 0; v < 3 * m.nv; v++)
            assert_true(back.v[v] == m.v[v]); /* floats written exactly */
        for (int f = 0; f < m.nf; f++) {
            const int *a = m.f + 3 * f, *b = back.f + 3 * f;
            int r = b[0] == a[0] ? 0 : b[0] == a[1] ? 1 : 2; /* the same cycle */
            for (int k = 0; k < 3; k++)
                assert_int_equal(b[k], a[(k + r) % 3]);
        }
        sgi_trimesh_free(&back);
        remove(path);
    }
    assert_int_equal(gim_mesh_write(th_tmp("x.stl"), &m, err, sizeof err), -1);
    assert_non_null(strstr(err, "unknown mesh format"));
    gim_mesh_free(&m);
    gim_free(&g);
}

/* PFM round trip keeps every float, and bad files are refused clearly. */
static void pfm_files(void **state)
{
    (void)state;
    gim g = th_shape(GIM_BLOB, 17), h;
    char err[256], pfm[1024];
    snprintf(pfm, sizeof pfm, "%s", th_tmp("test.pfm"));
    assert_int_equal(gim_write_pfm(pfm, &g, err, sizeof err), 0);
    assert_int_equal(gim_read_pfm(pfm, &h, err, sizeof err), 0);
    assert_int_equal(h.n, 17);
    assert_memory_equal(g.xyz, h.xyz, 17 * 17 * 3 * sizeof(float));
    gim_free(&h);
    FILE *f = fopen(pfm, "wb");
    fputs("P6\n17 17\n255\n", f);
    fclose(f);
    assert_int_equal(gim_read_pfm(pfm, &h, err, sizeof err), -1);
    assert_non_null(strstr(err, "PFM"));
    f = fopen(pfm, "wb");
    fputs("PF\n17 17\n-1.0\n", f);
    fwrite(g.xyz, 4, 100, f);
    fclose(f);
    assert_int_equal(gim_read_pfm(pfm, &h, err, sizeof err), -1);
    assert_non_null(strstr(err, "truncated"));
    assert_int_equal(gim_read_pfm("/nonexistent/x.pfm", &h, err, sizeof err), -1);
    /* a big-endian file (positive scale) reads as the same floats */
    f = fopen(pfm, "wb");
    fputs("PF\n17 17\n1.0\n", f);
    for (int y = 16; y >= 0; y--)
        for (int i = 0; i < 17 * 3; i++) {
            uint32_t u;
            memcpy(&u, &g.xyz[(size_t)y * 17 * 3 + (size_t)i], 4);
            unsigned char be[4] = {(unsigned char)(u >> 24), (unsigned char)(u >> 16), (unsigned char)(u >> 8),
                                   (unsigned char)u};
            fwrite(be, 1, 4, f);
        }
    fclose(f);
    assert_int_equal(gim_read_pfm(pfm, &h, err, sizeof err), 0);
    assert_memory_equal(g.xyz, h.xyz, 17 * 17 * 3 * sizeof(float));
    gim_free(&h);
    /* the header's limits, each side of them */
    static const struct {
        const char *head;
        int w, ok;
        const char *why;
    } heads[] = {
        {"PF\n5 5\n-1.0\n", 5, 1, ""},       {"PF\n4 4\n-1.0\n", 4, 0, "5..1025"},
        {"PF\n1025 1025\n-1.0\n", 1025, 1, ""}, {"PF\n1026 1026\n-1.0\n", 1026, 0, "5..1025"},
        {"PF\n17 16\n-1.0\n", 17, 0, "square"}, {"PF\n17 17\n0\n", 17, 0, "scale 0"},
        {"Pf\n17 17\n-1.0\n", 17, 0, "3-channel"}, {"PF\n17\n", 17, 0, "bad header"},
    };
    for (size_t i = 0; i < sizeof heads / sizeof heads[0]; i++) {
        f = fopen(pfm, "wb");
        fputs(heads[i].head, f);
        float zero[3] = {0, 0, 0};
        for (int k = 0; k < heads[i].w * heads[i].w; k++)
            fwrite(zero, 4, 3, f);
        fclose(f);
        int rc = gim_read_pfm(pfm, &h, err, sizeof err);
        if (heads[i].ok ? rc != 0 || h.n != heads[i].w : rc != -1 || !strstr(err, heads[i].why))
            fail_msg("PFM head %zu: rc %d, n %d, '%s'", i, rc, rc ? 0 : h.n, rc ? err : "");
        if (rc == 0)
            gim_free(&h);
        else
            assert_null(h.xyz);
    }
    remove(pfm);
    gim_free(&g);
}

/* A picture frames the shape wherever it is: its silhouette spans 92 % of
 * the picture along its longer side, centred, from every view, and a
 * translated copy draws the same silhouette. */
static void render_frames_the_shape(void **state)
{
    (void)state;
    gim g = th_shape(GIM_ELLIPSOID, 33);
    gim_mesh gm;
    assert_int_equal(gim_to_mesh(&g, &gm), 0);
    enum { W = 200 };
    double *v = malloc(sizeof(double) * 3 * (size_t)gm.nv);
    unsigned char *img = malloc(3 * W * W);
    const double shift[2][3] = {{0, 0, 0}, {37, -12, 5}};
    for (int view = 0; view < 3; view++) {
        long covered[2];
        for (int t = 0; t < 2; t++) {
            for (int i = 0; i < 3 * gm.nv; i++)
                v[i] = gm.v[i] + shift[t][i % 3];
            assert_int_equal(gim_render(v, gm.nv, gm.f, gm.nf, NULL, (gim_view)view, W, img), 0);
            int lo[2] = {W, W}, hi[2] = {-1, -1};
            covered[t] = 0;
            for (int y = 0; y < W; y++)
                for (int x = 0; x < W; x++)
                    if (img[3 * (y * W + x)] | img[3 * (y * W + x) + 1] | img[3 * (y * W + x) + 2]) {
                        covered[t]++;
                        lo[0] = x < lo[0] ? x : lo[0], hi[0] = x > hi[0] ? x : hi[0];
                        lo[1] = y < lo[1] ? y : lo[1], hi[1] = y > hi[1] ? y : hi[1];
                    }
            int span = hi[0] - lo[0] > hi[1] - lo[1] ? hi[0] - lo[0] : hi[1] - lo[1];
            if (abs(span + 1 - 184) > 3 || abs(lo[0] + hi[0] - W) > 4 || abs(lo[1] + hi[1] - W) > 4)
                fail_msg("view %d, shift %d: silhouette x %d..%d, y %d..%d", view, t, lo[0], hi[0], lo[1], hi[1]);
        }
        assert_true(labs(covered[0] - covered[1]) < covered[0] / 100);
    }
    free(v);
    free(img);
    gim_mesh_free(&gm);
    gim_free(&g);
}

/* The remesher's grid sizes: 2^k+1 from 17 to 1025, nothing else. */
static void grid_sizes(void **state)
{
    (void)state;
    char err[256];
    for (int n = -1; n <= 2100; n++) {
        int want = n == 17 || n == 33 || n == 65 || n == 129 || n == 257 || n == 513 || n == 1025 ? 0 : -1;
        if (sgi_remesh_check_size(n, err, sizeof err) != want)
            fail_msg("size %d: %s, want %s", n, want ? "accepted" : "refused", want ? "refused" : "accepted");
    }
    assert_non_null(strstr(err, "2^k+1 from 17 to 1025"));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(decoded_mesh_is_watertight),
        cmocka_unit_test(outward_and_written),
        cmocka_unit_test(pfm_files),
        cmocka_unit_test(grid_sizes),
        cmocka_unit_test(render_frames_the_shape),
    };
    return cmocka_run_group_tests_name("mesh", tests, NULL, NULL);
}
