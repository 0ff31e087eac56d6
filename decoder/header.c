/* header.c - the header and layer-table parsers: every field checked
 * before it is used. */
#include "sgi_decoder.h"

static sgi_status parse_fixed(const uint8_t *p, sgi_info *info)
{
    if (p[0] != SGI_MAGIC0 || p[1] != SGI_MAGIC1 || p[2] != SGI_MAGIC2)
        return SGI_ERR_MAGIC;
    info->version = p[SGI_HDR_VERSION];
    if (info->version != SGI_VERSION && info->version != SGI_VERSION_PARTS)
        return SGI_ERR_VERSION;
    info->wavelet = p[SGI_HDR_WAVELET];
    info->grid_log2 = p[SGI_HDR_GRID_LOG2];
    info->levels = p[SGI_HDR_LEVELS];
    info->layers = p[SGI_HDR_LAYERS];
    info->normal_weight_q8 = (uint16_t)sgi_get16(p + SGI_HDR_NORMAL_WEIGHT);
    info->quant_shift = (int8_t)p[SGI_HDR_QUANT_SHIFT];
    info->recon_q4 = p[SGI_HDR_RECON];
    for (int k = 0; k < 3; k++)
        info->offset_bits[k] = sgi_get32(p + SGI_HDR_OFFSET + 4 * k);
    info->scale_bits = sgi_get32(p + SGI_HDR_SCALE);
    info->crc = sgi_get32(p + SGI_HDR_CRC);
    if (info->wavelet != SGI_WAVELET_CDF97_FLAT && info->wavelet != SGI_WAVELET_BUTTERFLY)
        return SGI_ERR_HEADER;
    if (info->grid_log2 < SGI_MIN_GRID_LOG2 || info->grid_log2 > SGI_MAX_GRID_LOG2)
        return SGI_ERR_HEADER;
    if (info->levels < 1 || info->levels > SGI_MAX_LEVELS || info->levels >= info->grid_log2)
        return SGI_ERR_HEADER;
    if (info->layers < 1 || info->layers > SGI_MAX_LAYERS)
        return SGI_ERR_HEADER;
    if (info->normal_weight_q8 < SGI_MIN_NORMAL_WEIGHT ||
        info->normal_weight_q8 > SGI_MAX_NORMAL_WEIGHT)
        return SGI_ERR_HEADER;
    if (info->quant_shift < SGI_MIN_QUANT_SHIFT || info->quant_shift > SGI_MAX_QUANT_SHIFT)
        return SGI_ERR_HEADER;
    if (info->recon_q4 < SGI_MIN_RECON || info->recon_q4 > SGI_MAX_RECON)
        return SGI_ERR_HEADER;
    if (!sgi_world_floats_valid(info->offset_bits, info->scale_bits))
        return SGI_ERR_HEADER;
    return SGI_OK;
}

/* Version 4's part fields: the part within its count, a mask no finer
 * than the image. */
static sgi_status parse_parts(const uint8_t *p, sgi_info *info)
{
    info->part = (uint16_t)sgi_get16(p + SGI_HDR_PART);
    info->parts = (uint16_t)sgi_get16(p + SGI_HDR_PARTS);
    info->mask_log2 = p[SGI_HDR_MASK_LOG2];
    if (info->parts < 1 || info->parts > SGI_MAX_PARTS || info->part >= info->parts)
        return SGI_ERR_HEADER;
    if (info->mask_log2 &&
        (info->mask_log2 < SGI_MIN_MASK_LOG2 || info->mask_log2 > info->grid_log2))
        return SGI_ERR_HEADER;
    return p[SGI_HDR_RESERVED] ? SGI_ERR_HEADER : SGI_OK;
}

/* An unsigned LEB128 of at most SGI_LEB_MAX_BYTES bytes at p[*pos]. */
static sgi_status get_leb(const uint8_t *p, size_t len, size_t *pos, uint32_t *out)
{
    uint32_t v = 0;
    for (unsigned i = 0;; i++) {
        if (i == SGI_LEB_MAX_BYTES)
            return SGI_ERR_HEADER; /* longer than 4 bytes */
        if (*pos >= len)
            return SGI_NEED_MORE;
        uint8_t b = p[(*pos)++];
        v |= (uint32_t)(b & 0x7F) << (7 * i);
        if (!(b & 0x80))
            break;
    }
    *out = v; /* 4 LEB128 bytes: at most 2^28 - 1 */
    return SGI_OK;
}

