/* test_metric - the surface metric and the error map against shapes whose
 * distances are known. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

#include "gim.h"
#include "sample_error.h"
#include "surface_distance.h"

/* the watertight mesh of a geometry image, as doubles */
static sgi_trimesh mesh_of(const gim *g)
{
    gim_mesh gm;
    assert_int_equal(gim_to_mesh(g, &gm), 0);
    sgi_trimesh m = {gm.nv, gm.nf, malloc(sizeof(double) * 3 * (size_t)gm.nv), gm.f};
    for (int i = 0; i < 3 * gm.nv; i++)
        m.v[i] = gm.v[i];
    free(gm.v);
    return m;
}

/* the unit sphere's image scaled by r */
static gim sphere(int n, double r)
{
    gim g;
    assert_int_equal(gim_make_shape(GIM_SPHERE, n, &g), 0);
    for (long i = 0; i < 3L * n * n; i++)
        g.xyz[i] = (float)(g.xyz[i] * r);
    return g;
}

static void identical_meshes_measure_zero(void **state)
{
    (void)state;
    gim g = sphere(33, 1);
    sgi_trimesh m = mesh_of(&g);
    sgi_surface_error e;
    assert_int_equal(sgi_surface_distance(&m, &m, 20000, 1, &e), 0);
    assert_true(e.rms < 1e-12 && e.hausdorff < 1e-12);
    assert_true(e.psnr > 200);
    assert_true(e.normal < 1e-4 && e.normal_ab < 1e-4 && e.normal_ba < 1e-4);
    sgi_trimesh_free(&m);
    gim_free(&g);
}

/* Spheres of radii 1 and 1 + d, both finely faceted: every distance is d
 * to within the facets' sagitta, so the RMS is d each way and the PSNR
 * follows from the diagonal 2 sqrt(3) (of the inner one's bounding box). */
static void concentric_spheres_measure_their_gap(void **state)
{
    (void)state;
    const double d = 0.01;
    gim a = sphere(129, 1), b = sphere(129, 1 + d);
    sgi_trimesh ma = mesh_of(&a), mb = mesh_of(&b);
    sgi_surface_error e;
    assert_int_equal(sgi_surface_distance(&ma, &mb, 100000, 1, &e), 0);
    print_message("gap %g: rms %g each way %g / %g, psnr %.2f\n", d, e.rms, e.rms_ab, e.rms_ba, e.psnr);
    assert_true(fabs(e.rms_ab - d) < 0.05 * d && fabs(e.rms_ba - d) < 0.05 * d);
    assert_true(fabs(e.diagonal - 2 * sqrt(3.0)) < 1e-3);
    assert_true(fabs(e.psnr - 20 * log10(e.diagonal / d)) < 0.5);
    /* the error map: every sample of b is d from a, to the same accuracy */
    double *err = malloc(sizeof(double) * 129 * 129);
    assert_int_equal(sgi_sample_errors(&ma, &b, err), 0);
    for (int i = 0; i < 129 * 129; i++)
        assert_true(fabs(err[i] - d) < 0.05 * d);
    /* against itself the map is zero: its samples and its triangles lie on
     * the reference */
    assert_int_equal(sgi_sample_errors(&mb, &b, err), 0);
    for (int i = 0; i < 129 * 129; i++)
        assert_true(err[i] < 1e-6);
    free(err);
    sgi_trimesh_free(&ma);
    sgi_trimesh_free(&mb);
    gim_free(&a);
    gim_free(&b);
}

/* Two unit spheres 20 apart, each outside the other's grid: a point at
 * x = p.c/20 on one is sqrt(401 - 40 x) - 1 from the other, x uniform on
 * [-1, 1] for area-uniform samples, so the RMS is sqrt(401 - 2 * 2402/120 + 1)
 * = 19.0254 each way.  (Points outside the grid once searched every cell
 * for every query.) */
