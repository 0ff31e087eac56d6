/* decoder.c - the streaming decoder: header, layers of level pieces,
 * reconstruction. */
#include "sgi_decoder.h"

#include "boundary.h"
#include "frames.h"
#include "mask.h"
#include "range_coder.h"
#include "simd.h"
#include "wavelet97.h"
#include "shared/butterfly.h"
#include "shared/scan_walk.h"
#include "sgi_grid.h"

enum { PH_INIT = 0, PH_HEADER, PH_MASK, PH_TABLE, PH_PIECE, PH_DONE, PH_FINISHED, PH_ERROR };

#define NO_LEVEL 0xFFu

/* A profiling build (-DSGI_PROFILE, tools/bench_m4.sh) is told when each
 * stage of the reconstruction ends; the shipped decoder is not. */
#ifdef SGI_PROFILE
void sgi_profile_mark(int stage); /* 0 dequantize, 1 frames, 2 boundary, 3 lifting */
extern uint32_t sgi_profile_symbols;
#define STAGE_END(stage) sgi_profile_mark(stage)
#define COUNT_SYMBOL() (sgi_profile_symbols++)
#else
#define STAGE_END(stage) ((void)0)
#define COUNT_SYMBOL() ((void)0)
#endif

/* what a level's packet needs between its pieces */
typedef struct {
    sgi_rc_dec rc;
    sgi_scan_cursor cur;
} level_state;

typedef struct {
    int32_t *buf;
    size_t buf_bytes;
    uint8_t want_level;
    uint8_t phase;
    uint8_t target;   /* level being decoded */
    int8_t error;     /* status of PH_ERROR */
    uint8_t layer;    /* current layer */
    uint8_t level;    /* level of the current piece */
    uint8_t active;   /* level whose geometry the scan holds, or NO_LEVEL */
    uint8_t got;      /* bytes of hdr[] (header, then a layer table) */
    uint8_t hdr[SGI_HDR_MAX_SIZE];
    uint8_t tab[SGI_LAYER_MAX_TABLE];
    sgi_info info;
    sgi_layer lay;        /* the current layer's table */
    uint32_t crc;         /* running CRC of what came */
    uint32_t left;        /* payload bytes still to come */
    uint32_t piece_left;  /* bytes of the current piece still to come */
    uint32_t mask_got;    /* bytes of mask[] */
    sgi_scan scan;
    level_state lv[SGI_MAX_LEVELS + 1];
    uint8_t mask[SGI_MAX_MASK_BYTES]; /* the hole mask, decoded at finish */
    sgi_mask_model mm;
} state;

/* the public state must hold the private one */
typedef char state_fits[(sizeof(state) <= sizeof(sgi_decoder)) ? 1 : -1];

static state *st_of(sgi_decoder *d)
{
    return (state *)(void *)d;
}

uint32_t sgi_level_grid(const sgi_info *info, unsigned level)
{
    if (!info || level > info->levels)
        return 0;
    return sgi_format_level_grid(info->grid_log2, info->levels, level);
}

sgi_status sgi_decoder_init(sgi_decoder *d, void *buffer, size_t buffer_bytes, unsigned level)
{
    if (!d)
        return SGI_ERR_ARG;
    state *s = st_of(d);
    unsigned char *z = d->bytes_;
    for (size_t i = 0; i < sizeof(state); i++)
        z[i] = 0;
    if (!buffer || ((uintptr_t)buffer & 3u) || (level > SGI_MAX_LEVELS && level != SGI_LEVEL_FIT &&
                                                 level != SGI_LEVEL_FINEST)) {
        s->phase = PH_ERROR;
        s->error = SGI_ERR_ARG;
        return SGI_ERR_ARG;
    }
    s->buf = (int32_t *)buffer;
    s->buf_bytes = buffer_bytes;
    s->want_level = (uint8_t)level;
    s->phase = PH_HEADER;
    return SGI_OK;
}

