/* test_wavelet - the 9/7 transforms, boundary rules and local frames. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <math.h>
#include <stdlib.h>

#include <cmocka.h>

#include "gim.h"
#include "helpers.h"
#include "decoder/wavelet97.h"
#include "sgi_grid.h"
#include "encoder/wavelet97.h"
#include "decoder/frames.h"
#include "encoder/frames.h"

#define UNITS (1 << 19)

static double *to_double(const gim *g)
{
    size_t c = (size_t)g->n * g->n * 3;
    double *d = malloc(c * sizeof *d);
    for (size_t i = 0; i < c; i++)
        d[i] = g->xyz[i] * UNITS;
    return d;
}

static void extension_rules(void **state)
{
    (void)state;
    int m = 17, e = 16;
    /* the rules of section 4.1 */
    for (int i = 1; i < m; i++) /* 0: on the boundary the rules are constraints */
        for (int j = 1; j < m; j++) {
            int x = -i, y = j;
            sgi_grid_extend(m, &x, &y);
            assert_int_equal(x, i);
            assert_int_equal(y, e - j);
            x = i, y = -j;
            sgi_grid_extend(m, &x, &y);
            assert_int_equal(x, e - i);
            assert_int_equal(y, j);
            x = e + i, y = j;
            sgi_grid_extend(m, &x, &y);
            assert_int_equal(x, e - i);
            assert_int_equal(y, e - j);
            x = i, y = e + j;
            sgi_grid_extend(m, &x, &y);
            assert_int_equal(x, e - i);
            assert_int_equal(y, e - j);
        }
    /* the octahedral map satisfies them: extension = same point of the sphere */
    gim g = th_shape(GIM_SPHERE, m);
    for (int y = 0; y < m; y++)
        for (int x = 0; x < m; x++)
            if (sgi_grid_is_copy(m, x, y)) {
                int cx = x, cy = y;
                sgi_grid_canonical(m, &cx, &cy);
                assert_false(sgi_grid_is_copy(m, cx, cy));
                for (int k = 0; k < 3; k++)
                    assert_true(g.xyz[(y * m + x) * 3 + k] == g.xyz[(cy * m + cx) * 3 + k]);
            }
    gim_free(&g);
}

static void copies_are_counted_once(void **state)
{
    (void)state;
    int m = 9, copies = 0;
    for (int y = 0; y < m; y++)
        for (int x = 0; x < m; x++)
            copies += sgi_grid_is_copy(m, x, y);
    /* right halves of top and bottom, lower halves of left and right; the
     * corner (m-1, m-1) lies in two of them */
    assert_int_equal(copies, 4 * ((m - 1) / 2) - 1);
}

static void double_round_trip(void **state)
{
    (void)state;
    int n = 65;
    gim g = th_shape(GIM_BLOB, n);
    double *d = to_double(&g), *o = to_double(&g);
    for (int l = 5; l >= 1; l--)
        sgi97_forward_level(d, n, 1 << (5 - l), (n - 1) / (1 << (5 - l)) + 1);
    for (int l = 1; l <= 5; l++)
        sgi97_inverse_level(d, n, 1 << (5 - l), (n - 1) / (1 << (5 - l)) + 1);
    for (int i = 0; i < n * n * 3; i++)
        assert_true(fabs(d[i] - o[i]) < 1e-6);
    free(d);
    free(o);
    gim_free(&g);
}

/* A symmetric kernel keeps the lattice symmetric: after the forward
 * transform every boundary copy still equals its twin. */
static void forward_keeps_twins(void **state)
{
    (void)state;
    int n = 33;
    gim g = th_shape(GIM_SUPERQUADRIC, n);
    double *d = to_double(&g);
    sgi97_forward_level(d, n, 1, n);
    for (int y = 0; y < n; y++)
        for (int x = 0; x < n; x++) {
            int cx = x, cy = y;
            sgi_grid_canonical(n, &cx, &cy);
            for (int k = 0; k < 3; k++)
                assert_true(fabs(d[(y * n + x) * 3 + k] - d[(cy * n + cx) * 3 + k]) < 1e-6);
        }
    free(d);
    gim_free(&g);
}