static void far_apart_spheres(void **state)
{
    (void)state;
    gim a = sphere(33, 1), b = sphere(33, 1);
    for (long i = 0; i < 33L * 33; i++)
        b.xyz[3 * i] += 20;
    sgi_trimesh ma = mesh_of(&a), mb = mesh_of(&b);
    sgi_surface_error e;
    assert_int_equal(sgi_surface_distance(&ma, &mb, 20000, 1, &e), 0);
    double want = sqrt(401 - 2 * 2402 / 120.0 + 1);
    print_message("20 apart: rms %.4f / %.4f, want %.4f\n", e.rms_ab, e.rms_ba, want);
    assert_true(fabs(e.rms_ab - want) < 0.03 && fabs(e.rms_ba - want) < 0.03);
    sgi_trimesh_free(&ma);
    sgi_trimesh_free(&mb);
    gim_free(&a);
    gim_free(&b);
}

/* Two parallel squares h apart: every point of one is h from the other
 * (its nearest point straight across), so the RMS is h each way. */
static void plane_offset_measures_it(void **state)
{
    (void)state;
    const double h = 0.0375;
    double va[12] = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0}, vb[12];
    for (int i = 0; i < 12; i++)
        vb[i] = va[i] + (i % 3 == 2 ? h : 0);
    int f[6] = {0, 1, 2, 0, 2, 3};
    sgi_trimesh a = {4, 2, va, f}, b = {4, 2, vb, f};
    sgi_surface_error e;
    assert_int_equal(sgi_surface_distance(&a, &b, 50000, 3, &e), 0);
    assert_true(fabs(e.rms_ab - h) < 1e-12 && fabs(e.rms_ba - h) < 1e-12);
    assert_true(fabs(e.hausdorff - h) < 1e-12);
    assert_true(fabs(e.diagonal - sqrt(2.0)) < 1e-12);
    assert_true(fabs(e.psnr - 20 * log10(sqrt(2.0) / h)) < 1e-9);
}

/* The unit square against itself turned by 20 degrees about its middle
 * line: every pair of normals is 20 degrees apart, both ways. */
static void tilted_plane_measures_its_angle(void **state)
{
    (void)state;
    const double t = 20 * M_PI / 180;
    double va[12] = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0}, vb[12];
    for (int i = 0; i < 4; i++) {
        double y = va[3 * i + 1] - 0.5;
        vb[3 * i] = va[3 * i];
        vb[3 * i + 1] = 0.5 + y * cos(t);
        vb[3 * i + 2] = y * sin(t);
    }
    int f[6] = {0, 1, 2, 0, 2, 3};
    sgi_trimesh a = {4, 2, va, f}, b = {4, 2, vb, f};
    sgi_surface_error e;
    assert_int_equal(sgi_surface_distance(&a, &b, 20000, 5, &e), 0);
    assert_true(fabs(e.normal_ab - 20) < 1e-6 && fabs(e.normal_ba - 20) < 1e-6);
    assert_true(fabs(e.normal - 20) < 1e-6);
}

/* Ripples: the square against a corrugated sheet of 40 strips sloping
 * +-alpha, at most 0.0025 off the plane.  The distance hardly sees them
 * (RMS under the amplitude); the normals are alpha apart everywhere. The
 * normals of the two ways differ when only one is rippled: B's samples
 * each see A's one normal, and A's see the strip nearest them. */
static void ripples_show_in_the_normals(void **state)
{
    (void)state;
    enum { STRIPS = 40 };
    const double w = 1.0 / STRIPS, amp = 0.0025, alpha = atan(2 * amp / w) * 180 / M_PI;
    double va[12] = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0}, vb[6 * (STRIPS + 1)];
    int fa[6] = {0, 1, 2, 0, 2, 3}, fb[6 * STRIPS];
    for (int i = 0; i <= STRIPS; i++)
        for (int y = 0; y < 2; y++) {
            double *p = vb + 3 * (2 * i + y);
            p[0] = i * w, p[1] = y, p[2] = (i & 1) ? amp : -amp;
        }
    for (int i = 0; i < STRIPS; i++) {
        int a = 2 * i, b = 2 * i + 2, c = 2 * i + 3, d = 2 * i + 1, *q = fb + 6 * i;
        q[0] = a, q[1] = b, q[2] = c, q[3] = a, q[4] = c, q[5] = d;
    }
    sgi_trimesh a = {4, 2, va, fa}, b = {2 * (STRIPS + 1), 2 * STRIPS, vb, fb};
    sgi_surface_error e;
    assert_int_equal(sgi_surface_distance(&a, &b, 50000, 7, &e), 0);
    assert_true(e.rms < amp && e.hausdorff <= amp + 1e-12);
    assert_true(alpha > 11 && alpha < 12);
    assert_true(fabs(e.normal_ab - alpha) < 1e-6 && fabs(e.normal_ba - alpha) < 1e-6);
    /* the same sheet facing the other way: the normals are 180 - alpha apart */
    for (int i = 0; i < STRIPS; i++) {
        int *q = fb + 6 * i, t = q[1];
        q[1] = q[2], q[2] = t, t = q[4], q[4] = q[5], q[5] = t;
    }
    assert_int_equal(sgi_surface_distance(&a, &b, 20000, 7, &e), 0);
    assert_true(fabs(e.normal - (180 - alpha)) < 1e-6);
}


