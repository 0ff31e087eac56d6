/* test_wavelet - the 9/7 and Butterfly transforms, boundary rules and local
 * frames. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <math.h>
#include <stdlib.h>

#include <cmocka.h>

#include "gim.h"
#include "helpers.h"
#include "decoder/simd.h"
#include "decoder/wavelet97.h"
#include "sgi_grid.h"
#include "encoder/wavelet97.h"
#include "decoder/frames.h"
#include "decoder/shared/butterfly.h"
#include "decoder/shared/ivec.h"
#include "sgi_format.h"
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
        sgi_frames_to_xyz(q, (uint32_t)n, s, m, SGI_WAVELET_CDF97_FLAT);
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

/* ---- lifted Butterfly ------------------------------------------------ */

/* shape s in integer units, or (s < 0) uniform noise of 21 bits, with
 * every boundary copy equal to its twin */
static int32_t *int_image(int s, int n, uint32_t seed)
{
    int32_t *q = malloc((size_t)n * n * 3 * sizeof *q);
    gim g = {0};
    if (s >= 0)
        g = th_shape((gim_shape)s, n);
    for (int y = 0; y < n; y++)
        for (int x = 0; x < n; x++) {
            int cx = x, cy = y;
            sgi_grid_canonical(n, &cx, &cy);
            for (int k = 0; k < 3; k++) {
                size_t i = ((size_t)cy * n + cx) * 3 + k;
                uint32_t h = (uint32_t)i * 2654435761u ^ seed; /* the twin's noise */
                h = (h ^ (h >> 15)) * 2246822519u;
                h ^= h >> 13;
                q[((size_t)y * n + x) * 3 + k] =
                    s >= 0 ? (int32_t)lround(g.xyz[i] * UNITS) : (int32_t)(h >> 11) - (1 << 20);
            }
        }
    if (s >= 0)
        gim_free(&g);
    return q;
}

static void bfly_forward_all(int32_t *q, int n, int L)
{
    for (int l = L; l >= 1; l--) {
        uint32_t st = 1u << (L - l);
        sgi_bfly_forward(q, (uint32_t)n, st, (uint32_t)(n - 1) / st + 1);
    }
}

/* The integer lifting is undone exactly: analytic shapes and noise, every
 * level down to the 3 x 3 octahedron. */
static void butterfly_perfect_reconstruction(void **state)
{
    (void)state;
    int sizes[2] = {65, 129};
    for (int z = 0; z < 2; z++) {
        int n = sizes[z], L = z ? 6 : 5;
        for (int s = -1; s < GIM_NSHAPES; s++) {
            int32_t *q = int_image(s, n, 7u + (uint32_t)s), *orig = int_image(s, n, 7u + (uint32_t)s);
            bfly_forward_all(q, n, L);
            assert_memory_not_equal(q, orig, (size_t)n * n * 3 * sizeof *q);
            for (int l = 1; l <= L; l++) {
                uint32_t st = 1u << (L - l);
                sgi_bfly_inverse(q, (uint32_t)n, st, (uint32_t)(n - 1) / st + 1);
            }
            assert_memory_equal(q, orig, (size_t)n * n * 3 * sizeof *q);
            free(q);
            free(orig);
        }
    }
}

/* Each level keeps every boundary twin equal to its canonical sample, so
 * the copies need no coding and the decoded shape has no cracks. */
static void butterfly_keeps_twins(void **state)
{
    (void)state;
    int n = 129, L = 6;
    for (int s = -1; s < GIM_NSHAPES; s++) {
        int32_t *q = int_image(s, n, 99u);
        for (int l = L; l >= 1; l--) {
            uint32_t st = 1u << (L - l), m = (uint32_t)(n - 1) / st + 1;
            sgi_bfly_forward(q, (uint32_t)n, st, m);
            for (int y = 0; y < (int)m; y++)
                for (int x = 0; x < (int)m; x++) {
                    int cx = x, cy = y;
                    sgi_grid_canonical((int)m, &cx, &cy);
                    assert_memory_equal(q + sgi_grid_index((uint32_t)n, st, m, x, y),
                                        q + sgi_grid_index((uint32_t)n, st, m, cx, cy), 12);
                }
        }
        free(q);
    }
}

