/* encode.c - the coding pipeline from a geometry image to a stream. */
#include "sgi_encoder.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "timer.h"

#include "bitstream.h"
#include "frames.h"
#include "packet_coder.h"
#include "rate.h"
#include "sgi_grid.h"
#include "wavelet97.h"
#include "butterfly.h"
#include "closed_loop.h"

void sgi_encode_defaults(sgi_encode_params *p)
{
    p->max_bytes = 12000;
    p->levels = 0;
    p->normal_weight = 3.0;
    p->layers = 0;
    p->search = 1;
    p->wavelet = SGI_WAVELET_CDF97_FLAT;
    p->rd_threshold = 1;
    p->min_axes = 3;
}

/* reconstruction point in an interval, 1/16ths: above the middle measured
 * better on the surface metric (+0.1 to +0.3 dB, BENCHMARKS.md) */
#define RECON_Q4 10

static int fail(char *err, size_t len, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    if (err && len)
        vsnprintf(err, len, fmt, ap);
    va_end(ap);
    return -1;
}

static int grid_log2_of(int n)
{
    for (int k = SGI_MIN_GRID_LOG2; k <= SGI_MAX_GRID_LOG2; k++)
        if (n == (1 << k) + 1)
            return k;
    return -1;
}

static int check_finite(const float *xyz, int n, char *err, size_t errlen)
{
    for (long i = 0; i < (long)n * n * 3; i++)
        if (!isfinite(xyz[i]))
            return fail(err, errlen, "sample (%ld, %ld) is not finite", (i / 3) % n, (i / 3) / n);
    return 0;
}

/* Every boundary twin equal to its canonical sample. */
static int check_twins(const float *xyz, int n, double diag, char *err, size_t errlen)
{
    for (int y = 0; y < n; y++)
        for (int x = 0; x < n; x++) {
            if (!sgi_grid_is_copy(n, x, y))
                continue;
            int cx = x, cy = y;
            sgi_grid_canonical(n, &cx, &cy);
            const float *a = xyz + ((long)y * n + x) * 3, *b = xyz + ((long)cy * n + cx) * 3;
            for (int k = 0; k < 3; k++)
                if (fabs((double)a[k] - b[k]) > 1e-5 * diag)
                    return fail(err, errlen,
                                "not a spherical geometry image: boundary sample (%d, %d) differs "
                                "from its twin (%d, %d)",
                                x, y, cx, cy);
        }
    return 0;
}

/* bounding box -> float32 offset (centre) and scale (half extent / 2^20) */
static double frame_coords(const float *xyz, int n, float offset[3], float *scale)
{
    double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
    for (long i = 0; i < (long)n * n; i++)
        for (int k = 0; k < 3; k++) {
            if (xyz[i * 3 + k] < lo[k])
                lo[k] = xyz[i * 3 + k];
            if (xyz[i * 3 + k] > hi[k])
                hi[k] = xyz[i * 3 + k];
        }
    double half = 0, d2 = 0;
    for (int k = 0; k < 3; k++) {
        offset[k] = (float)(0.5 * (lo[k] + hi[k]));
        if (0.5 * (hi[k] - lo[k]) > half)
            half = 0.5 * (hi[k] - lo[k]);
        d2 += (hi[k] - lo[k]) * (hi[k] - lo[k]);
    }
    /* a little headroom: float rounding of the offset must not push a
     * sample past 2^20 units */
    *scale = half > 0 ? (float)(half * 1.001 / (1 << SGI_COORD_BITS)) : 1.0f;
    return sqrt(d2);
}

/* The Butterfly's forward transform is the decoder's integer lifting, on
 * the image rounded to coordinate units with every boundary copy equal to
 * its twin (then the levels keep the twins equal). */