/* A surface made ready once measures what the plain call measures, bit for
 * bit (the encoder's passes choose by it), and leaves the normals' figures
 * out (0), which the encoder never reads. */
static void ready_surface_measures_the_same(void **state)
{
    (void)state;
    gim a = sphere(65, 1), b = sphere(33, 1.02);
    for (long i = 0; i < 3L * 33 * 33; i += 3)
        b.xyz[i] = (float)(b.xyz[i] * 1.1); /* an ellipsoid: distances that vary */
    sgi_trimesh ma = mesh_of(&a), mb = mesh_of(&b);
    sgi_surface_error plain, ready;
    sgi_surface *s = sgi_surface_new(&ma);
    assert_non_null(s);
    assert_int_equal(sgi_surface_distance(&ma, &mb, 30000, 3, &plain), 0);
    assert_int_equal(sgi_surface_distance_from(s, &mb, 30000, 3, &ready), 0);
    assert_true(plain.rms > 0.005 && plain.normal > 0.1);
    assert_true(ready.rms_ab == plain.rms_ab && ready.rms_ba == plain.rms_ba);
    assert_true(ready.max_ab == plain.max_ab && ready.max_ba == plain.max_ba);
    assert_true(ready.psnr == plain.psnr && ready.diagonal == plain.diagonal);
    assert_true(ready.normal == 0 && ready.normal_ab == 0 && ready.normal_ba == 0);
    sgi_surface_free(s);
    sgi_trimesh_free(&ma), sgi_trimesh_free(&mb);
    gim_free(&a), gim_free(&b);
}
/* A unit square against one twice as long: A's points all lie on B, B's
 * points past x = 1 are x - 1 from A's edge.  So one way is zero and the
 * other sqrt(1/6) (RMS) and 1 (maximum): the symmetric figures are the
 * larger ones whichever way round, and the diagonal is the first mesh's. */
static void one_sided_distances(void **state)
{
    (void)state;
    double va[12] = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0}, vb[12] = {0, 0, 0, 2, 0, 0, 2, 1, 0, 0, 1, 0};
    int f[6] = {0, 1, 2, 0, 2, 3};
    sgi_trimesh a = {4, 2, va, f}, b = {4, 2, vb, f};
    sgi_surface_error e, r;
    assert_int_equal(sgi_surface_distance(&a, &b, 50000, 5, &e), 0);
    assert_int_equal(sgi_surface_distance(&b, &a, 50000, 5, &r), 0);
    print_message("square in a long one: %g / %g (max %g / %g); reversed %g / %g\n", e.rms_ab, e.rms_ba,
                  e.max_ab, e.max_ba, r.rms_ab, r.rms_ba);
    assert_true(e.rms_ab < 1e-12 && e.max_ab < 1e-12);
    assert_true(fabs(e.rms_ba - sqrt(1 / 6.0)) < 0.01 && fabs(e.max_ba - 1) < 0.01);
    assert_true(e.rms == e.rms_ba && e.hausdorff == e.max_ba);
    assert_true(fabs(r.rms_ab - sqrt(1 / 6.0)) < 0.01 && r.rms_ba < 1e-12);
    assert_true(r.rms == r.rms_ab && r.hausdorff == r.max_ab);
    assert_true(fabs(e.diagonal - sqrt(2.0)) < 1e-12 && fabs(r.diagonal - sqrt(5.0)) < 1e-12);
    assert_true(fabs(r.psnr - 20 * log10(sqrt(5.0) / r.rms)) < 1e-9);
}

