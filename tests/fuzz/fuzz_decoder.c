/*
 * fuzz_decoder - libFuzzer harness for the decoder.
 *
 * Each input is decoded twice into a guarded fixed buffer: once in one
 * piece, once in chunks whose sizes come from the input; a file of several
 * parts (version 4) part after part in the same buffer.  Most inputs get
 * room for 17x17, one in eight (by a hash of the input's length) room for
 * 65x65; a larger stream decodes its finest level that fits.  A 65x65
 * reconstruction under ASan costs about 15 times a 17x17 one, so the small
 * buffers keep the fuzzer fast and the large ones keep the deep levels in
 * reach.  Both runs must agree,
 * and the guard zones must be untouched.  ASan and UBSan catch the rest.
 * Inputs whose last byte is odd get their checksums recomputed first, so
 * that mutations reach the payload decoder and the reconstruction instead
 * of stopping at the CRC.
 */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "sgi_decoder.h"

#define GRID 65
#define SMALL_GRID 17
#define GUARD 64

static int32_t mem[2][GUARD + GRID * GRID * 3 + GUARD];

/* the buffer's grid for an input of this length */
static uint32_t grid_for(size_t size)
{
    return ((uint32_t)size * 2654435761u) >> 29 == 0 ? GRID : SMALL_GRID;
}

/* one part from data[*off ..], fed as `chunked` says; *more: a part of
 * several, not the last */
static sgi_status run_part(const uint8_t *data, size_t size, size_t *off, int32_t *m, uint32_t g,
                           int chunked, int *more)
{
    sgi_image img;
    sgi_decoder d;
    sgi_status st = sgi_decoder_init(&d, m + GUARD, SGI_DECODER_BUFFER_SIZE(g), SGI_LEVEL_FIT);
    size_t step = size ? 1 + data[0] % 61 : 1;
    while (st == SGI_OK || st == SGI_NEED_MORE) {
        size_t c = chunked ? step : size - *off, used;
        if (c > size - *off)
            c = size - *off;
        st = sgi_decoder_feed_part(&d, data + *off, c, &used);
        *off += used;
        if (st == SGI_OK || *off == size)
            break;
    }
    if (st >= 0)
        st = sgi_decoder_finish(&d, &img);
    *more = st == SGI_OK && img.info->part + 1u < img.info->parts;
    return st;
}

static sgi_status run(const uint8_t *data, size_t size, int32_t *m, int chunked)
{
    uint32_t g = grid_for(size), cells = g * g * 3;
    for (int i = 0; i < GUARD; i++)
        m[i] = m[GUARD + cells + i] = 0x5A5A5A5A;
    size_t off = 0;
    sgi_status st;
    int more;
    /* parts one after another, while each is whole and says more follow */
    do {
        st = run_part(data, size, &off, m, g, chunked, &more);
    } while (more && off < size);
    for (int i = 0; i < GUARD; i++)
        if (m[i] != 0x5A5A5A5A || m[GUARD + cells + i] != 0x5A5A5A5A)
            abort(); /* wrote outside its buffer */
    return st;
}

static uint8_t sealed[1 << 16];

/* recompute the header check and the file CRC of a stream-like input */
static const uint8_t *reseal(const uint8_t *data, size_t size)
{
    if (size < SGI_HDR_FIXED_SIZE || size > sizeof sealed || !(data[size - 1] & 1))
        return data;
    memcpy(sealed, data, size);
    memset(sealed + SGI_HDR_CRC, 0, 4);
    int parts = sealed[SGI_HDR_VERSION] == SGI_VERSION_PARTS;
    size_t h = parts ? SGI_HDR_PARTS_FIXED_SIZE : SGI_HDR_FIXED_SIZE;
    unsigned levels = sealed[SGI_HDR_LEVELS] <= SGI_MAX_LEVELS ? sealed[SGI_HDR_LEVELS] : 0;
    h += levels + 1u; /* plane counts, then the payload length (and the mask's) */
    for (int k = 0; k < 1 + parts; k++) {
        while (h < size && (sealed[h] & 0x80))
            h++;
        h++;
    }
    if (h + 2 <= size) {
        uint32_t hc = sgi_crc32(0, sealed, h) & 0xFFFFu;
        sealed[h] = (uint8_t)hc;
        sealed[h + 1] = (uint8_t)(hc >> 8);
    }
    /* the CRC of the first part (of a file of several: of that part alone) */
    sgi_info in;
    size_t n = size;
    if (sgi_read_header(sealed, size, &in) == SGI_OK &&
        (uint64_t)in.header_bytes + in.mask_bytes + in.payload_bytes <= size)
        n = (size_t)in.header_bytes + in.mask_bytes + in.payload_bytes;
    uint32_t c = sgi_crc32(0, sealed, n);
    for (int i = 0; i < 4; i++)
        sealed[SGI_HDR_CRC + i] = (uint8_t)(c >> (8 * i));
    return sealed;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    data = reseal(data, size);
    sgi_status a = run(data, size, mem[0], 0);
    sgi_status b = run(data, size, mem[1], 1);
    if (a != b)
        abort(); /* chunking changed the outcome */
    if (a >= 0 && memcmp(mem[0], mem[1], sizeof mem[0]) != 0)
        abort(); /* chunking changed the image */
    return 0;
}