/* The low band has DC gain 1: the coarse level is a geometry image. */
static void low_band_is_coarse_shape(void **state)
{
    (void)state;
    int n = 65;
    gim g = th_shape(GIM_SPHERE, n);
    double *d = to_double(&g);
    sgi97_forward_level(d, n, 1, n);
    for (int y = 0; y < n; y += 2)
        for (int x = 0; x < n; x += 2) {
            const double *p = d + (y * n + x) * 3;
            double r = sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]) / UNITS;
            assert_true(fabs(r - 1) < 0.02);
        }
    free(d);
    gim_free(&g);
}

/* The decoder's fixed-point inverse, with frames, matches the encoder's
 * double forward to a few coordinate units. */
static void fixed_point_inverse(void **state)
{
    (void)state;
    int n = 129, L = 5;
    gim g = th_shape(GIM_BLOB, n);
    double *d = to_double(&g);
    for (int l = L; l >= 1; l--) {
        int s = 1 << (L - l), m = (n - 1) / s + 1;
        sgi97_forward_level(d, n, s, m);
        sgi_frames_from_xyz(d, n, s, m);
    }
    int32_t *q = malloc((size_t)n * n * 3 * sizeof *q);
    for (int i = 0; i < n * n * 3; i++)
        q[i] = (int32_t)lround(d[i]);
    for (int l = 1; l <= L; l++) {
        uint32_t s = 1u << (L - l), m = (uint32_t)(n - 1) / s + 1;
        sgi_frames_to_xyz(q, (uint32_t)n, s, m);
        sgi97_inverse_fixed(q, (uint32_t)n, s, m);
    }
    double e = 0, mx = 0;
    for (int i = 0; i < n * n * 3; i++) {
        double t = fabs(q[i] - (double)g.xyz[i] * UNITS);
        e += t * t;
        mx = t > mx ? t : mx;
    }
    print_message("fixed-point inverse: rms %.2f, max %.2f units of 2^-19\n", sqrt(e / (n * n)), mx);
    assert_true(sqrt(e / (n * n)) < 16);
    assert_true(mx < 64);
    free(q);
    free(d);
    gim_free(&g);
}

/* Frames are orthonormal: the rotation keeps every detail vector's length. */
static void frames_are_rotations(void **state)
{
    (void)state;
    int n = 65;
    gim g = th_shape(GIM_BLOB, n);
    double *d = to_double(&g);
    sgi97_forward_level(d, n, 1, n);
    double *before = malloc((size_t)n * n * sizeof *before);
    for (int i = 0; i < n * n; i++)
        before[i] = sqrt(d[3 * i] * d[3 * i] + d[3 * i + 1] * d[3 * i + 1] + d[3 * i + 2] * d[3 * i + 2]);
    sgi_frames_from_xyz(d, n, 1, n);
    int rotated = 0;
    for (int i = 0; i < n * n; i++) {
        double a = sqrt(d[3 * i] * d[3 * i] + d[3 * i + 1] * d[3 * i + 1] + d[3 * i + 2] * d[3 * i + 2]);
        assert_true(fabs(a - before[i]) <= 1e-9 * (1 + before[i]));
        rotated += ((i % n) | (i / n)) & 1;
    }
    assert_true(rotated > 0);
    free(before);
    free(d);
    gim_free(&g);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(extension_rules),
        cmocka_unit_test(copies_are_counted_once),
        cmocka_unit_test(double_round_trip),
        cmocka_unit_test(forward_keeps_twins),
        cmocka_unit_test(low_band_is_coarse_shape),
        cmocka_unit_test(fixed_point_inverse),
        cmocka_unit_test(frames_are_rotations),
    };
    return cmocka_run_group_tests_name("wavelet", tests, NULL, NULL);
}
