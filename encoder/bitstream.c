/* bitstream.c - the .sgi writer (the layout is in docs/FORMAT.md). */
#include "bitstream.h"

#include <stdlib.h>
#include <string.h>

#include "sgi_decoder.h"
#include "rate.h"
#include "sgi_format.h"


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

size_t sgi_header_bytes(int npackets, const size_t *len)
{
    size_t h = SGI_HDR_FIXED_SIZE + SGI_HDR_CHECK_SIZE;
    for (int p = 0; p < npackets; p++)
        h += 1 + leb_bytes(len[p]);
    return h;
}

uint8_t *sgi_write_stream(const sgi_stream_params *sp, const sgi_packet *pk, const size_t *keep,
                          size_t *len)
{
    int np = sp->levels + 1;
    size_t hdr = sgi_header_bytes(np, keep), total = hdr;
    for (int p = 0; p < np; p++)
        total += keep[p];
    uint8_t *out = calloc(total, 1);
    if (!out)
        return NULL;
    out[0] = SGI_MAGIC0;
    out[1] = SGI_MAGIC1;
    out[2] = SGI_MAGIC2;
    out[SGI_HDR_VERSION] = SGI_VERSION;
    out[SGI_HDR_WAVELET] = SGI_WAVELET_CDF97_FLAT;
    out[SGI_HDR_GRID_LOG2] = (uint8_t)sp->grid_log2;
    out[SGI_HDR_LEVELS] = (uint8_t)sp->levels;
    out[SGI_HDR_NORMAL_WEIGHT] = (uint8_t)sp->normal_weight_q8;
    out[SGI_HDR_NORMAL_WEIGHT + 1] = (uint8_t)(sp->normal_weight_q8 >> 8);
    out[SGI_HDR_QUANT_SHIFT] = (uint8_t)(int8_t)sp->quant_shift;
    for (int k = 0; k < 3; k++)
        sgi_put32(out + SGI_HDR_OFFSET + 4 * k, float_bits(sp->offset[k]));
    sgi_put32(out + SGI_HDR_SCALE, float_bits(sp->scale));
    size_t pos = SGI_HDR_FIXED_SIZE;
    for (int p = 0; p < np; p++) {
        out[pos++] = (uint8_t)(keep[p] ? pk[p].nplanes : 0);
        size_t v = keep[p];
        do {
            uint8_t b = v & 0x7F;
            v >>= 7;
            out[pos++] = (uint8_t)(b | (v ? 0x80 : 0));
        } while (v);
    }
    /* header check: low half of the CRC of the header so far (CRC field 0) */
    uint32_t hc = sgi_crc32(0, out, pos) & 0xFFFFu;
    out[pos++] = (uint8_t)hc;
    out[pos++] = (uint8_t)(hc >> 8);
    for (int p = 0; p < np; p++) {
        memcpy(out + pos, pk[p].bytes, keep[p]);
        pos += keep[p];
    }
    sgi_put32(out + SGI_HDR_CRC, sgi_crc32(0, out, total));
    *len = total;
    return out;
}
