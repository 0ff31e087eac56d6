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

#include "closed_loop.h"
#include "helpers.h"
#include "packet_coder.h"
#include "rate.h"
#include "scan_walk.h"
#include "sgi_encoder.h"
#include "sgi_grid.h"

static const size_t budgets[] = {1500, 3000, 12000, 48000};
#define NB (sizeof budgets / sizeof *budgets)
/* what this code measures (dB on the samples), per shape and budget; a
 * result more than 0.5 dB below fails, and so does one more than 3 dB
 * above (a measurement that flatters) until the table is updated */
static const double measured[GIM_NSHAPES][NB] = {
    /* formats 2 and 3: on these samples the reconstruction point above the middle
     * costs about 0.15 dB, the layer tables 0.1 to 0.4 dB, and the search,
     * which keeps the stream of least estimated surface error, up to 1 dB
     * (all three pay on the surface metric of real meshes, BENCHMARKS.md);
     * the rate-distortion thresholding gained -0.14 to +0.66 dB here;
     * format 3's passes and known symbols -0.44 (the blob at 1.5 KB) to
     * +0.59 dB */
    {70.41, 78.17, 95.94, 113.92}, /* sphere */
    {67.32, 75.51, 93.70, 109.27}, /* ellipsoid */
    {64.91, 71.69, 90.29, 110.08}, /* blob */
    {61.62, 70.14, 88.42, 108.89}, /* superquadric */
};

/* PSNR on the samples rises with the byte budget, and every file fits its
 * budget to within 1%.  (Under AddressSanitizer, SANITIZED, the blob alone:
 * the other shapes run the same code.) */