static int analyse_bfly(double *img, int n, int levels, int frames)
{
    size_t cells = (size_t)n * n * 3;
    int32_t *iw = malloc(cells * sizeof *iw);
    if (!iw)
        return -1;
    for (int y = 0; y < n; y++)
        for (int x = 0; x < n; x++) {
            int cx = x, cy = y;
            sgi_grid_canonical(n, &cx, &cy);
            for (int k = 0; k < 3; k++)
                iw[((size_t)y * n + x) * 3 + k] = (int32_t)lround(img[((size_t)cy * n + cx) * 3 + k]);
        }
    for (int l = levels; l >= 1; l--) {
        int stride = 1 << (levels - l), m = (n - 1) / stride + 1;
        sgi_bfly_forward(iw, (uint32_t)n, (uint32_t)stride, (uint32_t)m);
        for (int y = 0; y < m; y++)
            for (int x = (y & 1) ? 0 : 1; x < m; x += (y & 1) ? 1 : 2)
                for (int k = 0; k < 3; k++) {
                    size_t i = ((size_t)y * stride * n + (size_t)x * stride) * 3 + k;
                    img[i] = iw[i];
                }
        if (frames)
            sgi_frames_bfly_from_coarse(img, iw, n, stride, m);
    }
    int s0 = 1 << levels;
    for (int y = 0; y < n; y += s0)
        for (int x = 0; x < n; x += s0)
            for (int k = 0; k < 3; k++)
                img[((size_t)y * n + x) * 3 + k] = iw[((size_t)y * n + x) * 3 + k];
    free(iw);
    return 0;
}

/* forward transform, coarse levels in place, details in local frames (or,
 * with frames 0, in x, y, z) */
static int analyse(double *img, int n, int levels, int frames, unsigned wavelet)
{
    if (wavelet == SGI_WAVELET_BUTTERFLY)
        return analyse_bfly(img, n, levels, frames);
    for (int l = levels; l >= 1; l--) {
        int stride = 1 << (levels - l), m = (n - 1) / stride + 1;
        sgi97_forward_level(img, n, stride, m);
        if (frames)
            sgi_frames_from_xyz(img, n, stride, m);
    }
    return 0;
}

/* Code every level into pk, thresholded by th (or not: NULL). */
static int code_levels(const sgi_coef_image *ci, const sgi_threshold *th, size_t cap,
                       sgi_packet *pk, int np, sgi_encode_stats *st, char *err, size_t errlen)
{
    double t0 = sgi_seconds();
    for (int l = 0; l < np; l++) {
        sgi_packet_free(&pk[l]);
        if (sgi_code_packet(ci, l, cap, th, &pk[l]) < 0)
            return fail(err, errlen, "out of memory coding level %d", l);
    }
    st->seconds_coding += sgi_seconds() - t0;
    return 0;
}

/* Cut the packets into layers of the given sizes; *slope that of the last. */
static int allocate(const sgi_packet *pk, int np, const size_t *sizes, int nl, sgi_layout *lo,
                    double *slope, sgi_encode_stats *st, char *err, size_t errlen)
{
    double t0 = sgi_seconds();
    size_t bytes = sgi_rate_allocate(pk, np, sizes, nl, lo, slope);
    st->seconds_rate += sgi_seconds() - t0;
    return bytes ? 0 : fail(err, errlen, "a budget of %zu bytes is too small", sizes[nl - 1]);
}

/* Code every level, cut the packets into layers, write the stream (time
 * spent added to the stats). */
