/* decoder.c - the streaming decoder: header, packets, reconstruction. */
#include "sgi_decoder.h"

#include "boundary.h"
#include "frames.h"
#include "range_coder.h"
#include "wavelet97.h"
#include "scan.h"
#include "sgi_grid.h"

enum { PH_INIT = 0, PH_HEADER, PH_PAYLOAD, PH_DONE, PH_FINISHED, PH_ERROR };

typedef struct {
    int8_t plane;
    uint8_t t;
    uint8_t done;
    uint32_t morton;
} stop_point;

typedef struct {
    int32_t *buf;
    size_t buf_bytes;
    uint8_t want_level;
    uint8_t phase;
    uint8_t target;   /* level being decoded */
    uint8_t packet;   /* current packet = level */
    int8_t error;     /* status of PH_ERROR */
    uint8_t hdr_len;
    uint8_t hdr[SGI_HDR_MAX_SIZE];
    sgi_info info;
    uint32_t crc;         /* running CRC of what came */
    uint32_t packet_used; /* bytes of the current packet taken */
    sgi_rc_dec rc;
    sgi_scan scan;
    stop_point stop[SGI_MAX_LEVELS + 1];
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
    return (d && s->phase >= PH_PAYLOAD && s->phase != PH_ERROR) ? &s->info : 0;
}

static sgi_status fail(state *s, sgi_status e)
{
    s->phase = PH_ERROR;
    s->error = (int8_t)e;
    return e;
}

static void start_packet(state *s)
{
    unsigned p = s->packet, t = s->target;
    s->packet_used = 0;
    if (p > t)
        return;
    sgi_scan_init(&s->scan, s->buf, sgi_level_grid(&s->info, t), 1u << (t - p),
                  sgi_level_grid(&s->info, p), (int)p, s->info.nplanes[p]);
    sgi_rc_dec_init(&s->rc);
}

static void save_stop(state *s)
{
    stop_point *sp = &s->stop[s->packet];
    sp->plane = s->scan.plane;
    sp->t = s->scan.t;
    sp->done = s->scan.done;
    sp->morton = s->scan.morton;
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
    for (uint32_t i = 0; i < n * n * 3u; i++)
        s->buf[i] = 0;
    for (unsigned l = 0; l <= in->levels; l++) {
        s->stop[l].plane = (int8_t)(in->nplanes[l] - 1);
        s->stop[l].done = in->nplanes[l] == 0;
    }
    s->crc = sgi_stream_crc(0, s->hdr, in->header_bytes, 0);
    s->packet = 0;
    s->phase = PH_PAYLOAD;
    start_packet(s);
    return SGI_OK;
}

typedef struct {
    sgi_rc_dec *rc;
    const uint8_t *in, *end;
} byte_source;

static int decode_symbol(void *io, sgi_ctx *ctx, const sgi_question *q)
{
    byte_source *b = (byte_source *)io;
    (void)q;
    return sgi_rc_dec_bit(b->rc, ctx, &b->in, b->end);
}

static void end_packet(state *s)
{
    if (s->packet <= s->target)
        save_stop(s);
    s->packet++;
    if (s->packet > s->info.levels) {
        s->phase = PH_DONE;
        return;
    }
    start_packet(s);
}

/* Take up to len bytes of the current packet; returns how many. */
static size_t packet_bytes(state *s, const uint8_t *data, size_t len)
{
    uint32_t left = s->info.packet_bytes[s->packet] - s->packet_used;
    size_t take = len < left ? len : left;
    s->crc = sgi_crc32(s->crc, data, take);
    if (s->packet <= s->target && !s->scan.done) {
        byte_source b = {&s->rc, data, data + take};
        sgi_scan_run(&s->scan, decode_symbol, &b);
    }
    s->packet_used += (uint32_t)take;
    if (s->packet_used == s->info.packet_bytes[s->packet])
        end_packet(s);
    return take;
}

