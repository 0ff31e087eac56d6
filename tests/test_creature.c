/* test_creature - the limbed test shapes: closed genus-0 meshes, the same
 * for the same seed, different across seeds, with limbs that reach far
 * past the body. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "creature.h"
#include "sgi_mesh.h"

static gim_mesh make(unsigned seed, int resolution)
{
    creature_params p = {seed, resolution};
    gim_mesh m;
    char err[256];
    assert_int_equal(creature_make(&p, &m, err, sizeof err), 0);
    return m;
}

/* one closed, connected, manifold, genus-0 surface with no degenerate
 * triangle: what the encoder asks of a mesh */
static void closed_genus_zero(void **state)
{
    (void)state;
    for (unsigned seed = 1; seed <= 4; seed++) {
        gim_mesh m = make(seed, 64);
        sgi_trimesh t;
        assert_int_equal(gim_mesh_to_trimesh(&m, &t), 0);
        char err[256] = "";
        int rc = sgi_mesh_validate(&t, err, sizeof err);
        if (rc != 0)
            fprintf(stderr, "seed %u: %s\n", seed, err);
        assert_int_equal(rc, 0);
        assert_int_equal(m.nv - m.nf / 2, 2); /* Euler: V - E + F = 2 */
        sgi_trimesh_free(&t);
        gim_mesh_free(&m);
    }
}

static void same_seed_same_mesh(void **state)
{
    (void)state;
    gim_mesh a = make(7, 48), b = make(7, 48), c = make(8, 48);
    assert_int_equal(a.nv, b.nv);
    assert_int_equal(a.nf, b.nf);
    assert_memory_equal(a.v, b.v, sizeof(float) * 3 * (size_t)a.nv);
    assert_memory_equal(a.f, b.f, sizeof(int) * 3 * (size_t)a.nf);
    assert_true(c.nv != a.nv || memcmp(c.v, a.v, sizeof(float) * 3 * (size_t)a.nv));
    gim_mesh_free(&a);
    gim_mesh_free(&b);
    gim_mesh_free(&c);
}

/* limbs: the farthest vertex from the centroid lies well past the body
 * (radii at most 1), and the surface is outward (positive volume) */
static void limbs_reach_out(void **state)
{
    (void)state;
    for (unsigned seed = 1; seed <= 3; seed++) {
        gim_mesh m = make(seed, 64);
        double c[3] = {0, 0, 0}, far = 0, vol = 0;
        for (int i = 0; i < m.nv; i++)
            for (int k = 0; k < 3; k++)
                c[k] += m.v[3 * i + k] / m.nv;
        for (int i = 0; i < m.nv; i++) {
            double d = 0;
            for (int k = 0; k < 3; k++)
                d += (m.v[3 * i + k] - c[k]) * (m.v[3 * i + k] - c[k]);
            far = fmax(far, sqrt(d));
        }
        for (int t = 0; t < m.nf; t++) {
            const float *a = m.v + 3 * m.f[3 * t], *b = m.v + 3 * m.f[3 * t + 1], *d = m.v + 3 * m.f[3 * t + 2];
            vol += (a[0] * (b[1] * d[2] - b[2] * d[1]) - a[1] * (b[0] * d[2] - b[2] * d[0]) +
                    a[2] * (b[0] * d[1] - b[1] * d[0])) / 6;
        }
        assert_true(far > 1.8);
        assert_true(vol > 1.0 && vol < 6.0); /* the body's 4/3 pi r^3 or so, and thin limbs */
        gim_mesh_free(&m);
    }
}

/* The benchmark's tuned-on and held-out creatures are these meshes: a
 * change to the generator changes them, and must be pinned again here
 * and measured again there (BENCHMARKS.md, "Shapes with long limbs").
 * Pinned: the marching mesh's counts, and its bounding box to 1e-3. */
static void pinned_shapes(void **state)
{
    (void)state;
    static const struct {
        unsigned seed;
        int nv, nf;
        double lo[3], hi[3];
    } pin[] = {
        {1, 9282, 18560, {-1.5856, -2.0094, -1.5057}, {1.6433, 1.8176, 1.7239}},
        {2, 8424, 16844, {-2.2252, -1.3137, -1.7672}, {1.9386, 1.7403, 1.7500}},
    };
    for (size_t k = 0; k < sizeof pin / sizeof pin[0]; k++) {
        gim_mesh m = make(pin[k].seed, 48);
        assert_int_equal(m.nv, pin[k].nv);
        assert_int_equal(m.nf, pin[k].nf);
        for (int a = 0; a < 3; a++) {
            double lo = INFINITY, hi = -INFINITY;
            for (int i = 0; i < m.nv; i++)
                lo = fmin(lo, m.v[3 * i + a]), hi = fmax(hi, m.v[3 * i + a]);
            assert_true(fabs(lo - pin[k].lo[a]) < 1e-3 && fabs(hi - pin[k].hi[a]) < 1e-3);
        }
        gim_mesh_free(&m);
    }
}

static void resolution_out_of_range(void **state)
{
    (void)state;
    gim_mesh m;
    char err[256] = "";
    creature_params lo = {1, 31}, hi = {1, 401};
    assert_int_equal(creature_make(&lo, &m, err, sizeof err), -1);
    assert_non_null(strstr(err, "32 to 400"));
    assert_int_equal(creature_make(&hi, &m, err, sizeof err), -1);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(closed_genus_zero),
        cmocka_unit_test(same_seed_same_mesh),
        cmocka_unit_test(limbs_reach_out),
        cmocka_unit_test(pinned_shapes),
        cmocka_unit_test(resolution_out_of_range),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