static int code_stream(const sgi_coef_image *ci, const sgi_stream_params *sp,
                       const sgi_encode_params *prm, sgi_packet *pk, sgi_layout *lo,
                       uint8_t **out, size_t *out_len, sgi_encode_stats *st, char *err,
                       size_t errlen)
{
    int np = ci->levels + 1;
    size_t sizes[SGI_MAX_LAYERS];
    double slope;
    if (code_levels(ci, NULL, prm->max_bytes, pk, np, st, err, errlen) < 0)
        return -1;
    int nl = sgi_rate_layer_sizes(prm->max_bytes, prm->layers, sizes);
    if (allocate(pk, np, sizes, nl, lo, &slope, st, err, errlen) < 0)
        return -1;
    if (prm->rd_threshold && slope > 0) {
        /* again, thresholded at the cut just made, and cut anew */
        sgi_threshold th = {{0}, slope / 8};
        for (int l = 0; l < np; l++) {
            size_t cut = lo->cut[lo->nlayers - 1][l];
            th.plane[l] = cut > 0 && cut < pk[l].len ? pk[l].plane_at[cut] : -1;
        }
        if (code_levels(ci, &th, prm->max_bytes, pk, np, st, err, errlen) < 0 ||
            allocate(pk, np, sizes, nl, lo, &slope, st, err, errlen) < 0)
            return -1;
    }
    double t1 = sgi_seconds();
    free(*out);
    *out = sgi_write_stream(sp, pk, lo, out_len);
    st->seconds_rate += sgi_seconds() - t1;
    return *out ? 0 : fail(err, errlen, "out of memory");
}

/* the quantiser's base step: the largest coefficient under 2^28 steps */
static int quant_shift_for(sgi_coef_image *ci)
{
    double mq = sgi_max_quantized(ci);
    int q = 0;
    while (mq >= (double)(1u << 28) && q < SGI_MAX_QUANT_SHIFT) {
        q++;
        mq *= 0.5;
    }
    return q;
}

/* what -v reports of the stream kept */
static void record(sgi_encode_stats *st, const sgi_packet *pk, const sgi_layout *lo, size_t len,
                   int levels)
{
    st->levels = levels;
    st->bytes = len;
    st->header_bytes = len - sgi_layers_bytes(lo, lo->nlayers);
    st->layers = lo->nlayers;
    for (int j = 0; j < lo->nlayers; j++)
        st->layer_end[j] = st->header_bytes + sgi_layers_bytes(lo, j + 1);
    for (int l = 0; l <= levels; l++) {
        st->packet_bytes[l] = lo->cut[lo->nlayers - 1][l];
        st->packet_coded[l] = pk[l].len;
        st->nplanes[l] = pk[l].nplanes;
    }
}

/* The candidates of a search: weights around the asked one, each coded
 * with open- and closed-loop frames. */
typedef struct {
    const double *orig; /* the image in coordinate units */
    double diag;        /* its bounding-box diagonal, in the same units */
    double best_error;
    uint8_t *best;
    size_t best_len;
} search;

/* Keep a copy of the stream if it is the first or its estimated error the
 * least (the time it takes counted as the search's). */
static int consider(search *se, const uint8_t *cand, size_t len, sgi_encode_stats *st,
                    const sgi_packet *pk, const sgi_layout *lo, int levels, int n,
                    unsigned wq8, int closed, unsigned wavelet)
{
    double t0 = sgi_seconds();
    double e = se->orig ? sgi_surface_error(se->orig, cand, len, n) : 0;
    st->seconds_search += sgi_seconds() - t0;
    if (e < 0)
        return -1;
    if (se->best && !(e < se->best_error))
        return 0;
    uint8_t *keep = malloc(len);
    if (!keep)
        return -1;
    memcpy(keep, cand, len);
    free(se->best);
    se->best = keep;
    se->best_len = len;
    se->best_error = e;
    record(st, pk, lo, len, levels);
    st->normal_weight = wq8 / 256.0;
    st->closed_loop = closed;
    st->wavelet = (int)wavelet;
    st->estimated_psnr = e > 0 ? 20 * log10(se->diag / e) : 0;
    return 0;
}

/* What the candidates of one image share: its buffers and parameters. */
typedef struct {
    const double *orig; /* the image in coordinate units */
    double *open, *wave, *img; /* coefficients in open-loop frames, in x y z, in closed-loop frames */
    uint8_t *cand;      /* the last stream coded */
    sgi_packet *pk;
    sgi_stream_params *sp;
    const sgi_encode_params *prm;
    int n, k, levels;
    sgi_encode_stats *stats;
    char *err;
    size_t errlen;
} coding;