const sgi_info *sgi_decoder_info(const sgi_decoder *d)
{
    const state *s = (const state *)(const void *)d;
    return (d && s->phase >= PH_MASK && s->phase != PH_ERROR) ? &s->info : 0;
}

static sgi_status fail(state *s, sgi_status e)
{
    s->phase = PH_ERROR;
    s->error = (int8_t)e;
    return e;
}

/* Point the scan at level l's grid in the buffer and at its cursor. */
static void load(state *s, unsigned l)
{
    const sgi_info *in = &s->info;
    if (s->active == l)
        return;
    sgi_scan_init(&s->scan, s->buf, sgi_level_grid(in, s->target), 1u << (s->target - l),
                  sgi_level_grid(in, l), (int)l, in->nplanes[l], &s->lv[l].cur);
    s->active = (uint8_t)l;
}

/* count words of zeros, four a step (n * n * 3 is odd) */
static void clear(int32_t *p, uint32_t count)
{
    for (; count >= 4; count -= 4, p += 4)
        p[0] = p[1] = p[2] = p[3] = 0;
    while (count--)
        *p++ = 0;
}

static sgi_status header_done(state *s)
{
    const sgi_info *in = &s->info;
    unsigned t = s->want_level;
    if (t == SGI_LEVEL_FINEST) {
        t = in->levels;
    } else if (t == SGI_LEVEL_FIT) {
        t = in->levels;
        while (SGI_DECODER_BUFFER_SIZE(sgi_level_grid(in, t)) > s->buf_bytes && t > 0)
            t--;
    } else if (t > in->levels) {
        return SGI_ERR_ARG;
    }
    uint32_t n = sgi_level_grid(in, t);
    if (SGI_DECODER_BUFFER_SIZE(n) > s->buf_bytes)
        return SGI_ERR_BUFFER;
    s->target = (uint8_t)t;
    clear(s->buf, n * n * 3u);
    s->active = NO_LEVEL;
    for (unsigned l = 0; l <= t; l++) {
        load(s, l);
        sgi_scan_start(&s->scan);
        sgi_rc_dec_init(&s->lv[l].rc);
    }
    s->crc = sgi_stream_crc(0, s->hdr, in->header_bytes, 0);
    s->left = in->payload_bytes;
    s->layer = 0;
    s->got = 0;
    s->mask_got = 0;
    s->phase = in->mask_bytes ? PH_MASK : PH_TABLE;
    return SGI_OK;
}

/* Keep up to len bytes of the mask; returns how many. */
static size_t mask_bytes(state *s, const uint8_t *data, size_t len)
{
    size_t want = s->info.mask_bytes - s->mask_got, take = len < want ? len : want;
    for (size_t i = 0; i < take; i++)
        s->mask[s->mask_got + i] = data[i];
    s->crc = sgi_crc32(s->crc, data, take);
    s->mask_got += (uint32_t)take;
    if (s->mask_got == s->info.mask_bytes)
        s->phase = PH_TABLE;
    return take;
}

/* Move past empty pieces: to the next piece with bytes, the next layer's
 * table, or the end of the stream. */
static void next_piece(state *s)
{
    while (s->phase == PH_PIECE && s->piece_left == 0) {
        if (s->level < s->lay.last) {
            s->level++;
            s->piece_left = s->lay.piece_bytes[s->level];
        } else if (++s->layer < s->info.layers) {
            s->got = 0;
            s->phase = PH_TABLE;
        } else {
            s->phase = PH_DONE;
        }
    }
}

/* Take one byte of a layer table. */
static sgi_status table_byte(state *s, uint8_t b)
{
    s->tab[s->got++] = b;
    sgi_status st = sgi_read_layer(s->tab, s->got, &s->info, s->layer, s->left, &s->lay);
    if (st != SGI_OK)
        return st; /* a table holds at most SGI_LAYER_MAX_TABLE bytes */
    s->crc = sgi_crc32(s->crc, s->tab, s->got);
    s->left -= s->got;
    s->level = s->lay.first;
    s->piece_left = s->lay.piece_bytes[s->level];
    s->phase = PH_PIECE;
    next_piece(s);
    return SGI_OK;
}