/* The prediction weights sum to one and the update keeps the mean: a
 * constant image has no details and every coarse level is the constant. */
static void butterfly_constant_is_coarse(void **state)
{
    (void)state;
    int n = 65, L = 5;
    int32_t *q = malloc((size_t)n * n * 3 * sizeof *q);
    for (int i = 0; i < n * n * 3; i++)
        q[i] = 1000 + i % 3;
    bfly_forward_all(q, n, L);
    for (int y = 0; y < n; y++)
        for (int x = 0; x < n; x++) {
            int coarse = !(x % (1 << L)) && !(y % (1 << L));
            for (int k = 0; k < 3; k++)
                assert_int_equal(q[(y * n + x) * 3 + k], coarse ? 1000 + k : 0);
        }
    free(q);
}

/* Butterfly frames are rotations whose normal is the surface's: on the
 * sphere, along the radius. */
static void butterfly_frames_follow_normal(void **state)
{
    (void)state;
    int n = 65;
    int32_t *q = int_image(GIM_SPHERE, n, 0);
    sgi_bfly_forward(q, (uint32_t)n, 1, (uint32_t)n);
    double worst = 1, worst_dot = 0;
    for (int y = 0; y < n; y++)
        for (int x = (y & 1) ? 0 : 1; x < n; x += (y & 1) ? 1 : 2) {
            sgi_ivec f[3];
            sgi_bfly_frame(q, (uint32_t)n, 1, (uint32_t)n, x, y, f);
            for (int i = 0; i < 3; i++)
                for (int j = 0; j < 3; j++) {
                    double d = 0;
                    for (int k = 0; k < 3; k++)
                        d += (double)f[i].v[k] * f[j].v[k] / ((double)SGI_IVEC_ONE * SGI_IVEC_ONE);
                    double e = fabs(d - (i == j));
                    worst_dot = e > worst_dot ? e : worst_dot;
                }
            /* the radius at the sample: its even neighbours' mean direction */
            const int32_t *a = q + sgi_grid_index((uint32_t)n, 1, (uint32_t)n, x - (x & 1), y - (y & 1));
            double r = sqrt((double)a[0] * a[0] + (double)a[1] * a[1] + (double)a[2] * a[2]), c = 0;
            for (int k = 0; k < 3; k++)
                c += f[2].v[k] * (a[k] / r) / SGI_IVEC_ONE;
            worst = fabs(c) < worst ? fabs(c) : worst;
        }
    print_message("butterfly frames: orthonormal within %.5f, |N . radius| >= %.4f\n", worst_dot, worst);
    assert_true(worst_dot < 2e-3);
    assert_true(worst > 0.97);
    free(q);
}

/* The AVX2 path of the 9/7 inverse gives the portable C's bits, on shapes
 * and on noise over the whole sample range (saturating), at every size and
 * level spacing (the tails of the runs and lines differ with the size), and
 * on the finest level of the largest grids, 513 and 1025. */