/* Transform with one wavelet and code the candidates: the normal weight
 * asked, and with a full search two thirds and four thirds of it (2 and 4
 * around the default 3), each open and closed loop. */
static int code_wavelet(coding *cd, unsigned wavelet, unsigned wq8, search *se)
{
    size_t cells = (size_t)cd->n * cd->n * 3;
    double t0 = sgi_seconds();
    memcpy(cd->open, cd->orig, cells * sizeof *cd->open);
    if (cd->wave)
        memcpy(cd->wave, cd->orig, cells * sizeof *cd->wave);
    if (analyse(cd->open, cd->n, cd->levels, 1, wavelet) < 0 ||
        (cd->wave && analyse(cd->wave, cd->n, cd->levels, 0, wavelet) < 0))
        return fail(cd->err, cd->errlen, "out of memory");
    cd->stats->seconds_transform += sgi_seconds() - t0;
    cd->sp->wavelet = wavelet;
    unsigned weights[3] = {wq8, wq8 * 2 / 3, wq8 * 4 / 3};
    int searching = cd->prm->search != 0, nw = cd->prm->search == 1 ? 3 : 1;
    for (int w = 0; w < nw; w++) {
        if (weights[w] < SGI_MIN_NORMAL_WEIGHT || weights[w] > SGI_MAX_NORMAL_WEIGHT)
            continue;
        sgi_layout lo;
        size_t len = 0;
        sgi_coef_image ci = {cd->open, cd->n, cd->k, cd->levels, weights[w], 0, RECON_Q4, wavelet};
        ci.quant_shift = quant_shift_for(&ci);
        cd->sp->normal_weight_q8 = weights[w];
        cd->sp->quant_shift = ci.quant_shift;
        for (int closed = 0; closed <= searching; closed++) {
            if (closed) {
                /* the frames a decoder of the open-loop stream computes */
                double t1 = sgi_seconds();
                if (sgi_decoder_frames(cd->img, cd->wave, cd->cand, len, cd->n, cd->levels, wavelet) < 0)
                    return fail(cd->err, cd->errlen, "out of memory");
                cd->stats->seconds_search += sgi_seconds() - t1;
            }
            ci.coef = closed ? cd->img : cd->open;
            if (code_stream(&ci, cd->sp, cd->prm, cd->pk, &lo, &cd->cand, &len, cd->stats, cd->err,
                            cd->errlen) < 0)
                return -1;
            if (consider(se, cd->cand, len, cd->stats, cd->pk, &lo, cd->levels, cd->n, weights[w],
                         closed, wavelet) < 0)
                return fail(cd->err, cd->errlen, "out of memory");
        }
    }
    return 0;
}

/* The coding of one image to one budget (sgi_encode_image checks what it
 * decodes to); *orig_out, if not NULL, gets the image in coordinate units. */