/* A square against the same square tilted to z = t x: the distance grows
 * across it, and differs each way.  From A, the tilted plane is
 * t x / sqrt(1 + t^2) away (RMS that over sqrt 3, maximum at x = 1); from
 * B, A is t x below (RMS t / sqrt 3, maximum t). */
static void distance_that_varies(void **state)
{
    (void)state;
    const double t = 0.5, c = sqrt(1 + t * t);
    double va[12] = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0}, vb[12] = {0, 0, 0, 1, 0, t, 1, 1, t, 0, 1, 0};
    int f[6] = {0, 1, 2, 0, 2, 3};
    sgi_trimesh a = {4, 2, va, f}, b = {4, 2, vb, f};
    sgi_surface_error e;
    assert_int_equal(sgi_surface_distance(&a, &b, 100000, 7, &e), 0);
    print_message("tilted: rms %g / %g, max %g / %g\n", e.rms_ab, e.rms_ba, e.max_ab, e.max_ba);
    assert_true(fabs(e.rms_ab - t / c / sqrt(3.0)) < 0.005 * t);
    assert_true(fabs(e.rms_ba - t / sqrt(3.0)) < 0.005 * t);
    assert_true(fabs(e.max_ab - t / c) < 0.005 * t && e.max_ab <= t / c + 1e-12);
    assert_true(fabs(e.max_ba - t) < 0.005 * t && e.max_ba <= t + 1e-12);
    assert_true(e.rms == e.rms_ba && e.hausdorff == e.max_ba);
    /* and the points' own distances, exactly */
    double pts[9] = {1, 0.5, 0, 0.5, 0.5, 0, 0.25, 0.75, 0}, d[3];
    assert_int_equal(sgi_point_distances(&b, pts, 3, d), 0);
    for (int i = 0; i < 3; i++)
        assert_true(fabs(d[i] - t * pts[3 * i] / c) < 1e-12);
}

/* The image metric: an offset along any one axis, at every sample, is
 * the RMS error; on a level of the reference, its samples are compared. */
static void image_error_each_axis(void **state)
{
    (void)state;
    for (int k = 0; k < 3; k++) {
        gim a = sphere(33, 1), b = sphere(33, 1);
        for (long i = 0; i < 33L * 33; i++)
            b.xyz[3 * i + k] += 0.25f;
        assert_true(fabs(gim_rms_error(&a, &b, 1) - 0.25) < 1e-6);
        gim_free(&b);
        b = sphere(17, 1); /* level 1 of a: the same samples */
        assert_true(gim_rms_error(&a, &b, 2) < 1e-6);
        for (long i = 0; i < 17L * 17; i++)
            b.xyz[3 * i + k] -= 0.5f;
        assert_true(fabs(gim_rms_error(&a, &b, 2) - 0.5) < 1e-6);
        gim_free(&a);
        gim_free(&b);
    }
}

/* A coarse image of the sphere against a fine one: its samples lie on the
 * sphere, its flat triangles inside it, deepest at their centroids: the map
 * is larger between samples than the samples' own distance. */
static void error_map_sees_between_samples(void **state)
{
    (void)state;
    gim fine = sphere(257, 1), coarse = sphere(17, 1);
    sgi_trimesh mf = mesh_of(&fine);
    double *err = malloc(sizeof(double) * 17 * 17);
    assert_int_equal(sgi_sample_errors(&mf, &coarse, err), 0);
    double lo = INFINITY, hi = 0;
    for (int i = 0; i < 17 * 17; i++)
        lo = fmin(lo, err[i]), hi = fmax(hi, err[i]);
    print_message("17x17 sphere against 257x257: sample errors %.3g .. %.3g\n", lo, hi);
    /* a 17 x 17 image spans about 0.2 rad per cell: sagitta ~ 0.2^2 / 8 */
    assert_true(lo > 1e-3 && hi < 0.03);
    free(err);
    sgi_trimesh_free(&mf);
    gim_free(&fine);
    gim_free(&coarse);
}

/* n points in the cube [-far, far]^3 (the first half) and [-near, near]^3
 * (the rest), from seed */