static void rate_distortion(void **state)
{
    (void)state;
    for (int s = 0; s < GIM_NSHAPES; s++) {
        if (SANITIZED && s != GIM_BLOB)
            continue;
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

/* blob at 513, search off (fixed weight, open loop), with this wavelet and
 * thresholding, into *len bytes */
static unsigned fixed_wavelet = SGI_WAVELET_CDF97_FLAT;
static int fixed_threshold = 0;

static uint8_t *blob_fixed(const gim *g, size_t bytes, size_t *len, sgi_encode_stats *st)
{
    sgi_encode_params p;
    sgi_encode_defaults(&p);
    p.max_bytes = bytes;
    p.search = 0;
    p.wavelet = fixed_wavelet;
    p.rd_threshold = fixed_threshold;
    uint8_t *out;
    char err[256];
    assert_int_equal(sgi_encode_image(g->xyz, g->n, &p, &out, len, st, err, sizeof err), 0);
    return out;
}

/* Quality layers: a stream cut where a layer ends decodes to the same
 * samples as a file encoded at that size with the same settings, and
 * better than the cut at the layer before; a cut inside a layer lies
 * between the two.  Without thresholding: a file is thresholded at its own
 * cut, which a longer file's prefix is not (threshold_gains_files_keeps_prefixes
 * measures what that costs). */
static void prefixes_are_good_files(void **state)
{
    fixed_wavelet = state && *state ? SGI_WAVELET_BUTTERFLY : SGI_WAVELET_CDF97_FLAT;
    gim ref = th_shape(GIM_BLOB, 513);
    sgi_encode_stats st;
    size_t len;
    uint8_t *full = blob_fixed(&ref, 12000, &len, &st);
    assert_true(st.layers >= 10 && st.layer_end[st.layers - 1] == len);
    double last = 0;
    for (int j = 1; j < st.layers; j++) {
        size_t cut = st.layer_end[j];
        assert_true(cut > st.layer_end[j - 1]);
        th_decode_result r = th_decode(full, cut, SGI_LEVEL_FINEST, 0, 0);
        assert_int_equal(r.status, j + 1 < st.layers ? SGI_PARTIAL : SGI_OK);
        size_t flen;
        uint8_t *file = blob_fixed(&ref, cut, &flen, NULL);
        th_decode_result f = th_decode(file, flen, SGI_LEVEL_FINEST, 0, 0);
        double pre = gim_psnr(&ref, &r.image, 1), whole = gim_psnr(&ref, &f.image, 1);
        assert_int_equal(flen, cut);
        assert_memory_equal(r.image.xyz, f.image.xyz, sizeof(float) * 3 * 513 * 513);
        th_result_free(&r);
        th_result_free(&f);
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
        assert_true(pre > last);
        if (j + 1 < st.layers)
            assert_true(mid > pre);
        last = pre;
    }
    free(full);
    gim_free(&ref);
    fixed_wavelet = SGI_WAVELET_CDF97_FLAT;
}

/* The allocator's layers nest at any ladder: allocated for the first j + 1
 * sizes of a ladder 1.1 apart, the layers are the first layers of the
 * allocation for all 32 sizes (the blob's 1.25 ladder above is too coarse
 * to tell: an allocation from the top down, each layer the best cut inside
 * the one above, passed there and failed here).  Packets: concave curves
 * of error removed, with steps, so the greedy filling has work to do. */
static void layers_nest_at_any_ratio(void **state)
{
    (void)state;
    enum { NP = 6, LEN = 3000 };
    sgi_packet pk[NP];
    memset(pk, 0, sizeof pk);
    for (int p = 0; p < NP; p++) {
        pk[p].len = LEN - 400 * (size_t)p;
        pk[p].gain = malloc((pk[p].len + 1) * sizeof(double));
        assert_non_null(pk[p].gain);
        double g = 0;
        for (size_t t = 0; t <= pk[p].len; t++) {
            if (t % (7 + 3 * p) == 0) /* a symbol's worth arrives in steps */
                g = 1e6 / (p + 1) * (1 - exp(-(double)t / (300.0 + 150 * p)));
            pk[p].gain[t] = g;
        }
    }
    size_t sizes[SGI_MAX_LAYERS];
    double s = 300;
    for (int j = 0; j < SGI_MAX_LAYERS; j++, s *= 1.1)
        sizes[j] = (size_t)s;
    sgi_layout *all = malloc(sizeof *all), *some = malloc(sizeof *some);
    assert_non_null(all);
    assert_non_null(some);
    assert_true(sgi_rate_allocate(pk, NP, sizes, SGI_MAX_LAYERS, all, NULL) > 0);
    assert_true(all->nlayers >= 20);
    for (int j = 1; j < SGI_MAX_LAYERS - 1; j++) {
        assert_true(sgi_rate_allocate(pk, NP, sizes, j + 1, some, NULL) > 0);
        assert_true(some->nlayers <= all->nlayers);
        for (int i = 0; i < some->nlayers; i++)
            for (int p = 0; p < NP; p++)
                if (some->cut[i][p] != all->cut[i][p])
                    fail_msg("%d of %d sizes: layer %d, packet %d cut at %zu, at %zu in the whole "
                             "ladder's", j + 1, SGI_MAX_LAYERS, i, p, some->cut[i][p], all->cut[i][p]);
    }
    free(all);
    free(some);
    for (int p = 0; p < NP; p++)
        free(pk[p].gain);
}

/* The same for the Butterfly wavelets (state non-NULL) */
static void butterfly_prefixes_are_good_files(void **state)
{
    static int bfly = 1;
    *state = &bfly;
    prefixes_are_good_files(state);
}

/* The Butterfly wavelets at each budget: within 1% of it, decoded in exact
 * guarded memory, rising with the budget, at what this code measures. */
static void butterfly_rate_distortion(void **state)
{
    (void)state;
    static const size_t bb[3] = {1500, 3000, 12000};
    static const gim_shape shapes[2] = {GIM_SPHERE, GIM_SUPERQUADRIC};
    /* on these smooth shapes 1.5 to 6.2 dB over the 9/7 table above (the
     * superquadric at 1.5 KB: format 3's search keeps weight 2 there, the
     * best on the samples, where format 2 kept 4, closer on the surface) */
    static const double bmeasured[2][3] = {{74.09, 81.65, 97.43}, {67.84, 72.58, 91.21}};
    for (int s = 0; s < 2; s++) {
        gim ref = th_shape(shapes[s], 513);
        double last = 0;
        for (int b = 0; b < 3; b++) {
            size_t len;
            uint8_t *st = th_encode_shape_with(shapes[s], 513, bb[b], 0, SGI_WAVELET_BUTTERFLY, &len);
            assert_true(len <= bb[b] && len >= bb[b] - bb[b] / 100);
            th_decode_result r = th_decode(st, len, SGI_LEVEL_FINEST, 0, 0);
            assert_int_equal(r.status, SGI_OK);
            assert_true(r.guards_intact);
            sgi_info in;
            assert_int_equal(sgi_read_header(st, len, &in), SGI_OK);
            assert_int_equal(in.wavelet, SGI_WAVELET_BUTTERFLY);
            double p = gim_psnr(&ref, &r.image, 1);
            print_message("butterfly %s at %zu bytes: %.2f dB\n", gim_shape_name(shapes[s]), len, p);
            if (!(p > bmeasured[s][b] - 0.5 && p < bmeasured[s][b] + 3))
                fail_msg("butterfly %s at %zu bytes: %.2f dB, measured %.2f", gim_shape_name(shapes[s]),
                         bb[b], p, bmeasured[s][b]);
            assert_true(p > last);
            last = p;
            th_result_free(&r);
            free(st);
        }
        gim_free(&ref);
    }
}

/* The walk over one tree, answered from true magnitudes, every question
 * recorded (the encoder's and the decoder's scan are this one walk). */
enum { ORDER_MAX = 512 };
typedef struct {
    const sgi_scan *sc;
    const uint32_t *truth; /* magnitudes, by buffer index */
    sgi_question asked[ORDER_MAX];
    int n;
} order_io;

static int order_answer(void *iop, sgi_ctx *ctx, const sgi_question *q)
{
    (void)ctx;
    order_io *io = iop;
    assert_true(io->n < ORDER_MAX);
    io->asked[io->n++] = *q;
    if (q->kind == SGI_Q_SIGN)
        return 0;
    if (q->kind != SGI_Q_NODE)
        return (int)((io->truth[q->index] >> q->plane) & 1u);
    const sgi_tree *tr = &io->sc->tree[q->tree];
    uint32_t span = 1u << (2 * q->s), any = 0;
    for (uint32_t v = 0; v < tr->h; v++)
        for (uint32_t u = 0; u < tr->w; u++)
            if ((sgi_morton_part(u) | sgi_morton_part(v) << 1) - q->morton < span)
                any |= io->truth[sgi_scan_index(io->sc, tr, u, v)];
    return (any >> q->plane) != 0;
}

/* the position of a question in the walk, -1 if never asked */
static int order_of(const order_io *io, int kind, uint32_t index, int plane)
{
    for (int i = 0; i < io->n; i++)
        if (io->asked[i].kind == kind && io->asked[i].index == index &&
            io->asked[i].plane == plane)
            return i;
    return -1;
}

/* A plane's symbols come in two passes: the 2x2 groups that already hold a
 * significant coefficient (refinements and significances), then the
 * quadtree for the rest; each symbol once, and none that the others imply
 * (the last of four siblings when the other three said no). */
static void scan_passes_and_known_symbols(void **state)
{
    (void)state;
    enum { N = 33, LEVELS = 2, LEVEL = 2, PLANES = 5 };
    int32_t *buf = calloc((size_t)N * N * 3, sizeof *buf);
    uint32_t *truth = calloc((size_t)N * N * 3, sizeof *truth);
    assert_non_null(buf);
    assert_non_null(truth);
    sgi_scan sc;
    sgi_scan_cursor cur;
    sgi_scan_init(&sc, buf, N, 1, sgi_format_level_grid(5, LEVELS, LEVEL), LEVEL, PLANES, &cur);
    const sgi_tree *tr = &sc.tree[0];
    /* a (significant at plane 4) and b share a group; c is the last leaf of
     * the last group of its level-2 node, alone there; d is alone too, the
     * first leaf of its group */
    uint32_t a = sgi_scan_index(&sc, tr, 4, 4), b = sgi_scan_index(&sc, tr, 5, 4);
    uint32_t c = sgi_scan_index(&sc, tr, 11, 11), d = sgi_scan_index(&sc, tr, 12, 4);
    truth[a] = 24;
    truth[b] = truth[c] = truth[d] = 8;
    order_io io = {&sc, truth, {{0}}, 0};
    sgi_scan_start(&sc);
    for (unsigned t = 1; t < sc.ntrees; t++)
        sc.tree[t].w = sc.tree[t].h = 0; /* tree 0 alone */
    assert_int_equal(sgi_scan_walk(&sc, order_answer, &io), 1);
    for (uint32_t i = 0; i < (uint32_t)N * N * 3; i++)
        assert_int_equal((uint32_t)buf[i] & SGI_SM_MAG, truth[i]);
    int sig_b = order_of(&io, SGI_Q_SIG, b, 3), ref_a = order_of(&io, SGI_Q_REFINE, a, 3);
    int sig_d = order_of(&io, SGI_Q_SIG, d, 3), sign_c = order_of(&io, SGI_Q_SIGN, c, 3);
    for (int i = 0; i < io.n; i++)
        for (int j = 0; j < i; j++)
            assert_false(io.asked[j].kind == io.asked[i].kind && io.asked[j].index == io.asked[i].index &&
                         io.asked[j].plane == io.asked[i].plane && io.asked[j].s == io.asked[i].s &&
                         io.asked[j].morton == io.asked[i].morton);
    assert_true(order_of(&io, SGI_Q_SIG, a, 4) >= 0);
    assert_true(ref_a >= 0 && sig_b > ref_a); /* pass 0, in Morton order */
    assert_true(sig_b < sig_d && sig_b < sign_c); /* then pass 1 */
    for (int plane = 0; plane < PLANES; plane++)
        assert_int_equal(order_of(&io, SGI_Q_SIG, c, plane), -1);
    uint32_t group_c = sgi_morton_part(10) | sgi_morton_part(10) << 1;
    for (int i = 0; i < io.n; i++) /* c's group is flagged without a symbol */
        assert_false(io.asked[i].kind == SGI_Q_NODE && io.asked[i].s == 1 &&
                     io.asked[i].morton == group_c && io.asked[i].plane == 3);
    free(buf);
    free(truth);
}

/* PSNR of the first len bytes of st on ref's surface, as the encoder
 * estimates it (sgi_surface_error: each decoded sample's offset along the
 * surface's normal), the error the thresholding weighs. */
static double surface_psnr(const gim *ref, const uint8_t *st, size_t len)
{
    sgi_info info;
    assert_int_equal(sgi_read_header(st, len, &info), SGI_OK);
    float off[3], scale;
    memcpy(off, info.offset_bits, sizeof off);
    memcpy(&scale, &info.scale_bits, sizeof scale);
    size_t cells = (size_t)ref->n * ref->n * 3;
    double *orig = malloc(cells * sizeof *orig), lo[3] = {1e30, 1e30, 1e30}, hi[3] = {-1e30, -1e30, -1e30};
    assert_non_null(orig);
    for (size_t i = 0; i < cells; i++) {
        orig[i] = (ref->xyz[i] - off[i % 3]) / scale;
        lo[i % 3] = fmin(lo[i % 3], orig[i]);
        hi[i % 3] = fmax(hi[i % 3], orig[i]);
    }
    double e = sgi_surface_error(orig, st, len, ref->n);
    free(orig);
    return 20 * log10(sqrt((hi[0] - lo[0]) * (hi[0] - lo[0]) + (hi[1] - lo[1]) * (hi[1] - lo[1]) +
                           (hi[2] - lo[2]) * (hi[2] - lo[2])) / e);
}

/* Thresholding gains on the files and costs their prefixes nothing: at each
 * layer end of a 12 KB stream, a file of that size gains on average and
 * loses nowhere by more than 0.1 dB on the surface, and the thresholded
 * stream's prefix decodes as well as the plain stream's (the coefficients
 * it codes as zero are below every earlier layer's cut).  So a prefix now
 * trails a file of its size by what the file gains.  (On the samples,
 * where the tangential errors the thresholding does not weigh count in
 * full, a file loses up to 0.2 dB at some sizes.) */
static void threshold_gains_files_keeps_prefixes(void **state)
{
    (void)state;
    gim ref = th_shape(GIM_BLOB, 513);
    sgi_encode_stats st;
    size_t len, plen;
    fixed_threshold = 1;
    uint8_t *full = blob_fixed(&ref, 12000, &len, &st);
    fixed_threshold = 0;
    sgi_encode_stats pst;
    uint8_t *plain = blob_fixed(&ref, 12000, &plen, &pst);
    double sum = 0;
    for (int j = 0; j < st.layers; j++) {
        size_t cut = st.layer_end[j];
        double pre[2], file[2];
        /* where the plain stream has a layer end at the same byte, its cut
         * there is the plain file of that size (prefixes_are_good_files) */
        int at_plain_end = 0;
        for (int i = 0; i < pst.layers; i++)
            at_plain_end |= pst.layer_end[i] == cut;
        for (int t = 0; t < 2; t++) {
            pre[t] = surface_psnr(&ref, t ? full : plain, cut);
            if (!t && at_plain_end) {
                file[t] = pre[t];
                continue;
            }
            size_t flen;
            fixed_threshold = t;
            uint8_t *f = blob_fixed(&ref, cut, &flen, NULL);
            file[t] = surface_psnr(&ref, f, flen);
            free(f);
        }
        print_message("%5zu bytes: file %.2f dB thresholded, %.2f plain; prefix %.2f, %.2f\n", cut,
                      file[1], file[0], pre[1], pre[0]);
        assert_true(file[1] > file[0] - 0.1);
        assert_true(pre[1] > pre[0] - 0.05);
        sum += file[1] - file[0];
    }
    /* +0.10 dB here in format 3, whose passes code the lone coefficients
     * last: a cut drops many of them itself */
    print_message("files gain %+.2f dB on average\n", sum / st.layers);
    assert_true(sum / st.layers > 0.05);
    fixed_threshold = 0;
    free(full);
    free(plain);
    gim_free(&ref);
}

/* Thresholding at plane P codes a lone coefficient newly significant at P
 * as zero when its bits remove too little, and keeps one whose quadtree
 * nodes other coefficients turn on anyway; at a slope of 0, or a plane
 * where nothing becomes significant, the packet is the one coded without. */
static void threshold_codes_lone_coefficients_as_zero(void **state)
{
    (void)state;
    enum { N = 33, P = 4 };
    double *coef = calloc((size_t)N * N * 3, sizeof *coef);
    assert_non_null(coef);
    sgi_coef_image ci = {coef, N, 5, 3, 768, 0, 10, SGI_WAVELET_CDF97_FLAT};
    /* finest level, HL band (odd x, even y), normal component (2) */
    double step = sgi_tree_step(&ci, 3, SGI_BAND_HL, 1), x = 1.1 * (1 << P);
    const int at[5][2] = {{7, 8}, {21, 20}, {23, 20}, {21, 22}, {23, 22}}; /* lone, group */
    for (int i = 0; i < 5; i++)
        coef[((size_t)at[i][1] * N + at[i][0]) * 3 + 2] = x * step;
    /* in units of 4^P: the lone one removes 0.93 and costs 2 + 3 bits a node
     * (3 nodes), each of the group 0.93 for 2 bits; at 0.2 a bit only the
     * lone one is not worth its bits */
    double removed = x * x - (x - (1 << P) * (1 + 10 / 16.0)) * (x - (1 << P) * (1 + 10 / 16.0));
    sgi_threshold none = {{-1, -1, -1, P}, 0}, flat = {{-1, -1, -1, P}, 0.2 * (1 << 2 * P)};
    sgi_threshold above = {{-1, -1, -1, P + 1}, 1e9};
    sgi_packet plain, zero_slope, cut, high;
    assert_int_equal(sgi_code_packet(&ci, 3, 100000, NULL, &plain), 0);
    assert_int_equal(sgi_code_packet(&ci, 3, 100000, &none, &zero_slope), 0);
    assert_int_equal(sgi_code_packet(&ci, 3, 100000, &flat, &cut), 0);
    assert_int_equal(sgi_code_packet(&ci, 3, 100000, &above, &high), 0);
    assert_true(plain.len == zero_slope.len && !memcmp(plain.bytes, zero_slope.bytes, plain.len));
    assert_true(plain.len == high.len && !memcmp(plain.bytes, high.bytes, plain.len));
    assert_true(cut.len < plain.len && cut.symbols < plain.symbols);
    /* what the whole packet removes: all but the lone coefficient's share */
    double left = x - (16 + 1 + 10 / 16.0);  /* x = 17.6 decodes to 17 10/16 */
    double lone = x * x - left * left;
    assert_true(fabs(plain.gain[plain.len] - cut.gain[cut.len] - lone) < 1e-9);
    assert_true(removed < 0.2 * (1 << 2 * P) * (2 + 3 * 3) && removed > 0.2 * (1 << 2 * P) * 2);
    sgi_packet_free(&plain);
    sgi_packet_free(&zero_slope);
    sgi_packet_free(&cut);
    sgi_packet_free(&high);
    free(coef);
}

/* The encoder's estimate of the surface error, on a sphere where the true
 * one is known (each decoded point's distance to the sphere is | |p| - R |):
 * within 0.3 dB, at a low and a high rate. */
static void surface_estimate(void **state)
{
    (void)state;
    gim g = th_shape(GIM_SPHERE, 129);
    double r0 = 0;
    for (int i = 0; i < g.n * g.n; i++)
        r0 += sqrt((double)g.xyz[3 * i] * g.xyz[3 * i] + (double)g.xyz[3 * i + 1] * g.xyz[3 * i + 1] +
                   (double)g.xyz[3 * i + 2] * g.xyz[3 * i + 2]);
    r0 /= (double)g.n * g.n;
    size_t bytes[2] = {600, 4000};
    for (int b = 0; b < 2; b++) {
        sgi_encode_params p;
        sgi_encode_defaults(&p);
        p.max_bytes = bytes[b];
        uint8_t *out;
        size_t len;
        char err[256];
        sgi_encode_stats st;
        assert_int_equal(sgi_encode_image(g.xyz, g.n, &p, &out, &len, &st, err, sizeof err), 0);
        th_decode_result r = th_decode(out, len, SGI_LEVEL_FINEST, 0, 0);
        double sum = 0, lo[3] = {1e30, 1e30, 1e30}, hi[3] = {-1e30, -1e30, -1e30};
        long count = 0;
        for (int y = 0; y < g.n; y++)
            for (int x = 0; x < g.n; x++) {
                const float *q = r.image.xyz + 3 * (y * g.n + x), *o = g.xyz + 3 * (y * g.n + x);
                for (int c = 0; c < 3; c++) {
                    lo[c] = o[c] < lo[c] ? o[c] : lo[c];
                    hi[c] = o[c] > hi[c] ? o[c] : hi[c];
                }
                if (sgi_grid_is_copy(g.n, x, y))
                    continue;
                double d = sqrt((double)q[0] * q[0] + (double)q[1] * q[1] + (double)q[2] * q[2]) - r0;
                sum += d * d;
                count++;
            }
        double diag = sqrt((hi[0] - lo[0]) * (hi[0] - lo[0]) + (hi[1] - lo[1]) * (hi[1] - lo[1]) +
                           (hi[2] - lo[2]) * (hi[2] - lo[2]));
        double truth = 20 * log10(diag / sqrt(sum / (double)count));
        print_message("sphere 129 at %zu bytes: estimated %.2f dB, radial error %.2f dB\n",
                      bytes[b], st.estimated_psnr, truth);
        assert_true(fabs(st.estimated_psnr - truth) < 0.3); /* 3.5 % in RMS */
        th_result_free(&r);
        free(out);
    }
    gim_free(&g);
}

/* the sphere at 33, three levels, into *len bytes, searching or not */
static uint8_t *sphere_at(size_t bytes, int search, size_t *len, sgi_encode_stats *st)
{
    gim g = th_shape(GIM_SPHERE, 33);
    sgi_encode_params p;
    sgi_encode_defaults(&p);
    p.max_bytes = bytes;
    p.levels = 3;
    p.search = search;
    uint8_t *out;
    char err[256];
    assert_int_equal(sgi_encode_image(g.xyz, g.n, &p, &out, len, st, err, sizeof err), 0);
    gim_free(&g);
    return out;
}

/* A budget larger than the whole stream gives the whole stream. */
static void small_shape_fits_whole(void **state)
{
    (void)state;
    size_t len, len2, len3, len4;
    sgi_encode_stats whole, cut;
    /* one candidate: a budget of exactly the stream's own size, or twice
     * it, gives the same bytes, and one byte less gives less */
    uint8_t *st = sphere_at(1u << 22, 0, &len, NULL);
    uint8_t *again = sphere_at(len, 0, &len2, NULL);
    uint8_t *twice = sphere_at(2 * len, 0, &len3, NULL);
    uint8_t *less = sphere_at(len - 1, 0, &len4, NULL);
    assert_int_equal(len2, len);
    assert_int_equal(len3, len);
    assert_memory_equal(again, st, len);
    assert_memory_equal(twice, st, len);
    assert_true(len4 < len);
    free(st), free(again), free(twice), free(less);
    /* searching: twice the size gives the same bytes; at the size itself a
     * longer candidate cut to it may be kept instead (this near the
     * quantiser's floor, where the estimates of whole and cut streams
     * cross), but never one estimated worse than the stream that fits */
    st = sphere_at(1u << 22, 1, &len, &whole);
    twice = sphere_at(2 * len, 1, &len3, NULL);
    again = sphere_at(len, 1, &len2, &cut);
    assert_int_equal(len3, len);
    assert_memory_equal(twice, st, len);
    assert_true(len2 <= len);
    assert_true(cut.estimated_psnr >= whole.estimated_psnr);
    free(again), free(twice);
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

/* Budgets at and either side of every size where the stream's layout
 * changes (the payload length's LEB128 bytes at 128 and 16,384, the
 * ladder's layers at 800, 1,000, 1,250 ...) and at the largest the tool
 * takes: each file is at most its budget and within 1 % of it unless it
 * is the whole stream, holds a layer per ladder size under its budget,
 * decodes whole, and is no worse than the file of a smaller budget. */
static void budgets_across_boundaries(void **state)
{
    (void)state;
    gim g = th_shape(GIM_BLOB, 129);
    sgi_encode_params p;
    sgi_encode_defaults(&p);
    p.search = 0;
    uint8_t *whole;
    size_t whole_len;
    char err[512];
    p.max_bytes = (size_t)1 << 30;
    assert_int_equal(sgi_encode_image(g.xyz, g.n, &p, &whole, &whole_len, NULL, err, sizeof err), 0);
    print_message("the whole stream: %zu bytes\n", whole_len);
    assert_true(whole_len > 16385);
    static const size_t cuts[] = {127, 128, 129, 799, 800, 801, 999, 1000, 1001, 1249, 1250, 1251,
                                     16383, 16384, 16385};
    double last = 0;
    for (size_t i = 0; i <= sizeof cuts / sizeof cuts[0]; i++) {
        size_t b = i < sizeof cuts / sizeof cuts[0] ? cuts[i] : whole_len + 1, len;
        uint8_t *s;
        p.max_bytes = b;
        if (sgi_encode_image(g.xyz, g.n, &p, &s, &len, NULL, err, sizeof err) != 0)
            fail_msg("budget %zu: %s", b, err);
        if (len > b || (len < b - b / 100 && len != whole_len))
            fail_msg("budget %zu: %zu bytes", b, len);
        sgi_info info;
        assert_int_equal(sgi_read_header(s, len, &info), SGI_OK);
        assert_int_equal(info.header_bytes + info.payload_bytes, len);
        unsigned ladder = 1;
        for (double l = SGI_RATE_FIRST_LAYER; l < (double)b; l *= SGI_RATE_LAYER_RATIO)
            ladder++;
        /* (a last ladder size too close to the budget for a layer table
         * of its own merges into the budget's layer) */
        if ((unsigned)info.layers != ladder && (unsigned)info.layers + 1 != ladder)
            fail_msg("budget %zu: %u layers, the ladder has %u", b, info.layers, ladder);
        th_decode_result r = th_decode(s, len, SGI_LEVEL_FINEST, 0, 0);
        assert_int_equal(r.status, SGI_OK);
        double q = gim_psnr(&g, &r.image, 1);
        if (q < last - 0.01)
            fail_msg("budget %zu: %.2f dB, under the smaller budget's %.2f", b, q, last);
        last = q;
        th_result_free(&r);
        if (b > whole_len)
            assert_memory_equal(s, whole, len);
        free(s);
    }
    free(whole);
    gim_free(&g);
}

/* The normal weight and the level count are honoured and recorded. */
/* --wavelet auto codes with both and keeps the stream of the better
 * estimate: the same estimate as the better single-wavelet encode, its
 * wavelet in the header; an unknown wavelet is refused. */
static void auto_keeps_the_better_wavelet(void **state)
{
    (void)state;
    gim g = th_shape(GIM_SUPERQUADRIC, 129);
    double est[3] = {0, 0, 0};
    int kept = 0;
    for (unsigned w = 0; w <= 2; w++) {
        sgi_encode_params p;
        sgi_encode_defaults(&p);
        p.max_bytes = 1500;
        p.wavelet = w;
        uint8_t *out;
        size_t len;
        sgi_encode_stats st;
        char err[256];
        assert_int_equal(sgi_encode_image(g.xyz, g.n, &p, &out, &len, &st, err, sizeof err), 0);
        sgi_info info;
        assert_int_equal(sgi_read_header(out, len, &info), SGI_OK);
        assert_int_equal(info.wavelet, st.wavelet);
        assert_int_equal(st.wavelet, w ? (int)w : st.wavelet);
        est[w] = st.estimated_psnr;
        if (!w)
            kept = st.wavelet;
        free(out);
    }
    print_message("estimated: 9/7 %.2f dB, Butterfly %.2f dB, auto %.2f dB (kept wavelet %d)\n", est[1],
                  est[2], est[0], kept);
    assert_true(est[1] > 0 && est[2] > 0 && est[1] != est[2]);
    assert_true(fabs(est[0] - (est[1] > est[2] ? est[1] : est[2])) < 1e-9);
    assert_int_equal(kept, est[1] > est[2] ? SGI_WAVELET_CDF97_FLAT : SGI_WAVELET_BUTTERFLY);
    sgi_encode_params p;
    sgi_encode_defaults(&p);
    p.wavelet = 3;
    uint8_t *out = NULL;
    size_t len;
    char err[256];
    assert_int_equal(sgi_encode_image(g.xyz, g.n, &p, &out, &len, NULL, err, sizeof err), -1);
    assert_non_null(strstr(err, "wavelet 3"));
    gim_free(&g);
}

static void parameters_recorded(void **state)
{
    (void)state;
    gim g = th_shape(GIM_BLOB, 129);
    sgi_encode_params p;
    sgi_encode_defaults(&p);
    p.max_bytes = 4000;
    p.levels = 3;
    p.normal_weight = 1.5;
    p.search = 0; /* which would keep 1, 1.5 or 2 */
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

/* search 2 codes the weight as given, open and closed loop: at the weight
 * the full search kept it finds the same stream (the winner is among its
 * candidates), and it never moves the weight */
static void search_at_one_weight(void **state)
{
    (void)state;
    gim g = th_shape(GIM_BLOB, 129);
    sgi_encode_params p;
    sgi_encode_defaults(&p);
    p.max_bytes = 3000;
    uint8_t *full, *one;
    size_t lf, lo;
    sgi_encode_stats sf, so;
    char err[256];
    assert_int_equal(sgi_encode_image(g.xyz, g.n, &p, &full, &lf, &sf, err, sizeof err), 0);
    p.search = 2;
    p.normal_weight = sf.normal_weight;
    assert_int_equal(sgi_encode_image(g.xyz, g.n, &p, &one, &lo, &so, err, sizeof err), 0);
    assert_true(so.normal_weight == sf.normal_weight);
    assert_int_equal(so.closed_loop, sf.closed_loop);
    assert_int_equal(lo, lf);
    assert_memory_equal(one, full, lf);
    free(one);
    /* at another weight it keeps that weight */
    p.normal_weight = sf.normal_weight * 2 / 3;
    assert_int_equal(sgi_encode_image(g.xyz, g.n, &p, &one, &lo, &so, err, sizeof err), 0);
    assert_int_equal((int)lround(so.normal_weight * 256), (int)lround(p.normal_weight * 256));
    assert_true(so.estimated_psnr > 0);
    free(one);
    free(full);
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

/* The first budget from `from` by `step` (down to 20 or up to 400) whose
 * encode is refused with `why` in its message; 0 if none. */
static size_t refused_at(const gim *g, sgi_encode_params *p, size_t from, int step, const char *why)
{
    uint8_t *out = NULL;
    size_t len;
    char err[256];
    for (size_t b = from; b > 20 && b <= 400; b = (size_t)((long)b + step)) {
        p->max_bytes = b;
        int rc = sgi_encode_image(g->xyz, g->n, p, &out, &len, NULL, err, sizeof err);
        free(out);
        out = NULL;
        if (rc < 0 && strstr(err, why))
            return b;
    }
    return 0;
}

/* A thin plate (the blob flattened to a fiftieth along z) at a budget
 * that decodes it flat: refused as a flat patch by default, taken from a
 * part of several (min_axes 1), and still refused where it decodes to a
 * point, with the budget that keeps one axis. */
static void flat_decode_refused_unless_a_part(void **state)
{
    (void)state;
    gim g = th_shape(GIM_BLOB, 65);
    for (int i = 0; i < 65 * 65; i++)
        g.xyz[3 * i + 2] *= 0.02f;
    sgi_encode_params p;
    sgi_encode_defaults(&p);
    p.search = 0;
    uint8_t *out = NULL;
    size_t len;
    char err[256];
    size_t flat = refused_at(&g, &p, 40, 4, "a flat patch");
    print_message("the plate decodes flat at %zu bytes\n", flat);
    assert_true(flat > 0);
    p.max_bytes = flat;
    p.min_axes = 1;
    assert_int_equal(sgi_encode_image(g.xyz, 65, &p, &out, &len, NULL, err, sizeof err), 0);
    assert_true(len <= flat);
    free(out);
    out = NULL;
    /* below the flat budget, one that decodes it to a point: still refused */
    p.min_axes = 3;
    size_t point = refused_at(&g, &p, flat, -1, "a point");
    print_message("and to a point at %zu bytes\n", point);
    assert_true(point > 0);
    p.max_bytes = point;
    p.min_axes = 1;
    assert_int_equal(sgi_encode_image(g.xyz, 65, &p, &out, &len, NULL, err, sizeof err), -1);
    assert_non_null(strstr(err, "along one axis"));
    gim_free(&g);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(rate_distortion),
        cmocka_unit_test(prefixes_are_good_files),
        cmocka_unit_test(butterfly_prefixes_are_good_files),
        cmocka_unit_test(layers_nest_at_any_ratio),
        cmocka_unit_test(butterfly_rate_distortion),
        cmocka_unit_test(threshold_gains_files_keeps_prefixes),
        cmocka_unit_test(threshold_codes_lone_coefficients_as_zero),
        cmocka_unit_test(surface_estimate),
        cmocka_unit_test(scan_passes_and_known_symbols),
        cmocka_unit_test(small_shape_fits_whole),
        cmocka_unit_test(budgets_across_boundaries),
        cmocka_unit_test(parameters_recorded),
        cmocka_unit_test(search_at_one_weight),
        cmocka_unit_test(auto_keeps_the_better_wavelet),
        cmocka_unit_test(bad_images_refused),
        cmocka_unit_test(flat_decode_refused_unless_a_part),
    };
    return cmocka_run_group_tests_name("codec", tests, NULL, NULL);
}