static int encode_image(const float *xyz, int n, const sgi_encode_params *prm, uint8_t **out,
                        size_t *out_len, sgi_encode_stats *stats, double **orig_out, char *err, size_t errlen)
{
    sgi_encode_stats dummy;
    if (!stats)
        stats = &dummy;
    memset(stats, 0, sizeof *stats);
    int k = grid_log2_of(n);
    if (k < 0)
        return fail(err, errlen, "grid size %d is not 2^k+1 with k in %d..%d", n, SGI_MIN_GRID_LOG2,
                    SGI_MAX_GRID_LOG2);
    int levels = prm->levels ? prm->levels : (k - 2 > 1 ? k - 2 : 1);
    if (levels < 1 || levels > SGI_MAX_LEVELS || levels >= k)
        return fail(err, errlen, "%d levels: a %dx%d image takes 1 to %d", levels, n, n,
                    k - 1 < SGI_MAX_LEVELS ? k - 1 : SGI_MAX_LEVELS);
    unsigned wq8 = (unsigned)lround(prm->normal_weight * 256);
    if (!(prm->normal_weight > 0) || wq8 < SGI_MIN_NORMAL_WEIGHT || wq8 > SGI_MAX_NORMAL_WEIGHT)
        return fail(err, errlen, "normal weight %g outside %.2f..%.0f", prm->normal_weight,
                    SGI_MIN_NORMAL_WEIGHT / 256.0, SGI_MAX_NORMAL_WEIGHT / 256.0);
    if (prm->wavelet != 0 && prm->wavelet != SGI_WAVELET_CDF97_FLAT &&
        prm->wavelet != SGI_WAVELET_BUTTERFLY)
        return fail(err, errlen, "wavelet %u: 1 (9/7), 2 (Butterfly) or 0 (both, the better kept)",
                    prm->wavelet);
    if (prm->layers < 0 || prm->layers > SGI_MAX_LAYERS)
        return fail(err, errlen, "%d layers: a stream holds 1 to %d (0: the default ladder)", prm->layers,
                    SGI_MAX_LAYERS);
    sgi_stream_params sp = {k, levels, wq8, 0, RECON_Q4, {0, 0, 0}, 1, SGI_WAVELET_CDF97_FLAT};
    size_t min_bytes = sgi_header_bytes(levels + 1, 2) + 2; /* one empty layer */
    if (prm->max_bytes < min_bytes)
        return fail(err, errlen, "a budget of %zu bytes is below the %zu-byte header",
                    prm->max_bytes, min_bytes);
    if (check_finite(xyz, n, err, errlen) < 0)
        return -1;
    double diag = frame_coords(xyz, n, sp.offset, &sp.scale);
    uint32_t ob[3], sb;
    for (int c = 0; c < 3; c++)
        memcpy(&ob[c], &sp.offset[c], 4);
    memcpy(&sb, &sp.scale, 4);
    if (!sgi_world_floats_valid(ob, sb))
        return fail(err, errlen, "the shape's coordinates (bounding box from its centre %g, %g, %g, "
                                 "half extent %g) are outside what the format holds: a half extent "
                                 "from about 1e-32 to 4e34 and a centre within 8e37",
                    sp.offset[0], sp.offset[1], sp.offset[2], sp.scale * (double)(1 << SGI_COORD_BITS) / 1.001);
    if (check_twins(xyz, n, diag, err, errlen) < 0)
        return -1;

    size_t cells = (size_t)n * n * 3;
    int autow = prm->wavelet == 0, np = levels + 1, rc = -1;
    double *orig = malloc(cells * sizeof *orig), *open = malloc(cells * sizeof *open);
    double *wave = prm->search ? malloc(cells * sizeof *wave) : NULL;
    double *img = prm->search ? malloc(cells * sizeof *img) : NULL;
    sgi_packet pk[SGI_MAX_LEVELS + 1];
    memset(pk, 0, sizeof pk);
    /* the error estimate chooses among candidates, when there are any */
    search se = {prm->search || autow ? orig : NULL, diag / sp.scale, 0, NULL, 0};
    coding cd = {orig, open, wave, img, NULL, pk, &sp, prm, n, k, levels, stats, err, errlen};
    if (!orig || !open || (prm->search && (!wave || !img))) {
        fail(err, errlen, "out of memory");
        goto done;
    }
    for (size_t i = 0; i < cells; i++)
        orig[i] = ((double)xyz[i] - sp.offset[i % 3]) / sp.scale;
    static const unsigned both[2] = {SGI_WAVELET_CDF97_FLAT, SGI_WAVELET_BUTTERFLY};
    for (int w = 0; w < 2; w++)
        if ((autow || prm->wavelet == both[w]) && code_wavelet(&cd, both[w], wq8, &se) < 0)
            goto done;
    *out = se.best;
    *out_len = se.best_len;
    se.best = NULL;
    if (orig_out) {
        *orig_out = orig;
        orig = NULL;
    }
    rc = 0;
done:
    for (int l = 0; l < np; l++)
        sgi_packet_free(&pk[l]);
    free(se.best);
    free(cd.cand);
    free(orig);
    free(open);
    free(wave);
    free(img);
    return rc;
}

