/* test_codec - encoder and decoder together on analytic shapes at 513. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "helpers.h"
#include "sgi_encoder.h"

static const size_t budgets[] = {1500, 3000, 12000, 48000};
#define NB (sizeof budgets / sizeof *budgets)
/* what this code measures (dB on the samples), per shape and budget; a
 * result more than 0.5 dB below fails, and so does one more than 3 dB
 * above (a measurement that flatters) until the table is updated */
static const double measured[GIM_NSHAPES][NB] = {
    /* format 2: on these samples the reconstruction point above the middle
     * costs about 0.15 dB and the layer tables 0.1 to 0.4 dB (both pay on
     * the surface metric of real meshes, BENCHMARKS.md) */
    {70.56, 77.72, 95.69, 113.73}, /* sphere */
    {67.45, 75.42, 93.71, 109.04}, /* ellipsoid */
    {64.64, 71.81, 90.33, 109.91}, /* blob */
    {61.87, 70.38, 88.46, 108.51}, /* superquadric */
};

/* PSNR on the samples rises with the byte budget, and every file fits its
 * budget to within 1%. */
static void rate_distortion(void **state)
{
    (void)state;
    for (int s = 0; s < GIM_NSHAPES; s++) {
        gim ref = th_shape((gim_shape)s, 513);
        double last = 0;
        char line[256];
        int at = snprintf(line, sizeof line, "%-12s", gim_shape_name((gim_shape)s));
        for (size_t b = 0; b < NB; b++) {
            size_t len;
            uint8_t *st = th_encode_shape((gim_shape)s, 513, budgets[b], 0, &len);
            assert_true(len <= budgets[b]);
            assert_true(len >= budgets[b] - budgets[b] / 100);
            th_decode_result r = th_decode(st, len, SGI_LEVEL_FINEST, 0, 0);
            assert_int_equal(r.status, SGI_OK);
            assert_true(r.guards_intact);
            double p = gim_psnr(&ref, &r.image, 1);
            at += snprintf(line + at, sizeof line - (size_t)at, " %6zu B %6.2f dB", len, p);
            if (!(p > measured[s][b] - 0.5 && p < measured[s][b] + 3))
                fail_msg("%s at %zu bytes: %.2f dB, measured %.2f", gim_shape_name((gim_shape)s), budgets[b], p,
                         measured[s][b]);
            assert_true(p > last);
            last = p;
            th_result_free(&r);
            free(st);
        }
        print_message("%s\n", line);
        gim_free(&ref);
    }
}

/* Quality layers: a stream cut where a layer ends decodes about as well as
 * a file encoded at that size, and better than the cut at the layer before;
 * a cut inside a layer lies between the two. */
static void prefixes_are_good_files(void **state)
{
    (void)state;
    gim ref = th_shape(GIM_BLOB, 513);
    sgi_encode_params p;
    sgi_encode_defaults(&p);
    p.max_bytes = 12000;
    sgi_encode_stats st;
    uint8_t *full;
    size_t len;
    char err[256];
    assert_int_equal(sgi_encode_image(ref.xyz, ref.n, &p, &full, &len, &st, err, sizeof err), 0);
    assert_true(st.layers >= 10 && st.layer_end[st.layers - 1] == len);
    double last = 0;
    for (int j = 1; j < st.layers; j++) {
        size_t cut = st.layer_end[j];
        assert_true(cut > st.layer_end[j - 1]);
        th_decode_result r = th_decode(full, cut, SGI_LEVEL_FINEST, 0, 0);
        assert_int_equal(r.status, j + 1 < st.layers ? SGI_PARTIAL : SGI_OK);
        double pre = gim_psnr(&ref, &r.image, 1);
        th_result_free(&r);
        size_t flen;
        uint8_t *file = th_encode_shape(GIM_BLOB, 513, cut, 0, &flen);
        r = th_decode(file, flen, SGI_LEVEL_FINEST, 0, 0);
        double whole = gim_psnr(&ref, &r.image, 1);
        th_result_free(&r);
        free(file);
        /* halfway into the next layer */
        double mid = 0;
        if (j + 1 < st.layers) {
            r = th_decode(full, (cut + st.layer_end[j + 1]) / 2, SGI_LEVEL_FINEST, 0, 0);
            mid = gim_psnr(&ref, &r.image, 1);
            th_result_free(&r);
        }
        print_message("cut at %5zu bytes: %.2f dB, a file of that size %.2f dB; halfway to the "
                      "next layer %.2f dB\n", cut, pre, whole, mid);
        assert_true(pre > whole - 0.5);
        assert_true(pre > last);
        if (j + 1 < st.layers)
            assert_true(mid > pre && mid > last);
        last = pre;
    }
    free(full);
    gim_free(&ref);
}