/* the walk's symbol source; a copy of the range decoder, so that the
 * walk's stores to the buffer cannot alias it */
typedef struct {
    sgi_rc_dec rc;
    const uint8_t *in, *end;
} byte_source;

/* The refinement bits and the signs, as good as random, without a branch
 * on the bit where a processor guesses branches (a wrong guess costs a
 * dozen cycles or more); on 32-bit Arm, whose branches cost a cycle or two
 * and whose instructions count, with one. */
#if defined(__arm__)
#define EVEN_BITS_BRANCHLESS 0
#else
#define EVEN_BITS_BRANCHLESS 1
#endif

static inline int decode_symbol(void *io, sgi_ctx *ctx, const sgi_question *q)
{
    byte_source *b = (byte_source *)io;
    COUNT_SYMBOL();
    if (EVEN_BITS_BRANCHLESS && (q->kind == SGI_Q_REFINE || q->kind == SGI_Q_SIGN))
        return sgi_rc_dec_bit_even(&b->rc, ctx, &b->in, b->end);
    return sgi_rc_dec_bit(&b->rc, ctx, &b->in, b->end);
}

/* Take up to len bytes of the current piece; returns how many. */
static size_t piece_bytes(state *s, const uint8_t *data, size_t len)
{
    size_t take = len < s->piece_left ? len : s->piece_left;
    unsigned l = s->level;
    s->crc = sgi_crc32(s->crc, data, take);
    if (l <= s->target && !s->lv[l].cur.done) {
        load(s, l);
        byte_source b = {s->lv[l].rc, data, data + take};
        sgi_scan_walk(&s->scan, decode_symbol, &b);
        s->lv[l].rc = b.rc;
    }
    s->piece_left -= (uint32_t)take;
    s->left -= (uint32_t)take;
    next_piece(s);
    return take;
}

sgi_status sgi_decoder_feed_part(sgi_decoder *d, const uint8_t *data, size_t len, size_t *used)
{
    if (!d || !used)
        return SGI_ERR_ARG;
    state *s = st_of(d);
    const uint8_t *start = data;
    *used = 0;
    if (s->phase == PH_ERROR)
        return (sgi_status)s->error;
    if (s->phase < PH_HEADER || s->phase > PH_DONE || (!data && len))
        return fail(s, SGI_ERR_STATE);
    while (len && s->phase != PH_DONE) {
        sgi_status st = SGI_OK;
        size_t took = 1;
        if (s->phase == PH_HEADER) {
            s->hdr[s->got++] = *data;
            st = sgi_read_header(s->hdr, s->got, &s->info);
            if (st == SGI_OK)
                st = header_done(s);
            else if (st == SGI_NEED_MORE && s->got == SGI_HDR_MAX_SIZE)
                st = SGI_ERR_HEADER;
        } else if (s->phase == PH_MASK) {
            took = mask_bytes(s, data, len);
        } else if (s->phase == PH_TABLE) {
            st = table_byte(s, *data);
        } else {
            took = piece_bytes(s, data, len);
        }
        data += took;
        len -= took;
        *used = (size_t)(data - start);
        if (st < 0)
            return fail(s, st);
        /* verify as soon as the stream is complete */
        if (s->phase == PH_DONE && s->crc != s->info.crc)
            return fail(s, SGI_ERR_CRC);
    }
    return s->phase == PH_DONE ? SGI_OK : SGI_NEED_MORE;
}

sgi_status sgi_decoder_feed(sgi_decoder *d, const uint8_t *data, size_t len)
{
    size_t used;
    sgi_status st = sgi_decoder_feed_part(d, data, len, &used);
    if (st == SGI_OK && used < len)
        return fail(st_of(d), SGI_ERR_TRAILING);
    return st;
}

/* ---- reconstruction --------------------------------------------------- */

