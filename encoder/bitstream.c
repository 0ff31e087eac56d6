/* bitstream.c - the .sgi writer (the layout is in docs/FORMAT.md). */
#include "bitstream.h"

#include <stdlib.h>
#include <string.h>

#include "sgi_decoder.h"

static uint32_t float_bits(float f)
{
    uint32_t u;
    memcpy(&u, &f, sizeof u);
    return u;
}

static size_t leb_bytes(size_t v)
{
    size_t n = 1;
    while (v >= 0x80) {
        v >>= 7;
        n++;
    }
    return n;
}

static uint8_t *put_leb(uint8_t *out, size_t v)
{
    do {
        uint8_t b = v & 0x7F;
        v >>= 7;
        *out++ = (uint8_t)(b | (v ? 0x80 : 0));
    } while (v);
    return out;
}

size_t sgi_header_bytes(int npackets, size_t payload)
{
    return SGI_HDR_FIXED_SIZE + (size_t)npackets + leb_bytes(payload) + SGI_HDR_CHECK_SIZE;
}

/* the levels with bytes in a layer: first .. last (0 .. 0 when none) */
static void layer_span(int np, const size_t *from, const size_t *to, int *first, int *last)
{
    *first = -1;
    *last = 0;
    for (int p = 0; p < np; p++)
        if (to[p] > from[p]) {
            if (*first < 0)
                *first = p;
            *last = p;
        }
    if (*first < 0)
        *first = 0;
}

size_t sgi_layer_table_bytes(int np, const size_t *from, const size_t *to)
{
    int first, last;
    layer_span(np, from, to, &first, &last);
    size_t n = 1;
    for (int p = first; p <= last; p++)
        n += leb_bytes(to[p] - from[p]);
    return n;
}

const size_t *sgi_layout_below(const sgi_layout *lo, int j)
{
    static const size_t none[SGI_MAX_LEVELS + 1];
    return j ? lo->cut[j - 1] : none;
}

size_t sgi_tables_bytes(const sgi_layout *lo, int layers)
{
    size_t n = 0;
    for (int j = 0; j < layers; j++)
        n += sgi_layer_table_bytes(lo->npackets, sgi_layout_below(lo, j), lo->cut[j]);
    return n;
}

size_t sgi_layers_bytes(const sgi_layout *lo, int layers)
{
    size_t n = sgi_tables_bytes(lo, layers);
    const size_t *cut = sgi_layout_below(lo, layers);
    for (int p = 0; p < lo->npackets; p++)
        n += cut[p];
    return n;
}

static uint8_t *put_header(uint8_t *out, const sgi_stream_params *sp, const sgi_packet *pk,
                           const sgi_layout *lo, size_t payload)
{
    out[0] = SGI_MAGIC0;
    out[1] = SGI_MAGIC1;
    out[2] = SGI_MAGIC2;
    out[SGI_HDR_VERSION] = SGI_VERSION;
    out[SGI_HDR_WAVELET] = (uint8_t)sp->wavelet;
    out[SGI_HDR_GRID_LOG2] = (uint8_t)sp->grid_log2;
    out[SGI_HDR_LEVELS] = (uint8_t)sp->levels;
    out[SGI_HDR_LAYERS] = (uint8_t)lo->nlayers;
    sgi_put16(out + SGI_HDR_NORMAL_WEIGHT, sp->normal_weight_q8);
    out[SGI_HDR_QUANT_SHIFT] = (uint8_t)(int8_t)sp->quant_shift;
    out[SGI_HDR_RECON] = (uint8_t)sp->recon_q4;
    for (int k = 0; k < 3; k++)
        sgi_put32(out + SGI_HDR_OFFSET + 4 * k, float_bits(sp->offset[k]));
    sgi_put32(out + SGI_HDR_SCALE, float_bits(sp->scale));
    uint8_t *w = out + SGI_HDR_FIXED_SIZE;
    const size_t *all = lo->cut[lo->nlayers - 1];
    for (int p = 0; p < lo->npackets; p++)
        *w++ = (uint8_t)(all[p] ? pk[p].nplanes : 0);
    w = put_leb(w, payload);
    /* header check: low half of the CRC of the header so far (CRC field 0) */
    uint32_t hc = sgi_crc32(0, out, (size_t)(w - out)) & 0xFFFFu;
    sgi_put16(w, hc);
    return w + SGI_HDR_CHECK_SIZE;
}

