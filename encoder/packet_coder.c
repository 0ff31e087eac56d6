/* packet_coder.c - quantisation, bit-plane coding and R-D tracking. */
#include "packet_coder.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "range_coder.h"
#include "scan_walk.h"
#include "sgi_format.h"
#include "sgi_grid.h"

static uint32_t level_grid(const sgi_coef_image *ci, int level)
{
    return sgi_format_level_grid((unsigned)ci->grid_log2, (unsigned)ci->levels, (unsigned)level);
}

double sgi_tree_step(const sgi_coef_image *ci, int level, int band, int normal)
{
    uint32_t s = sgi_step_q16(ci->wavelet, sgi_format_band_depth((unsigned)ci->levels, (unsigned)level), band);
    if (normal)
        s = sgi_step_normal_q16(s, ci->normal_weight_q8);
    return ldexp((double)s, ci->quant_shift - 16);
}

/* the scan of one level over the full-resolution layout */
static void level_scan(const sgi_coef_image *ci, int level, int32_t *buf, int nplanes,
                       sgi_scan *sc, sgi_scan_cursor *cur)
{
    sgi_scan_init(sc, buf, (uint32_t)ci->n, 1u << (ci->levels - level), level_grid(ci, level),
                  level, nplanes, cur);
}

static int is_copy(const sgi_scan *sc, const sgi_tree *tr, uint32_t u, uint32_t v)
{
    return sgi_grid_is_copy((int)sc->m, (int)(tr->ox + tr->f * u), (int)(tr->oy + tr->f * v));
}

double sgi_max_quantized(const sgi_coef_image *ci)
{
    double mx = 0;
    sgi_scan sc;
    for (int l = 0; l <= ci->levels; l++) {
        level_scan(ci, l, NULL, 1, &sc, NULL);
        for (unsigned t = 0; t < sc.ntrees; t++) {
            const sgi_tree *tr = &sc.tree[t];
            double step = sgi_tree_step(ci, l, tr->band, tr->cls);
            for (uint32_t v = 0; v < tr->h; v++)
                for (uint32_t u = 0; u < tr->w; u++) {
                    double a = fabs(ci->coef[sgi_scan_index(&sc, tr, u, v)]) / step;
                    if (a > mx)
                        mx = a;
                }
        }
    }
    return mx;
}

/* node levels of a tree, its leaves included: a band up to 2^11 wide */
#define NODE_LEVELS 12

typedef struct {
    sgi_rc_enc rc;
    const uint32_t *truth; /* sign-magnitude quantised values */
    const double *real;    /* |value| / step */
    const int32_t *partial;
    uint32_t *pyr[SGI_MAX_TREES][NODE_LEVELS]; /* per tree, per node level: max magnitude */
    double cum;
    double at; /* reconstruction point, a fraction of the interval */
    double *gain_at; /* indexed by bytes needed, `alloc` of them so far */
    int8_t *plane_at;
    uint64_t alloc;
    int oom;
    uint64_t cap;
    uint64_t symbols;
} enc_io;

/* what the decoder reconstructs (docs/FORMAT.md 4.3) */
static double recon(uint32_t mag, int lowest, double at)
{
    return mag ? mag + ldexp(at, lowest) : 0.0;
}

/* room in gain_at and plane_at up to index `need` (they grow with the
 * stream, so that a budget far above what the image codes costs nothing);
 * 0, or -1 out of memory */
static int grow(enc_io *io, uint64_t need)
{
    if (need < io->alloc)
        return 0;
    uint64_t n = io->alloc * 2 > need + 1 ? io->alloc * 2 : need + 1;
    n = n < io->cap + 1 ? n : io->cap + 1;
    double *g = realloc(io->gain_at, n * sizeof *g);
    if (g)
        io->gain_at = g;
    int8_t *p = g ? realloc(io->plane_at, n) : NULL;
    if (!p)
        return io->oom = 1, -1;
    io->plane_at = p;
    for (uint64_t i = io->alloc; i < n; i++)
        io->gain_at[i] = -1, io->plane_at[i] = 0;
    io->alloc = n;
    return 0;
}

