/* crc32.c - nibble-table CRC-32 (64 bytes of table, where a byte table
 * takes 1 KiB: a fifteenth of the decoder's code, for some 4 instructions
 * a byte of stream on a Cortex-M4, a few thousandths of a decode), and the
 * stream's and the decoded image's checksums built on it. */
#include "sgi_decoder.h"

uint32_t sgi_crc32(uint32_t crc, const uint8_t *data, size_t len)
{
    /* the reflected polynomial 0xEDB88320 times each nibble */
    static const uint32_t t[16] = {
        0x00000000u, 0x1DB71064u, 0x3B6E20C8u, 0x26D930ACu, 0x76DC4190u, 0x6B6B51F4u,
        0x4DB26158u, 0x5005713Cu, 0xEDB88320u, 0xF00F9344u, 0xD6D6A3E8u, 0xCB61B38Cu,
        0x9B64C2B0u, 0x86D3D2D4u, 0xA00AE278u, 0xBDBDF21Cu};
    crc = ~crc;
    while (len--) {
        crc ^= *data++;
        crc = (crc >> 4) ^ t[crc & 15u];
        crc = (crc >> 4) ^ t[crc & 15u];
    }
    return ~crc;
}

uint32_t sgi_stream_crc(uint32_t crc, const uint8_t *data, size_t len, size_t offset)
{
    /* the CRC field, as far as it falls in this piece, counts as zeros */
    static const uint8_t zero[4] = {0, 0, 0, 0};
    const size_t lo = SGI_HDR_CRC, hi = SGI_HDR_CRC + 4;
    if (len == 0 || offset >= hi || offset + len <= lo)
        return sgi_crc32(crc, data, len);
    size_t a = offset < lo ? lo - offset : 0, b = hi - offset < len ? hi - offset : len;
    crc = sgi_crc32(crc, data, a);
    crc = sgi_crc32(crc, zero, b - a);
    return sgi_crc32(crc, data + b, len - b);
}

uint32_t sgi_image_checksum(const sgi_image *img)
{
    uint32_t c = 0, count = img->grid * img->grid * 3u;
    for (uint32_t i = 0; i < count; i++) {
        uint8_t le[4];
        sgi_put32(le, (uint32_t)img->samples[i]);
        c = sgi_crc32(c, le, 4);
    }
    return c;
}