static double *random_points(int n, unsigned long long seed, double far, double near)
{
    double *p = malloc(sizeof(double) * 3 * (size_t)n);
    assert_non_null(p);
    for (int i = 0; i < 3 * n; i++) {
        seed = seed * 6364136223846793005ULL + 1442695040888963407ULL;
        double u = (double)(seed >> 11) / 9007199254740992.0;
        p[i] = (i / 3 < n / 2 ? far : near) * (2 * u - 1);
    }
    return p;
}

/* The nearest-triangle search finds what trying every triangle finds, for
 * points near and far: on the surface, inside, outside, beyond the box. */
static void nearest_is_exact(void **state)
{
    (void)state;
    gim g;
    assert_int_equal(gim_make_shape(GIM_BLOB, 17, &g), 0);
    sgi_trimesh m = mesh_of(&g);
    enum { N = 600 };
    double *pts = random_points(N, 42, 3.0, 1.4), *d = malloc(sizeof(double) * N);
    assert_int_equal(sgi_point_distances(&m, pts, N, d), 0);
    for (int i = 0; i < N; i++) {
        double best = INFINITY;
        for (int f = 0; f < m.nf; f++) {
            /* the distance to a triangle, the slow way: the triangle's
             * closest point by sampling is not exact, so compare with the
             * metric's own distance to the one triangle */
            sgi_trimesh one = {m.nv, 1, m.v, m.f + 3 * f};
            double df;
            assert_int_equal(sgi_point_distances(&one, pts + 3 * i, 1, &df), 0);
            best = fmin(best, df);
        }
        if (fabs(d[i] - best) > 1e-12)
            fail_msg("point %d: search %.9g, every triangle %.9g", i, d[i], best);
    }
    free(pts), free(d);
    sgi_trimesh_free(&m);
    gim_free(&g);
}

/* The nearest points lie on the surface, as far from their points as the
 * distance says, and the call works in place. */
static void closest_points_on_the_surface(void **state)
{
    (void)state;
    gim g;
    assert_int_equal(gim_make_shape(GIM_BLOB, 17, &g), 0);
    sgi_trimesh m = mesh_of(&g);
    enum { N = 400 };
    double *pts = random_points(N, 7, 2.5, 1.2), *q = malloc(sizeof(double) * 3 * N);
    double *d = malloc(sizeof(double) * N), *dq = malloc(sizeof(double) * N);
    assert_int_equal(sgi_point_distances(&m, pts, N, d), 0);
    assert_int_equal(sgi_closest_points(&m, pts, N, q), 0);
    assert_int_equal(sgi_point_distances(&m, q, N, dq), 0);
    for (int i = 0; i < N; i++) {
        double e[3] = {pts[3 * i] - q[3 * i], pts[3 * i + 1] - q[3 * i + 1], pts[3 * i + 2] - q[3 * i + 2]};
        double len = sqrt(e[0] * e[0] + e[1] * e[1] + e[2] * e[2]);
        if (fabs(len - d[i]) > 1e-12 || dq[i] > 1e-12)
            fail_msg("point %d: %.9g from its nearest point, distance %.9g, that point %.3g off",
                     i, len, d[i], dq[i]);
    }
    assert_int_equal(sgi_closest_points(&m, pts, N, pts), 0); /* in place */
    assert_memory_equal(pts, q, sizeof(double) * 3 * N);
    free(pts), free(q), free(d), free(dq);
    sgi_trimesh_free(&m);
    gim_free(&g);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(identical_meshes_measure_zero),
        cmocka_unit_test(concentric_spheres_measure_their_gap),
        cmocka_unit_test(plane_offset_measures_it),
        cmocka_unit_test(one_sided_distances),
        cmocka_unit_test(tilted_plane_measures_its_angle),
        cmocka_unit_test(ripples_show_in_the_normals),
        cmocka_unit_test(ready_surface_measures_the_same),
        cmocka_unit_test(distance_that_varies),
        cmocka_unit_test(image_error_each_axis),
        cmocka_unit_test(far_apart_spheres),
        cmocka_unit_test(error_map_sees_between_samples),
        cmocka_unit_test(nearest_is_exact),
        cmocka_unit_test(closest_points_on_the_surface),
    };
    return cmocka_run_group_tests_name("surface metric and error map", tests, NULL, NULL);
}