sgi_status sgi_decoder_feed(sgi_decoder *d, const uint8_t *data, size_t len)
{
    if (!d)
        return SGI_ERR_ARG;
    state *s = st_of(d);
    if (s->phase == PH_ERROR)
        return (sgi_status)s->error;
    if (s->phase < PH_HEADER || s->phase > PH_DONE || (!data && len))
        return fail(s, SGI_ERR_STATE);
    while (len || (s->phase == PH_PAYLOAD && s->info.packet_bytes[s->packet] == s->packet_used)) {
        if (s->phase == PH_HEADER) {
            s->hdr[s->hdr_len++] = *data++;
            len--;
            sgi_status st = sgi_read_header(s->hdr, s->hdr_len, &s->info);
            if (st == SGI_OK)
                st = header_done(s);
            if (st < 0)
                return fail(s, st);
            if (st == SGI_NEED_MORE && s->hdr_len == SGI_HDR_MAX_SIZE)
                return fail(s, SGI_ERR_HEADER);
        } else if (s->phase == PH_PAYLOAD) {
            size_t took = packet_bytes(s, data, len);
            data += took;
            len -= took;
            /* verify as soon as the stream is complete, whatever follows */
            if (s->phase == PH_DONE && s->crc != s->info.crc)
                return fail(s, SGI_ERR_CRC);
        } else {
            return fail(s, SGI_ERR_TRAILING);
        }
    }
    return s->phase == PH_DONE ? SGI_OK : SGI_NEED_MORE;
}

/* ---- reconstruction --------------------------------------------------- */

static int lowest_plane(const stop_point *sp, unsigned t, uint32_t morton)
{
    if (sp->done)
        return 0;
    if (t < sp->t || (t == sp->t && morton < sp->morton))
        return sp->plane;
    return sp->plane + 1;
}

/* Turn level l's sign-magnitude values into coordinate units (frame
 * components for the detail bands); boundary copies become 0. */
static void dequantize(state *s, unsigned l)
{
    sgi_scan *sc = &s->scan;
    const sgi_info *in = &s->info;
    sgi_scan_init(sc, s->buf, sgi_level_grid(in, s->target), 1u << (s->target - l),
                  sgi_level_grid(in, l), (int)l, in->nplanes[l]);
    int depth = sgi_format_band_depth(in->levels, l);
    unsigned sh = (unsigned)(17 - in->quant_shift);
    for (unsigned t = 0; t < sc->ntrees; t++) {
        const sgi_tree *tr = &sc->tree[t];
        uint64_t step = sgi_step_q16(depth, tr->band);
        if (tr->cls)
            step = sgi_step_normal_q16((uint32_t)step, in->normal_weight_q8);
        uint32_t du = tr->f * sc->stride * 3u; /* next u in the buffer */
        for (uint32_t v = 0; v < tr->h; v++) {
            uint32_t idx = sgi_scan_index(sc, tr, 0, v);
            for (uint32_t u = 0; u < tr->w; u++, idx += du) {
                uint32_t c = (uint32_t)s->buf[idx], mag = c & SGI_SM_MAG;
                int32_t val = 0;
                if (!c)
                    continue; /* most are zero, and stay so */
                if (mag && !sgi_grid_is_copy((int)sc->m, (int)(tr->ox + tr->f * u),
                                             (int)(tr->oy + tr->f * v))) {
                    uint32_t mo = sgi_morton_part(u) | sgi_morton_part(v) << 1;
                    int pb = lowest_plane(&s->stop[l], t, mo);
                    uint64_t r2 = 2u * (uint64_t)mag + (1u << pb);
                    uint64_t a = (r2 * step + (1ull << (sh - 1))) >> sh;
                    if (a > 0x3FFFFFFF)
                        a = 0x3FFFFFFF;
                    val = (c & SGI_SM_SIGN) ? -(int32_t)a : (int32_t)a;
                }
                s->buf[idx] = val;
            }
        }
    }
}

static void reconstruct(state *s)
{
    const sgi_info *in = &s->info;
    uint32_t n = sgi_level_grid(in, s->target);
    dequantize(s, 0);
    uint32_t st0 = 1u << s->target;
    sgi_boundary_fill_copies(s->buf, n, st0, sgi_level_grid(in, 0));
    sgi_boundary_average(s->buf, n, st0, sgi_level_grid(in, 0));
    for (unsigned l = 1; l <= s->target; l++) {
        uint32_t st = 1u << (s->target - l), m = sgi_level_grid(in, l);
        dequantize(s, l);
        sgi_frames_to_xyz(s->buf, n, st, m);
        sgi_boundary_fill_copies(s->buf, n, st, m);
        sgi97_inverse_fixed(s->buf, n, st, m);
        sgi_boundary_average(s->buf, n, st, m);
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
    if (s->phase != PH_PAYLOAD && s->phase != PH_DONE)
        return fail(s, SGI_ERR_STATE);
    sgi_status result = SGI_OK;
    if (s->phase == PH_PAYLOAD) {
        if (s->packet <= s->target)
            save_stop(s);
        result = SGI_PARTIAL;
    }
    reconstruct(s);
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
    }
    return "unknown status";
}