/* a budget decodes to a shape when it keeps this much of its extent along
 * every axis; far below, it is a point or a segment */
#define MIN_EXTENT 0.5

/* the axes along which a decode keeps MIN_EXTENT of the extent, of ratios r */
static int axes_kept(const double r[3])
{
    return (r[0] >= MIN_EXTENT) + (r[1] >= MIN_EXTENT) + (r[2] >= MIN_EXTENT);
}

static int keeps_extent(const double r[3], int min_axes)
{
    return axes_kept(r) >= min_axes;
}

/* whether a budget codes the image to a shape, coded as plainly as the
 * encoder can (no search): 1, 0, or -1 with err */
static int budget_works(const float *xyz, int n, const sgi_encode_params *prm, size_t bytes, char *err,
                        size_t errlen)
{
    sgi_encode_params p = *prm;
    p.max_bytes = bytes;
    p.search = 0;
    uint8_t *s = NULL;
    size_t len;
    double *orig = NULL, r[3];
    sgi_encode_stats st;
    char e[256];
    int rc = encode_image(xyz, n, &p, &s, &len, &st, &orig, e, sizeof e);
    if (rc == 0)
        rc = sgi_decoded_extent(orig, s, len, n, r) < 0 ? fail(err, errlen, "out of memory") : keeps_extent(r, prm->min_axes);
    else
        rc = 0; /* below the header: does not work */
    free(s);
    free(orig);
    return rc;
}

/* The smallest budget past `below` (which does not work) that codes the
 * image to a shape: up by a fifth until one works, then halved back. */
static size_t smallest_budget(const float *xyz, int n, const sgi_encode_params *prm, size_t below)
{
    size_t lo = below, hi = below;
    int w = 0;
    char err[256];
    while (!w && hi < SGI_MAX_PAYLOAD_BYTES / 2) {
        lo = hi;
        hi = hi + hi / 5 + 4;
        if ((w = budget_works(xyz, n, prm, hi, err, sizeof err)) < 0)
            return 0;
    }
    while (w && hi - lo > 1) {
        size_t mid = lo + (hi - lo) / 2;
        if ((w = budget_works(xyz, n, prm, mid, err, sizeof err)) < 0)
            return 0;
        *(w ? &hi : &lo) = mid;
        w = 1;
    }
    return hi;
}

int sgi_encode_image(const float *xyz, int n, const sgi_encode_params *prm, uint8_t **out,
                     size_t *out_len, sgi_encode_stats *stats, char *err, size_t errlen)
{
    double *orig = NULL, r[3];
    if (encode_image(xyz, n, prm, out, out_len, stats, &orig, err, errlen) < 0)
        return -1;
    int rc = sgi_decoded_extent(orig, *out, *out_len, n, r);
    free(orig);
    if (rc < 0)
        return fail(err, errlen, "out of memory");
    if (keeps_extent(r, prm->min_axes))
        return 0;
    free(*out);
    *out = NULL;
    size_t need = smallest_budget(xyz, n, prm, prm->max_bytes);
    int axes = axes_kept(r);
    return fail(err, errlen,
                "a budget of %zu bytes decodes this shape to %s (%.2f, %.2f and %.2f of its extent along x, "
                "y and z); the smallest budget that keeps half its extent along %s is %zu bytes",
                prm->max_bytes, axes == 0 ? "a point" : axes == 1 ? "a segment" : "a flat patch", r[0], r[1], r[2],
                prm->min_axes >= 3 ? "every axis" : prm->min_axes == 2 ? "two axes" : "one axis", need);
}