static void simd_matches_portable(void **state)
{
    (void)state;
    int simd = sgi_use_simd(1);
#ifdef SGI_HAVE_AVX2
    assert_int_equal(simd, __builtin_cpu_supports("avx2") != 0);
#endif
    print_message("9/7 inverse: AVX2 path %s\n", simd ? "in use, compared with the portable C" : "not available here");
    long compared = 0;
    for (int n = 5; n <= 1025; n = 2 * n - 1)
        for (int kind = 0; kind < 3; kind++) {
            int32_t *a = int_image(kind == 0 ? GIM_BLOB : -1, n, 3u + (uint32_t)n);
            if (kind == 2) /* the sample range's ends: every step saturates somewhere */
                for (int i = 0; i < n * n * 3; i++)
                    a[i] = (a[i] & 1) ? SGI_SAMPLE_MAX : SGI_SAMPLE_MIN + (a[i] & 6);
            int32_t *b = malloc((size_t)n * n * 3 * sizeof *b);
            for (int i = 0; i < n * n * 3; i++)
                b[i] = a[i];
            for (uint32_t st = n > 129 ? 1 : (uint32_t)(n - 1) / 2; st >= 1; st /= 2) {
                uint32_t m = (uint32_t)(n - 1) / st + 1;
                sgi_use_simd(1);
                sgi97_inverse_fixed(a, (uint32_t)n, st, m);
                sgi_use_simd(0);
                sgi97_inverse_fixed(b, (uint32_t)n, st, m);
                int first = -1;
                for (int i = 0; i < n * n * 3 && first < 0; i++)
                    first = a[i] != b[i] ? i : -1;
                if (first >= 0)
                    fail_msg("n %d spacing %u: value %d is %d, the portable C's %d", n, st, first,
                             a[first], b[first]);
                compared += n * n * 3;
            }
            free(a);
            free(b);
        }
    sgi_use_simd(1);
    print_message("9/7 inverse: %ld values equal\n", compared);
}

/* sgi_zero_samples counts the leading all-zero samples as a plain loop
 * does, with AVX2 and without, for the pitches it takes in blocks (3 and 6)
 * and one it does not, whichever word of whichever sample is the first
 * nonzero one, and reads nothing past its n samples (ASan). */
static void zero_samples_counted(void **state)
{
    (void)state;
    long checked = 0;
    for (uint32_t pitch = 3; pitch <= 9; pitch += 3)
        for (uint32_t n = 1; n <= 40; n++)
            for (uint32_t first = 0; first <= n; first++)
                for (uint32_t word = 0; word < pitch; word++) {
                    int32_t *p = malloc((size_t)(n - 1) * pitch * sizeof *p + 3 * sizeof *p);
                    uint32_t len = (n - 1) * pitch + 3;
                    for (uint32_t i = 0; i < len; i++) /* between the samples: not theirs */
                        p[i] = (i % pitch) < 3 ? 0 : 7;
                    if (first < n && word < 3)
                        p[first * pitch + word] = word == 1 ? INT32_MIN : 1;
                    uint32_t want = first < n && word < 3 ? first : n;
                    for (int on = 0; on <= 1; on++) {
                        sgi_use_simd(on);
                        assert_int_equal(sgi_zero_samples(p, pitch, n), want);
                        checked++;
                    }
                    free(p);
                }
    sgi_use_simd(1);
    print_message("zero samples: %ld counts as the plain loop's\n", checked);
}

/* The frames' integer square root is floor(sqrt(v)): every v below 2^20, the
 * squares and their neighbours up to 2^32 (all 2^32 inputs were checked once
 * against a digit-by-digit root when it was written). */
static void isqrt_is_floor(void **state)
{
    (void)state;
    for (uint32_t v = 0; v < (1u << 20); v++) {
        uint32_t r = sgi_isqrt32(v);
        assert_true((uint64_t)r * r <= v && (uint64_t)(r + 1) * (r + 1) > v);
    }
    for (uint64_t r = 1; r < 65536; r++) {
        uint64_t sq = r * r;
        assert_int_equal(sgi_isqrt32((uint32_t)sq), r);
        assert_int_equal(sgi_isqrt32((uint32_t)(sq - 1)), r - 1);
        if (sq + 2 * r <= 0xFFFFFFFFu)
            assert_int_equal(sgi_isqrt32((uint32_t)(sq + 2 * r)), r);
    }
    assert_int_equal(sgi_isqrt32(0xFFFFFFFFu), 65535);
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
        cmocka_unit_test(butterfly_perfect_reconstruction),
        cmocka_unit_test(butterfly_keeps_twins),
        cmocka_unit_test(butterfly_constant_is_coarse),
        cmocka_unit_test(butterfly_frames_follow_normal),
        cmocka_unit_test(simd_matches_portable),
        cmocka_unit_test(isqrt_is_floor),
        cmocka_unit_test(zero_samples_counted),
    };
    return cmocka_run_group_tests_name("wavelet", tests, NULL, NULL);
}
