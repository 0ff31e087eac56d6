/* header.c - the header parser: every field checked before it is used. */
#include "sgi_decoder.h"


static sgi_status parse_fixed(const uint8_t *p, sgi_info *info)
{
    if (p[0] != SGI_MAGIC0 || p[1] != SGI_MAGIC1 || p[2] != SGI_MAGIC2)
        return SGI_ERR_MAGIC;
    info->version = p[SGI_HDR_VERSION];
    if (info->version != SGI_VERSION)
        return SGI_ERR_VERSION;
    info->wavelet = p[SGI_HDR_WAVELET];
    info->grid_log2 = p[SGI_HDR_GRID_LOG2];
    info->levels = p[SGI_HDR_LEVELS];
    info->normal_weight_q8 = (uint16_t)(p[SGI_HDR_NORMAL_WEIGHT] | p[SGI_HDR_NORMAL_WEIGHT + 1] << 8);
    info->quant_shift = (int8_t)p[SGI_HDR_QUANT_SHIFT];
    for (int k = 0; k < 3; k++)
        info->offset_bits[k] = sgi_get32(p + SGI_HDR_OFFSET + 4 * k);
    info->scale_bits = sgi_get32(p + SGI_HDR_SCALE);
    info->crc = sgi_get32(p + SGI_HDR_CRC);
    if (info->wavelet != SGI_WAVELET_CDF97_FLAT || p[SGI_HDR_FLAGS] != 0 ||
        p[SGI_HDR_RESERVED] != 0)
        return SGI_ERR_HEADER;
    if (info->grid_log2 < SGI_MIN_GRID_LOG2 || info->grid_log2 > SGI_MAX_GRID_LOG2)
        return SGI_ERR_HEADER;
    if (info->levels < 1 || info->levels > SGI_MAX_LEVELS || info->levels >= info->grid_log2)
        return SGI_ERR_HEADER;
    if (info->normal_weight_q8 < SGI_MIN_NORMAL_WEIGHT ||
        info->normal_weight_q8 > SGI_MAX_NORMAL_WEIGHT)
        return SGI_ERR_HEADER;
    if (info->quant_shift < SGI_MIN_QUANT_SHIFT || info->quant_shift > SGI_MAX_QUANT_SHIFT)
        return SGI_ERR_HEADER;
    if (!sgi_world_floats_valid(info->offset_bits, info->scale_bits))
        return SGI_ERR_HEADER;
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
    uint32_t total = 0;
    for (unsigned l = 0; l <= info->levels; l++) {
        if (pos >= len)
            return SGI_NEED_MORE;
        info->nplanes[l] = p[pos++];
        if (info->nplanes[l] > SGI_MAX_PLANES)
            return SGI_ERR_HEADER;
        uint32_t v = 0;
        for (unsigned i = 0;; i++) {
            if (i == 4)
                return SGI_ERR_HEADER; /* LEB128 longer than 4 bytes */
            if (pos >= len)
                return SGI_NEED_MORE;
            uint8_t b = p[pos++];
            v |= (uint32_t)(b & 0x7F) << (7 * i);
            if (!(b & 0x80))
                break;
        }
        if (info->nplanes[l] == 0 && v != 0)
            return SGI_ERR_HEADER;
        info->packet_bytes[l] = v; /* 4 LEB128 bytes: at most SGI_MAX_PACKET_BYTES */
        total += v;                /* at most 10 * 2^28: no overflow */
    }
    if (len < pos + SGI_HDR_CHECK_SIZE)
        return SGI_NEED_MORE;
    /* the check covers the header with the file CRC field read as zero */
    uint32_t c = sgi_stream_crc(0, p, pos, 0);
    if ((c & 0xFFFFu) != (uint32_t)(p[pos] | p[pos + 1] << 8))
        return SGI_ERR_CRC;
    info->header_bytes = (uint32_t)(pos + SGI_HDR_CHECK_SIZE);
    info->payload_bytes = total;
    return SGI_OK;
}