/* A budget larger than the whole stream gives the whole stream. */
static void small_shape_fits_whole(void **state)
{
    (void)state;
    size_t len;
    uint8_t *st = th_encode_shape(GIM_SPHERE, 33, 1u << 22, 3, &len);
    /* the stream's own size: a budget of exactly that, or twice it, gives
     * the same bytes, and one byte less gives less */
    size_t len2, len3, len4;
    uint8_t *again = th_encode_shape(GIM_SPHERE, 33, len, 3, &len2);
    uint8_t *twice = th_encode_shape(GIM_SPHERE, 33, 2 * len, 3, &len3);
    uint8_t *less = th_encode_shape(GIM_SPHERE, 33, len - 1, 3, &len4);
    assert_int_equal(len2, len);
    assert_int_equal(len3, len);
    assert_memory_equal(again, st, len);
    assert_memory_equal(twice, st, len);
    assert_true(len4 < len);
    free(again), free(twice), free(less);
    sgi_info info;
    assert_int_equal(sgi_read_header(st, len, &info), SGI_OK);
    assert_int_equal(info.header_bytes + info.payload_bytes, len);
    th_decode_result r = th_decode(st, len, SGI_LEVEL_FINEST, 0, 0);
    gim ref = th_shape(GIM_SPHERE, 33);
    assert_true(gim_psnr(&ref, &r.image, 1) > 100);
    th_result_free(&r);
    gim_free(&ref);
    free(st);
}

/* The normal weight and the level count are honoured and recorded. */
static void parameters_recorded(void **state)
{
    (void)state;
    gim g = th_shape(GIM_BLOB, 129);
    sgi_encode_params p;
    sgi_encode_defaults(&p);
    p.max_bytes = 4000;
    p.levels = 3;
    p.normal_weight = 1.5;
    uint8_t *out;
    size_t len;
    char err[256];
    assert_int_equal(sgi_encode_image(g.xyz, g.n, &p, &out, &len, NULL, err, sizeof err), 0);
    sgi_info info;
    assert_int_equal(sgi_read_header(out, len, &info), SGI_OK);
    assert_int_equal(info.levels, 3);
    assert_int_equal(info.normal_weight_q8, 384);
    assert_int_equal(info.grid_log2, 7);
    free(out);
    gim_free(&g);
}

static void bad_images_refused(void **state)
{
    (void)state;
    sgi_encode_params p;
    sgi_encode_defaults(&p);
    uint8_t *out = NULL;
    size_t len;
    char err[256];
    gim g = th_shape(GIM_BLOB, 65);
    /* not 2^k+1 */
    assert_int_equal(sgi_encode_image(g.xyz, 64, &p, &out, &len, NULL, err, sizeof err), -1);
    assert_non_null(strstr(err, "2^k+1"));
    /* too many levels for the grid */
    p.levels = 6;
    assert_int_equal(sgi_encode_image(g.xyz, 65, &p, &out, &len, NULL, err, sizeof err), -1);
    assert_non_null(strstr(err, "levels"));
    p.levels = 5;
    /* budget below the header */
    p.max_bytes = 20;
    assert_int_equal(sgi_encode_image(g.xyz, 65, &p, &out, &len, NULL, err, sizeof err), -1);
    assert_non_null(strstr(err, "header"));
    p.max_bytes = 3000;
    /* a boundary sample that differs from its twin */
    g.xyz[(0 * 65 + 60) * 3] += 0.5f;
    assert_int_equal(sgi_encode_image(g.xyz, 65, &p, &out, &len, NULL, err, sizeof err), -1);
    assert_non_null(strstr(err, "twin"));
    g.xyz[(0 * 65 + 60) * 3] -= 0.5f;
    /* not finite */
    g.xyz[100] = NAN;
    assert_int_equal(sgi_encode_image(g.xyz, 65, &p, &out, &len, NULL, err, sizeof err), -1);
    assert_non_null(strstr(err, "finite"));
    assert_null(out);
    gim_free(&g);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(rate_distortion),
        cmocka_unit_test(prefixes_are_good_files),
        cmocka_unit_test(small_shape_fits_whole),
        cmocka_unit_test(parameters_recorded),
        cmocka_unit_test(bad_images_refused),
    };
    return cmocka_run_group_tests_name("codec", tests, NULL, NULL);
}