static int encode_symbol(void *iop, sgi_ctx *ctx, const sgi_question *q)
{
    enc_io *io = iop;
    uint64_t need = sgi_rc_enc_bytes_needed(&io->rc);
    if (need > io->cap || grow(io, need) < 0)
        return -1;
    int b = q->plane, bit;
    double gain = 0;
    if (q->kind == SGI_Q_NODE) {
        bit = (io->pyr[q->tree][q->s][q->morton >> (2 * q->s)] >> b) != 0;
    } else {
        uint32_t tv = io->truth[q->index];
        uint32_t tmag = tv & SGI_SM_MAG;
        double x = io->real[q->index];
        uint32_t pm = (uint32_t)io->partial[q->index] & SGI_SM_MAG;
        if (q->kind == SGI_Q_SIGN) {
            bit = (tv & SGI_SM_SIGN) != 0;
            double r = recon(1u << b, b, io->at);
            gain = x * x - (x - r) * (x - r);
        } else {
            bit = (tmag >> b) & 1;
            if (q->kind == SGI_Q_REFINE) {
                double r0 = recon(pm, b + 1, io->at), r1 = recon(pm | ((uint32_t)bit << b), b, io->at);
                gain = (x - r0) * (x - r0) - (x - r1) * (x - r1);
            }
        }
    }
    sgi_rc_enc_bit(&io->rc, ctx, bit);
    io->cum += gain;
    io->gain_at[need] = io->cum;
    io->plane_at[need] = (int8_t)b;
    io->symbols++;
    return bit;
}

/* Bits a lone coefficient costs (sgi_threshold): its significance and sign,
 * and per node it alone turns on the node's flag and its siblings' tests. */
#define THRESHOLD_LEAF_BITS 2.0
#define THRESHOLD_NODE_BITS 3.0

/* Code as zero the coefficients of the tree that sgi_threshold says to, at
 * plane P: leaves is the tree's level-0 pyramid (magnitudes by Morton
 * index), which is updated with truth.  Returns 0, or -1 when out of memory. */
static int threshold(const sgi_scan *sc, const sgi_tree *tr, int P, double gain_per_bit, double at,
                     uint32_t *leaves, uint32_t *truth, const double *real)
{
    unsigned R = tr->root;
    uint32_t lo = 1u << P;
    /* alone[s][node]: how many leaves under the node reach plane P, capped at 2 */
    uint8_t *alone[NODE_LEVELS] = {0};
    int rc = -1;
    for (unsigned s = 0; s <= R; s++)
        if (!(alone[s] = calloc((size_t)1 << (2 * (R - s)), 1)))
            goto done;
    for (size_t i = 0; i < (size_t)1 << (2 * R); i++)
        alone[0][i] = leaves[i] >= lo;
    for (unsigned s = 1; s <= R; s++)
        for (size_t i = 0; i < (size_t)1 << (2 * (R - s)); i++) {
            const uint8_t *c = alone[s - 1] + 4 * i;
            unsigned n = c[0] + c[1] + c[2] + c[3];
            alone[s][i] = (uint8_t)(n > 2 ? 2 : n);
        }
    for (uint32_t v = 0; v < tr->h; v++)
        for (uint32_t u = 0; u < tr->w; u++) {
            uint32_t mi = sgi_morton_part(u) | sgi_morton_part(v) << 1;
            if (leaves[mi] < lo || leaves[mi] >= 2 * lo)
                continue; /* not newly significant at P */
            unsigned k = 0; /* the nodes above it that it alone turns on */
            while (k < R && alone[k + 1][mi >> (2 * (k + 1))] == 1)
                k++;
            uint32_t idx = sgi_scan_index(sc, tr, u, v);
            double x = real[idx], r = recon(lo, P, at); /* what a decoder makes of it at P */
            double removed = x * x - (x - r) * (x - r);
            if (removed < gain_per_bit * (THRESHOLD_LEAF_BITS + THRESHOLD_NODE_BITS * k)) {
                leaves[mi] = 0;
                truth[idx] = 0;
            }
        }
    rc = 0;
done:
    for (unsigned s = 0; s <= R; s++)
        free(alone[s]);
    return rc;
}

/* Fill truth/real for the level (thresholded by th) and build each tree's
 * max pyramid. */
