/* test_param - spherical parametrization, remeshing and the whole encoder
 * on real meshes (the CGAL test meshes, `make meshes`). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "gim.h"
#include "helpers.h"
#include "mesh_to_gim.h"
#include "sgi_encoder.h"
#include "sgi_grid.h"
#include "surface_distance.h"

static sgi_trimesh load(const char *name)
{
    const char *d = getenv("SGI_MESHES");
    char p[512];
    snprintf(p, sizeof p, "%s/%s.off", d ? d : "meshes", name);
    sgi_trimesh m;
    char err[1024];
    if (sgi_mesh_load(p, &m, NULL, err, sizeof err) != 0)
        fail_msg("%s", err);
    return m;
}

/* The map is a bijection: every spherical triangle positive, areas 4 pi. */
static void bijective_on_real_meshes(void **state)
{
    (void)state;
    const char *names[] = {"cow", "camel", "fandisk"};
    for (size_t i = 0; i < sizeof names / sizeof *names; i++) {
        sgi_trimesh m = load(names[i]);
        double *s = malloc(sizeof(double) * 3 * (size_t)m.nv);
        sgi_param_options o;
        sgi_param_defaults(&o);
        sgi_param_stats st;
        char err[512];
        if (sgi_sphere_parametrize(&m, &o, s, &st, err, sizeof err) != 0)
            fail_msg("%s: %s", names[i], err);
        assert_int_equal(sgi_sphere_check(&m, s, &st), 0);
        assert_true(st.min_orientation > 0);
        for (int v = 0; v < m.nv; v++) {
            double r2 = s[3 * v] * s[3 * v] + s[3 * v + 1] * s[3 * v + 1] + s[3 * v + 2] * s[3 * v + 2];
            assert_true(r2 > 1 - 1e-9 && r2 < 1 + 1e-9);
        }
        print_message("%s: %d vertices, stretch efficiency %.3f\n", names[i], m.nv,
                      st.stretch_efficiency);
        assert_true(st.stretch_efficiency > 0.3);
        /* a folded map is caught */
        int *f = m.f;
        int t = f[1];
        f[1] = f[2];
        f[2] = t;
        assert_int_equal(sgi_sphere_check(&m, s, &st), -1);
        free(s);
        sgi_trimesh_free(&m);
    }
}

/* remesh, encode, decode, and measure the surface error (as Metro) */
static double end_to_end(const char *name, size_t bytes, int n, gim *g_out)
{
    sgi_trimesh m = load(name);
    sgi_gim_options o;
    sgi_gim_defaults(&o);
    o.size = n;
    gim g = {n, malloc(sizeof(float) * 3 * (size_t)n * n)};
    char err[512];
    if (sgi_mesh_to_gim(&m, &o, g.xyz, NULL, NULL, err, sizeof err) != 0)
        fail_msg("%s: %s", name, err);
    /* the boundary symmetry holds exactly */
    for (int y = 0; y < n; y++)
        for (int x = 0; x < n; x++) {
            int cx = x, cy = y;
            sgi_grid_canonical(n, &cx, &cy);
            assert_memory_equal(g.xyz + 3 * ((size_t)y * n + x), g.xyz + 3 * ((size_t)cy * n + cx),
                                3 * sizeof(float));
        }
    sgi_encode_params p;
    sgi_encode_defaults(&p);
    p.max_bytes = bytes;
    uint8_t *s;
    size_t len;
    assert_int_equal(sgi_encode_image(g.xyz, n, &p, &s, &len, NULL, err, sizeof err), 0);
    assert_true(len <= bytes);
    th_decode_result r = th_decode(s, len, SGI_LEVEL_FINEST, 0, 0);
    assert_int_equal(r.status, SGI_OK);
    gim_mesh dm;
    assert_int_equal(gim_to_mesh(&r.image, &dm), 0);
    sgi_trimesh d = {dm.nv, dm.nf, malloc(sizeof(double) * 3 * (size_t)dm.nv), dm.f};
    for (int i = 0; i < 3 * dm.nv; i++)
        d.v[i] = dm.v[i];
    /* the decoded mesh is a closed, connected, manifold genus-0 surface */
    if (sgi_mesh_validate(&d, err, sizeof err) != 0)
        fail_msg("decoded %s: %s", name, err);
    sgi_surface_error e;
    assert_int_equal(sgi_surface_distance(&m, &d, 200000, 1, &e), 0);
    free(d.v);
    gim_mesh_free(&dm);
    th_result_free(&r);
    free(s);
    sgi_trimesh_free(&m);
    if (g_out)
        *g_out = g;
    else
        gim_free(&g);
    print_message("%s %dx%d at %zu bytes: %.2f dB (Metro-style surface PSNR)\n", name, n, n, len,
                  e.psnr);
    return e.psnr;
}

/* Floors this code reaches, to catch regressions (BENCHMARKS.md has the
 * full figures). */
static void bunny_end_to_end(void **state)
{
    (void)state;
    assert_true(end_to_end("bunny00", 3000, 513, NULL) > 61.0);
}

static void camel_end_to_end(void **state)
{
    (void)state;
    assert_true(end_to_end("camel", 3000, 257, NULL) > 44.0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(bijective_on_real_meshes),
        cmocka_unit_test(bunny_end_to_end),
        cmocka_unit_test(camel_end_to_end),
    };
    return cmocka_run_group_tests_name("parametrization and remeshing", tests, NULL, NULL);
}