static uint8_t *put_layer(uint8_t *w, const sgi_packet *pk, const sgi_layout *lo, int j)
{
    const size_t *from = sgi_layout_below(lo, j), *to = lo->cut[j];
    int first, last;
    layer_span(lo->npackets, from, to, &first, &last);
    *w++ = (uint8_t)(first << 4 | last);
    for (int p = first; p <= last; p++)
        w = put_leb(w, to[p] - from[p]);
    for (int p = first; p <= last; p++)
        if (to[p] > from[p]) { /* a packet of no bytes may have no buffer */
            memcpy(w, pk[p].bytes + from[p], to[p] - from[p]);
            w += to[p] - from[p];
        }
    return w;
}

uint8_t *sgi_write_stream(const sgi_stream_params *sp, const sgi_packet *pk, const sgi_layout *lo,
                          size_t *len)
{
    size_t payload = sgi_layers_bytes(lo, lo->nlayers);
    size_t total = sgi_header_bytes(lo->npackets, payload) + payload;
    uint8_t *out = calloc(total, 1);
    if (!out)
        return NULL;
    uint8_t *w = put_header(out, sp, pk, lo, payload);
    for (int j = 0; j < lo->nlayers; j++)
        w = put_layer(w, pk, lo, j);
    sgi_put32(out + SGI_HDR_CRC, sgi_crc32(0, out, total));
    *len = total;
    return out;
}

size_t sgi_part_overhead(size_t mask_len)
{
    return SGI_HDR_PARTS_FIXED_SIZE - SGI_HDR_FIXED_SIZE + leb_bytes(mask_len) + mask_len;
}

uint8_t *sgi_write_part(const uint8_t *v3, size_t len, unsigned part, unsigned parts,
                        unsigned mask_log2, const uint8_t *mask, size_t mask_len, size_t *out_len)
{
    sgi_info in;
    if (sgi_read_header(v3, len, &in) != SGI_OK || in.version != SGI_VERSION ||
        in.header_bytes + (size_t)in.payload_bytes != len)
        return NULL;
    size_t planes = (size_t)in.levels + 1, total = len + sgi_part_overhead(mask_len);
    uint8_t *out = calloc(total, 1), *w = out;
    if (!out)
        return NULL;
    memcpy(w, v3, SGI_HDR_FIXED_SIZE);
    w[SGI_HDR_VERSION] = SGI_VERSION_PARTS;
    sgi_put32(w + SGI_HDR_CRC, 0);
    sgi_put16(w + SGI_HDR_PART, part);
    sgi_put16(w + SGI_HDR_PARTS, parts);
    w[SGI_HDR_MASK_LOG2] = (uint8_t)mask_log2;
    w += SGI_HDR_PARTS_FIXED_SIZE;
    memcpy(w, v3 + SGI_HDR_FIXED_SIZE, planes);
    w = put_leb(put_leb(w + planes, in.payload_bytes), mask_len);
    sgi_put16(w, sgi_crc32(0, out, (size_t)(w - out)) & 0xFFFFu);
    w += SGI_HDR_CHECK_SIZE;
    if (mask_len)
        memcpy(w, mask, mask_len);
    memcpy(w + mask_len, v3 + in.header_bytes, in.payload_bytes);
    sgi_put32(out + SGI_HDR_CRC, sgi_crc32(0, out, total));
    *out_len = total;
    return out;
}