static int prepare(const sgi_coef_image *ci, int level, const sgi_threshold *th, sgi_scan *sc,
                   uint32_t *truth, double *real, enc_io *io, double *total, uint32_t *maxmag)
{
    *total = 0;
    *maxmag = 0;
    for (unsigned t = 0; t < sc->ntrees; t++) {
        const sgi_tree *tr = &sc->tree[t];
        double step = sgi_tree_step(ci, level, tr->band, tr->cls);
        unsigned R = tr->root;
        for (unsigned s = 0; s <= R; s++) {
            io->pyr[t][s] = calloc((size_t)1 << (2 * (R - s)), sizeof(uint32_t));
            if (!io->pyr[t][s])
                return -1;
        }
        for (uint32_t v = 0; v < tr->h; v++)
            for (uint32_t u = 0; u < tr->w; u++) {
                if (is_copy(sc, tr, u, v))
                    continue;
                uint32_t idx = sgi_scan_index(sc, tr, u, v);
                double x = ci->coef[idx] / step, a = fabs(x);
                uint32_t mag = a >= SGI_SM_MAG ? SGI_SM_MAG : (uint32_t)a;
                truth[idx] = mag | (x < 0 && mag ? SGI_SM_SIGN : 0);
                real[idx] = a;
                *total += a * a;
                io->pyr[t][0][sgi_morton_part(u) | sgi_morton_part(v) << 1] = mag;
            }
        if (th && th->plane[level] >= 0 &&
            threshold(sc, tr, th->plane[level], th->gain_per_bit, io->at, io->pyr[t][0], truth,
                      real) < 0)
            return -1;
        for (size_t i = 0; i < (size_t)1 << (2 * R); i++)
            if (io->pyr[t][0][i] > *maxmag)
                *maxmag = io->pyr[t][0][i];
        for (unsigned s = 1; s <= R; s++)
            for (size_t i = 0; i < (size_t)1 << (2 * (R - s)); i++) {
                uint32_t *c = io->pyr[t][s - 1] + 4 * i, m = c[0];
                for (int j = 1; j < 4; j++)
                    if (c[j] > m)
                        m = c[j];
                io->pyr[t][s][i] = m;
            }
    }
    return 0;
}

int sgi_code_packet(const sgi_coef_image *ci, int level, size_t cap, const sgi_threshold *th,
                    sgi_packet *out)
{
    size_t cells = (size_t)ci->n * ci->n * 3;
    int32_t *partial = calloc(cells, sizeof *partial);
    uint32_t *truth = calloc(cells, sizeof *truth);
    double *real = calloc(cells, sizeof *real);
    enc_io io;
    memset(&io, 0, sizeof io);
    memset(out, 0, sizeof *out);
    int rc = -1;
    sgi_scan sc;
    sgi_scan_cursor cur;
    uint32_t maxmag = 0;
    if (!partial || !truth || !real)
        goto done;
    level_scan(ci, level, partial, 0, &sc, NULL);
    io.at = ci->recon_q4 / 16.0;
    if (prepare(ci, level, th, &sc, truth, real, &io, &out->total, &maxmag) < 0)
        goto done;
    int nplanes = 0;
    while (nplanes < SGI_MAX_PLANES && (maxmag >> nplanes))
        nplanes++;
    out->nplanes = nplanes;
    level_scan(ci, level, partial, nplanes, &sc, &cur);
    sgi_scan_start(&sc);
    io.truth = truth;
    io.real = real;
    io.partial = partial;
    io.cap = cap;
    if (grow(&io, cap < 4096 ? cap : 4096) < 0)
        goto done;
    sgi_rc_enc_init(&io.rc);
    if (nplanes > 0) {
        sgi_scan_walk(&sc, encode_symbol, &io);
        sgi_rc_enc_finish(&io.rc);
    }
    out->len = io.rc.len < cap ? io.rc.len : cap;
    if (io.rc.oom || io.oom || grow(&io, out->len) < 0)
        goto done;
    out->bytes = io.rc.buf;
    io.rc.buf = NULL;
    out->symbols = io.symbols;
    out->gain = malloc((out->len + 1) * sizeof(double));
    out->plane_at = malloc(out->len + 1);
    if (!out->gain || !out->plane_at)
        goto done;
    double g = 0;
    int8_t plane = (int8_t)(nplanes - 1);
    for (size_t t = 0; t <= out->len; t++) {
        if (io.gain_at[t] >= 0) {
            g = io.gain_at[t];
            plane = io.plane_at[t];
        }
        out->gain[t] = g;
        out->plane_at[t] = plane;
    }
    rc = 0;
done:
    for (unsigned t = 0; t < SGI_MAX_TREES; t++)
        for (unsigned s = 0; s < NODE_LEVELS; s++)
            free(io.pyr[t][s]);
    free(io.gain_at);
    free(io.plane_at);
    sgi_rc_enc_free(&io.rc);
    free(partial);
    free(truth);
    free(real);
    return rc;
}

void sgi_packet_free(sgi_packet *p)
{
    free(p->bytes);
    free(p->gain);
    free(p->plane_at);
    memset(p, 0, sizeof *p);
}