sgi_status sgi_read_header(const uint8_t *p, size_t len, sgi_info *info)
{
    if (!p || !info)
        return SGI_ERR_ARG;
    if (len < SGI_HDR_FIXED_SIZE) {
        /* reject a wrong magic as soon as it shows */
        for (size_t i = 0; i < len && i < 3; i++)
            if (p[i] != (uint8_t)"SGI"[i])
                return SGI_ERR_MAGIC;
        return SGI_NEED_MORE;
    }
    sgi_status st = parse_fixed(p, info);
    if (st != SGI_OK)
        return st;
    size_t pos = SGI_HDR_FIXED_SIZE;
    info->part = 0;
    info->parts = 1;
    info->mask_log2 = 0;
    info->mask_bytes = 0;
    if (info->version == SGI_VERSION_PARTS) {
        if (len < SGI_HDR_PARTS_FIXED_SIZE)
            return SGI_NEED_MORE;
        if ((st = parse_parts(p, info)) != SGI_OK)
            return st;
        pos = SGI_HDR_PARTS_FIXED_SIZE;
    }
    for (unsigned l = 0; l <= info->levels; l++) {
        if (pos >= len)
            return SGI_NEED_MORE;
        info->nplanes[l] = p[pos++];
        if (info->nplanes[l] > SGI_MAX_PLANES)
            return SGI_ERR_HEADER;
    }
    st = get_leb(p, len, &pos, &info->payload_bytes);
    if (st != SGI_OK)
        return st;
    if (info->version == SGI_VERSION_PARTS) {
        if ((st = get_leb(p, len, &pos, &info->mask_bytes)) != SGI_OK)
            return st;
        /* a mask, when there is one, of at least one byte */
        if (info->mask_bytes > SGI_MAX_MASK_BYTES || !info->mask_bytes != !info->mask_log2)
            return SGI_ERR_HEADER;
    }
    if (len < pos + SGI_HDR_CHECK_SIZE)
        return SGI_NEED_MORE;
    /* the check covers the header with the file CRC field read as zero */
    uint32_t c = sgi_stream_crc(0, p, pos, 0);
    if ((c & 0xFFFFu) != sgi_get16(p + pos))
        return SGI_ERR_CRC;
    info->header_bytes = (uint32_t)(pos + SGI_HDR_CHECK_SIZE);
    return SGI_OK;
}

sgi_status sgi_read_layer(const uint8_t *p, size_t len, const sgi_info *info, unsigned index,
                          uint32_t left, sgi_layer *layer)
{
    if (!p || !info || !layer || index >= info->layers)
        return SGI_ERR_ARG;
    if (len < 1)
        return SGI_NEED_MORE;
    layer->first = p[0] >> 4;
    layer->last = p[0] & 15u;
    if (layer->first > layer->last || layer->last > info->levels)
        return SGI_ERR_LAYER;
    size_t pos = 1;
    uint32_t sum = 0;
    for (unsigned l = 0; l <= SGI_MAX_LEVELS; l++)
        layer->piece_bytes[l] = 0;
    for (unsigned l = layer->first; l <= layer->last; l++) {
        uint32_t v;
        sgi_status st = get_leb(p, len, &pos, &v);
        if (st == SGI_ERR_HEADER)
            return SGI_ERR_LAYER;
        if (st != SGI_OK)
            return st;
        if (info->nplanes[l] == 0 && v != 0)
            return SGI_ERR_LAYER; /* bytes for a level that codes nothing */
        layer->piece_bytes[l] = v;
        sum += v; /* at most 10 * 2^28: no overflow */
    }
    layer->table_bytes = (uint32_t)pos;
    layer->bytes = (uint32_t)pos + sum; /* checked below to lie in the payload */
    /* the layer lies inside the payload, and the last one ends it */
    if (sum > left || pos > left - sum)
        return SGI_ERR_LAYER;
    if (index + 1 == info->layers ? pos + sum != left : pos + sum == left)
        return SGI_ERR_LAYER;
    return SGI_OK;
}