/* what dequantizing one tree's coefficients needs */
typedef struct {
    uint64_t step;  /* quantizer step, Q16 */
    int before;     /* lowest plane known, for a coefficient the cursor has not passed */
    int split;      /* the cursor stands in this tree: the plane varies with the index */
} tree_quant;

/* One coefficient (sign-magnitude c, at (u, v) of its tree) in coordinate
 * units: docs/FORMAT.md, 4.3. */
static int32_t dequantize_one(const state *s, const tree_quant *q, uint32_t c, uint32_t u,
                              uint32_t mv, unsigned sh, const sgi_scan_cursor *cur)
{
    uint32_t mag = c & SGI_SM_MAG;
    if (!mag)
        return 0;
    int pb = q->split ? ((sgi_morton_part(u) | mv) < cur->morton ? cur->plane : cur->plane + 1)
                      : q->before;
    uint64_t r16 = 16u * (uint64_t)mag + ((uint64_t)s->info.recon_q4 << pb);
    uint64_t a = (r16 * q->step + (1ull << (sh - 1))) >> sh;
    if (a > (uint64_t)SGI_SAMPLE_MAX)
        a = (uint64_t)SGI_SAMPLE_MAX;
    return (c & SGI_SM_SIGN) ? -(int32_t)a : (int32_t)a;
}

/* Row v of a band: its three trees (one per component, tree[0..2]) share
 * the positions, so a sample whose three words are zero is passed at once. */
static void dequantize_row(const state *s, const sgi_tree *tree, const tree_quant *q, uint32_t v,
                           unsigned sh, const sgi_scan_cursor *cur)
{
    const sgi_scan *sc = &s->scan;
    const sgi_tree *tr = &tree[0];
    int32_t *p = s->buf + sgi_scan_index(sc, tr, 0, v) - tr->comp; /* the sample's x */
    uint32_t du = tr->f * sc->stride * 3u, mv = sgi_morton_part(v) << 1;
    int edge_row = v == 0 || v + 1 == tr->h;
    for (uint32_t u = 0; u < tr->w; u++, p += du) {
        uint32_t zeros = sgi_zero_samples(p, du, tr->w - u); /* most are zero, and stay so */
        u += zeros;
        if (u >= tr->w)
            break;
        p += zeros * du;
        if ((edge_row || u == 0 || u + 1 == tr->w) &&
            sgi_grid_is_copy((int)sc->m, (int)(tr->ox + tr->f * u), (int)(tr->oy + tr->f * v))) {
            p[0] = p[1] = p[2] = 0; /* a boundary copy: its twin holds the value */
            continue;
        }
        for (unsigned k = 0; k < 3; k++) {
            int32_t *c = p + tree[k].comp;
            *c = dequantize_one(s, &q[k], (uint32_t)*c, u, mv, sh, cur);
        }
    }
}

/* Turn level l's sign-magnitude values into coordinate units (frame
 * components for the detail bands); boundary copies become 0.  A value's
 * lowest bit plane is the cursor's for the coefficients the cursor has
 * passed (earlier tree, or same tree and smaller Morton index), one more for
 * the others; in a plane's second pass, the cursor's for all (the first
 * refined every old coefficient).  Row by row of the level grid, all the
 * bands' coefficients on a row while it is in the cache. */
static void dequantize(state *s, unsigned l)
{
    sgi_scan *sc = &s->scan;
    const sgi_info *in = &s->info;
    const sgi_scan_cursor *cur = &s->lv[l].cur;
    load(s, l);
    int depth = sgi_format_band_depth(in->levels, l);
    unsigned sh = (unsigned)(20 - in->quant_shift); /* value in 1/16 steps */
    tree_quant q[SGI_MAX_TREES];
    for (unsigned t = 0; t < sc->ntrees; t++) {
        const sgi_tree *tr = &sc->tree[t];
        q[t].step = sgi_step_q16(in->wavelet, depth, tr->band);
        if (tr->cls)
            q[t].step = sgi_step_normal_q16((uint32_t)q[t].step, in->normal_weight_q8);
        /* pass 1 refines nothing: pass 0 refined every old coefficient */
        q[t].before = cur->done ? 0 : cur->pass || t < cur->t ? cur->plane : cur->plane + 1;
        q[t].split = !cur->done && !cur->pass && t == cur->t;
    }
    for (uint32_t y = 0; y < sc->m; y++)
        for (unsigned t = 0; t < sc->ntrees; t += 3) { /* a band's three trees */
            const sgi_tree *tr = &sc->tree[t];
            uint32_t v = (y - tr->oy) / tr->f;
            if (y >= tr->oy && tr->oy + v * tr->f == y && v < tr->h)
                dequantize_row(s, tr, &q[t], v, sh, cur);
        }
}

static void reconstruct(state *s)
{
    const sgi_info *in = &s->info;
    uint32_t n = sgi_level_grid(in, s->target);
    dequantize(s, 0);
    STAGE_END(0);
    uint32_t st0 = 1u << s->target;
    sgi_boundary_fill_copies(s->buf, n, st0, sgi_level_grid(in, 0));
    sgi_boundary_average(s->buf, n, st0, sgi_level_grid(in, 0));
    STAGE_END(2);
    for (unsigned l = 1; l <= s->target; l++) {
        uint32_t st = 1u << (s->target - l), m = sgi_level_grid(in, l);
        dequantize(s, l);
        STAGE_END(0);
        sgi_frames_to_xyz(s->buf, n, st, m, in->wavelet);
        STAGE_END(1);
        sgi_boundary_fill_copies(s->buf, n, st, m);
        STAGE_END(2);
        if (in->wavelet == SGI_WAVELET_BUTTERFLY)
            sgi_bfly_inverse(s->buf, n, st, m);
        else
            sgi97_inverse_fixed(s->buf, n, st, m);
        STAGE_END(3);
        sgi_boundary_average(s->buf, n, st, m);
        STAGE_END(2);
    }
}

sgi_status sgi_decoder_finish(sgi_decoder *d, sgi_image *out)
{
    if (!d || !out)
        return SGI_ERR_ARG;
    state *s = st_of(d);
    if (s->phase == PH_ERROR)
        return (sgi_status)s->error;
    if (s->phase == PH_HEADER)
        return fail(s, SGI_ERR_TRUNCATED);
    if (s->phase < PH_MASK || s->phase > PH_DONE)
        return fail(s, SGI_ERR_STATE);
    sgi_status result = s->phase == PH_DONE ? SGI_OK : SGI_PARTIAL;
    reconstruct(s);
    if (s->info.mask_log2)
        sgi_mask_apply(&s->mm, s->mask, s->mask_got, s->info.mask_log2, s->buf,
                       (unsigned)(s->info.grid_log2 - s->info.levels + s->target));
    s->phase = PH_FINISHED;
    out->samples = s->buf;
    out->grid = sgi_level_grid(&s->info, s->target);
    out->level = s->target;
    out->info = &s->info;
    return result;
}

const char *sgi_status_str(sgi_status st)
{
    switch (st) {
    case SGI_OK: return "ok";
    case SGI_NEED_MORE: return "stream incomplete: more bytes expected";
    case SGI_PARTIAL: return "stream cut short: decoded a lower-fidelity prefix";
    case SGI_ERR_ARG: return "invalid argument (null pointer, misaligned buffer or bad level)";
    case SGI_ERR_MAGIC: return "not an sgi stream (bad magic)";
    case SGI_ERR_VERSION: return "unsupported sgi format version";
    case SGI_ERR_HEADER: return "corrupt header (field out of range)";
    case SGI_ERR_BUFFER: return "buffer too small for the requested level";
    case SGI_ERR_CRC: return "integrity check failed (CRC mismatch): stream corrupt";
    case SGI_ERR_TRAILING: return "extra bytes after the end of the stream";
    case SGI_ERR_TRUNCATED: return "stream ends inside its header";
    case SGI_ERR_STATE: return "decoder call out of order";
    case SGI_ERR_LAYER: return "corrupt layer table (a piece out of range)";
    }
    return "unknown status";
}
