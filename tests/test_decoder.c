/* test_decoder - the decoder in fixed, guarded memory: streaming, prefixes,
 * coarse levels, its memory budget, and hostile input. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <math.h>
#include <pthread.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "helpers.h"
#include "stream_layout.h"
#include "sgi_decoder.h"

#if defined(__SANITIZE_ADDRESS__)
#define UNDER_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define UNDER_ASAN 1
#endif
#endif

static uint8_t *stream;
static size_t stream_len;
static gim ref;

static unsigned wavelet; /* of the stream every test of a group takes */

static int setup(void **state)
{
    (void)state;
    stream = th_encode_shape_with(GIM_BLOB, 129, 6000, 4, wavelet, &stream_len);
    ref = th_shape(GIM_BLOB, 129);
    return 0;
}

static int teardown(void **state)
{
    (void)state;
    free(stream);
    gim_free(&ref);
    return 0;
}

static int same_image(const gim *a, const gim *b)
{
    return a->n == b->n && !memcmp(a->xyz, b->xyz, (size_t)a->n * a->n * 3 * sizeof(float));
}

static void decodes_in_exact_guarded_memory(void **state)
{
    (void)state;
    th_decode_result r = th_decode(stream, stream_len, SGI_LEVEL_FINEST, 0, 0);
    assert_int_equal(r.status, SGI_OK);
    assert_true(r.guards_intact);
    assert_int_equal(r.grid, 129);
    double psnr = gim_psnr(&ref, &r.image, 1);
    print_message("6000-byte blob 129x129: %.2f dB\n", psnr);
    assert_true(psnr > 60);
    th_result_free(&r);
}

static void any_chunking_same_result(void **state)
{
    (void)state;
    th_decode_result whole = th_decode(stream, stream_len, SGI_LEVEL_FINEST, 0, 0);
    long chunks[] = {1, 2, 7, 31, 4096, -1};
    for (size_t i = 0; i < sizeof chunks / sizeof *chunks; i++) {
        th_decode_result r = th_decode(stream, stream_len, SGI_LEVEL_FINEST, 0, chunks[i]);
        assert_int_equal(r.status, SGI_OK);
        assert_true(r.guards_intact);
        assert_true(same_image(&whole.image, &r.image));
        th_result_free(&r);
    }
    th_result_free(&whole);
}

/* Every prefix that keeps the header decodes to a valid, lower-fidelity
 * shape; a longer prefix is never much worse. */
static void prefixes_decode(void **state)
{
    (void)state;
    sgi_info info;
    assert_int_equal(sgi_read_header(stream, stream_len, &info), SGI_OK);
    double last = -1;
    for (size_t k = info.header_bytes; k < stream_len; k += (stream_len - info.header_bytes) / 7) {
        th_decode_result r = th_decode(stream, k, SGI_LEVEL_FINEST, 0, 13);
        assert_int_equal(r.status, SGI_PARTIAL);
        assert_true(r.guards_intact);
        double p = gim_psnr(&ref, &r.image, 1);
        /* once the first layer is in, a lower-fidelity blob and not
         * something else: every sample near the blob's surface (radii
         * 0.64 .. 1.36) */
        uint32_t end[SGI_MAX_LAYERS];
        assert_true(th_layout(stream, (uint32_t)stream_len, end, NULL) == info.layers);
        size_t coarse = end[0];
        for (size_t i = 0; k >= coarse && i < (size_t)r.image.n * r.image.n; i++) {
            const float *v = r.image.xyz + 3 * i;
            double rad = sqrt((double)v[0] * v[0] + (double)v[1] * v[1] + (double)v[2] * v[2]);
            assert_true(rad > 0.3 && rad < 1.8);
        }
        assert_true(p > last - 0.5);
        last = p;
        th_result_free(&r);
    }
    th_decode_result full = th_decode(stream, stream_len, SGI_LEVEL_FINEST, 0, 0);
    assert_true(gim_psnr(&ref, &full.image, 1) > last);
    th_result_free(&full);
    /* a prefix inside the header decodes nothing, and says so */
    th_decode_result h = th_decode(stream, info.header_bytes - 1, SGI_LEVEL_FINEST, 0, 0);
    assert_int_equal(h.status, SGI_ERR_TRUNCATED);
    assert_true(h.guards_intact);
}

/* A coarser level needs only its own memory, and is a coarse shape. */
static void coarse_levels(void **state)
{
    (void)state;
    sgi_info info;
    assert_int_equal(sgi_read_header(stream, stream_len, &info), SGI_OK);
    for (unsigned l = 0; l <= info.levels; l++) {
        uint32_t g = sgi_level_grid(&info, l);
        th_decode_result r = th_decode(stream, stream_len, l, g, 0);
        assert_int_equal(r.status, SGI_OK);
        assert_true(r.guards_intact);
        assert_int_equal(r.grid, g);
        assert_int_equal(r.level, l);
        double p = gim_psnr(&ref, &r.image, (int)((ref.n - 1) / (g - 1)));
        print_message("level %u (%ux%u): %.2f dB against the reference samples\n", l, g, g, p);
        assert_true(p > 25);
        th_result_free(&r);
        /* one byte short of that level's buffer: refused */
        sgi_decoder d;
        static int32_t small[17 * 17 * 3];
        size_t need = SGI_DECODER_BUFFER_SIZE(g);
        void *mem = need - 4 <= sizeof small ? (void *)small : malloc(need);
        assert_int_equal(sgi_decoder_init(&d, mem, need - 4, l), SGI_OK);
        assert_int_equal(sgi_decoder_feed(&d, stream, stream_len), SGI_ERR_BUFFER);
        if (mem != small)
            free(mem);
    }
}

/* SGI_LEVEL_FIT picks the finest level that fits the buffer. */
static void level_fit(void **state)
{
    (void)state;
    sgi_info info;
    sgi_read_header(stream, stream_len, &info);
    uint32_t g = sgi_level_grid(&info, info.levels - 1);
    size_t size = SGI_DECODER_BUFFER_SIZE(g) + SGI_DECODER_BUFFER_SIZE(g) / 2;
    th_decode_result r = th_decode(stream, stream_len, SGI_LEVEL_FIT,
                                   (uint32_t)sqrt((double)size / 12), 0);
    assert_int_equal(r.status, SGI_OK);
    assert_int_equal(r.grid, g);
    assert_true(r.guards_intact);
    th_result_free(&r);
}

/* ---- memory budget: buffer + at most 16 KiB of state and stack ---------- */
#define STACK_SIZE (256 * 1024)
#define PAINT 0xCD

typedef struct {
    int decode;
    sgi_status st;
} job;

static void *run(void *arg)
{
    job *j = arg;
    if (j->decode) {
        /* state and buffer off the stack: only the calls' own stack counts */
        static int32_t buf[129 * 129 * 3];
        static sgi_decoder d;
        static sgi_image img;
        sgi_decoder_init(&d, buf, sizeof buf, SGI_LEVEL_FINEST);
        for (size_t off = 0; off < stream_len; off += 100)
            sgi_decoder_feed(&d, stream + off, stream_len - off < 100 ? stream_len - off : 100);
        j->st = sgi_decoder_finish(&d, &img);
    }
    return NULL;
}

/* stack bytes a job used, measured on a painted stack */
static size_t stack_used(int decode)
{
    uint8_t *mem = aligned_alloc(4096, STACK_SIZE);
    memset(mem, PAINT, STACK_SIZE);
    pthread_attr_t a;
    pthread_attr_init(&a);
    pthread_attr_setstack(&a, mem, STACK_SIZE);
    job j = {decode, SGI_ERR_STATE};
    pthread_t t;
    assert_int_equal(pthread_create(&t, &a, run, &j), 0);
    pthread_join(t, NULL);
    pthread_attr_destroy(&a);
    size_t untouched = 0;
    while (untouched < STACK_SIZE && mem[untouched] == PAINT)
        untouched++;
    free(mem);
    if (decode)
        assert_int_equal(j.st, SGI_OK);
    return STACK_SIZE - untouched;
}

static void memory_budget(void **state)
{
    (void)state;
#ifdef UNDER_ASAN
    skip(); /* sanitizer red zones inflate the stack */
#else
    size_t used = stack_used(1) - stack_used(0);
    print_message("state %zu bytes, stack %zu bytes (budget %u), total %zu of 16384\n",
                  sizeof(sgi_decoder), used, SGI_DECODER_STACK_BYTES, sizeof(sgi_decoder) + used);
    assert_true(used <= SGI_DECODER_STACK_BYTES);
    assert_true(sizeof(sgi_decoder) + SGI_DECODER_STACK_BYTES <= 16384);
#endif
}

/* ---- hostile input ---------------------------------------------------- */

static sgi_status decode_status(const uint8_t *s, size_t len)
{
    th_decode_result r = th_decode(s, len, SGI_LEVEL_FINEST, 129, 0);
    assert_true(r.guards_intact);
    sgi_status st = r.status;
    th_result_free(&r);
    return st;
}

/* recompute both checks after an edit */
static void reseal(uint8_t *s, size_t len)
{
    memset(s + SGI_HDR_CRC, 0, 4);
    size_t h = SGI_HDR_FIXED_SIZE;
    if (s[SGI_HDR_LEVELS] <= SGI_MAX_LEVELS) {
        h += s[SGI_HDR_LEVELS] + 1u; /* plane counts */
        while (h < len && (s[h] & 0x80))
            h++;
        h++; /* payload length */
        if (h + 2 <= len) {
            uint32_t hc = sgi_crc32(0, s, h) & 0xFFFFu;
            s[h] = (uint8_t)hc;
            s[h + 1] = (uint8_t)(hc >> 8);
        }
    }
    uint32_t c = sgi_crc32(0, s, len);
    for (int i = 0; i < 4; i++)
        s[SGI_HDR_CRC + i] = (uint8_t)(c >> (8 * i));
}

/* header status after writing `value` (little-endian, `width` bytes) at `at`
 * and resealing both checks */
static sgi_status header_with(uint8_t *s, size_t at, int width, uint32_t value)
{
    memcpy(s, stream, stream_len);
    for (int i = 0; i < width; i++)
        s[at + i] = (uint8_t)(value >> (8 * i));
    reseal(s, stream_len);
    sgi_info info;
    return sgi_read_header(s, stream_len, &info);
}

/* Every header field at and just past each of its bounds: the bound is
 * accepted, the value past it refused. */
static void header_field_bounds(void **state)
{
    (void)state;
    uint8_t *s = malloc(stream_len + 16);
    const size_t P = SGI_HDR_FIXED_SIZE; /* level 0's plane count */
    struct {
        size_t at;
        int width;
        uint32_t value;
        sgi_status expect;
    } cases[] = {
        {SGI_HDR_MAGIC, 1, 'X', SGI_ERR_MAGIC},
        {SGI_HDR_VERSION, 1, 0, SGI_ERR_VERSION},
        {SGI_HDR_VERSION, 1, 1, SGI_ERR_VERSION}, /* single-packet streams, before layers */
        {SGI_HDR_VERSION, 1, 2, SGI_ERR_VERSION}, /* one walk a plane */
        {SGI_HDR_VERSION, 1, 5, SGI_ERR_VERSION}, /* 4: parts (test_parts.c) */
        {SGI_HDR_WAVELET, 1, 0, SGI_ERR_HEADER},
        {SGI_HDR_WAVELET, 1, SGI_WAVELET_CDF97_FLAT, SGI_OK},
        {SGI_HDR_WAVELET, 1, SGI_WAVELET_BUTTERFLY, SGI_OK},
        {SGI_HDR_WAVELET, 1, 3, SGI_ERR_HEADER},
        {SGI_HDR_GRID_LOG2, 1, 1, SGI_ERR_HEADER},
        {SGI_HDR_GRID_LOG2, 1, 10, SGI_OK},
        {SGI_HDR_GRID_LOG2, 1, 11, SGI_ERR_HEADER},
        {SGI_HDR_LEVELS, 1, 0, SGI_ERR_HEADER},
        {SGI_HDR_LEVELS, 1, 7, SGI_ERR_HEADER}, /* = grid_log2 of the 129 x 129 stream */
        {SGI_HDR_LAYERS, 1, 0, SGI_ERR_HEADER},
        {SGI_HDR_LAYERS, 1, 1, SGI_OK}, /* the header alone: the layer tables disagree later */
        {SGI_HDR_LAYERS, 1, SGI_MAX_LAYERS, SGI_OK},
        {SGI_HDR_LAYERS, 1, SGI_MAX_LAYERS + 1, SGI_ERR_HEADER},
        {SGI_HDR_NORMAL_WEIGHT, 2, SGI_MIN_NORMAL_WEIGHT - 1, SGI_ERR_HEADER},
        {SGI_HDR_NORMAL_WEIGHT, 2, SGI_MIN_NORMAL_WEIGHT, SGI_OK},
        {SGI_HDR_NORMAL_WEIGHT, 2, SGI_MAX_NORMAL_WEIGHT, SGI_OK},
        {SGI_HDR_NORMAL_WEIGHT, 2, SGI_MAX_NORMAL_WEIGHT + 1, SGI_ERR_HEADER},
        {SGI_HDR_QUANT_SHIFT, 1, (uint8_t)(SGI_MIN_QUANT_SHIFT - 1), SGI_ERR_HEADER},
        {SGI_HDR_QUANT_SHIFT, 1, (uint8_t)SGI_MIN_QUANT_SHIFT, SGI_OK},
        {SGI_HDR_QUANT_SHIFT, 1, SGI_MAX_QUANT_SHIFT, SGI_OK},
        {SGI_HDR_QUANT_SHIFT, 1, SGI_MAX_QUANT_SHIFT + 1, SGI_ERR_HEADER},
        {SGI_HDR_RECON, 1, SGI_MIN_RECON - 1, SGI_ERR_HEADER},
        {SGI_HDR_RECON, 1, SGI_MIN_RECON, SGI_OK},
        {SGI_HDR_RECON, 1, SGI_MAX_RECON, SGI_OK},
        {SGI_HDR_RECON, 1, SGI_MAX_RECON + 1, SGI_ERR_HEADER},
        /* the world floats, by their bits */
        {SGI_HDR_OFFSET, 4, 0x7FC00000u, SGI_ERR_HEADER},     /* NaN */
        {SGI_HDR_OFFSET + 4, 4, 0x7F800000u, SGI_ERR_HEADER}, /* +Inf */
        {SGI_HDR_OFFSET + 8, 4, 0xFF800000u, SGI_ERR_HEADER}, /* -Inf */
        {SGI_HDR_OFFSET, 4, 0x7E800000u, SGI_ERR_HEADER},     /* 2^126 */
        {SGI_HDR_OFFSET, 4, 0xFE7FFFFFu, SGI_OK},             /* just above -2^126 */
        {SGI_HDR_OFFSET, 4, 0x00000001u, SGI_OK},             /* subnormal */
        {SGI_HDR_OFFSET, 4, 0x80000000u, SGI_OK},             /* -0 */
        {SGI_HDR_SCALE, 4, 0x00000000u, SGI_ERR_HEADER},      /* 0 */
        {SGI_HDR_SCALE, 4, 0x00000001u, SGI_ERR_HEADER},      /* subnormal */
        {SGI_HDR_SCALE, 4, 0x00800000u, SGI_OK},              /* smallest normal */
        {SGI_HDR_SCALE, 4, 0xBF800000u, SGI_ERR_HEADER},      /* -1 */
        {SGI_HDR_SCALE, 4, 0x7FC00000u, SGI_ERR_HEADER},      /* NaN */
        {SGI_HDR_SCALE, 4, 0x7F800000u, SGI_ERR_HEADER},      /* +Inf */
        {SGI_HDR_SCALE, 4, 0x6EFFFFFFu, SGI_OK},              /* just below 2^95 */
        {SGI_HDR_SCALE, 4, 0x6F000000u, SGI_ERR_HEADER},      /* 2^95 */
        /* level 0's bit planes */
        {P, 1, SGI_MAX_PLANES, SGI_OK},
        {P, 1, SGI_MAX_PLANES + 1, SGI_ERR_HEADER},
    };
    for (size_t i = 0; i < sizeof cases / sizeof *cases; i++) {
        sgi_status st = header_with(s, cases[i].at, cases[i].width, cases[i].value);
        if (st != cases[i].expect)
            fail_msg("header byte %zu = 0x%x: status %d, want %d", cases[i].at, cases[i].value, st,
                     cases[i].expect);
    }
    /* a stream whose scale is NaN no longer decodes at all */
    header_with(s, SGI_HDR_SCALE, 4, 0x7FC00000u);
    assert_int_equal(decode_status(s, stream_len), SGI_ERR_HEADER);
    /* zero bit planes with bytes: level 0 keeps its pieces, loses its planes */
    memcpy(s, stream, stream_len);
    assert_true(s[P] > 0);
    s[P] = 0;
    reseal(s, stream_len);
    sgi_info info;
    assert_int_equal(sgi_read_header(s, stream_len, &info), SGI_OK);
    assert_int_equal(decode_status(s, stream_len), SGI_ERR_LAYER);
    /* the payload length: four LEB128 bytes hold at most 2^28 - 1, a fifth
     * is refused */
    uint8_t h[SGI_HDR_MAX_SIZE + 8];
    memcpy(h, stream, SGI_HDR_FIXED_SIZE);
    h[SGI_HDR_LEVELS] = 1;
    size_t at = SGI_HDR_FIXED_SIZE;
    const uint8_t longest[] = {1, 1, 0xFF, 0xFF, 0xFF, 0x7F};
    memcpy(h + at, longest, sizeof longest);
    at += sizeof longest;
    memset(h + SGI_HDR_CRC, 0, 4);
    uint32_t hc = sgi_crc32(0, h, at) & 0xFFFFu;
    h[at] = (uint8_t)hc, h[at + 1] = (uint8_t)(hc >> 8);
    assert_int_equal(sgi_read_header(h, at + 2, &info), SGI_OK);
    assert_int_equal(info.payload_bytes, SGI_MAX_PAYLOAD_BYTES);
    const uint8_t too_long[] = {1, 1, 0xFF, 0xFF, 0xFF, 0xFF, 0x01};
    memcpy(h + SGI_HDR_FIXED_SIZE, too_long, sizeof too_long);
    assert_int_equal(sgi_read_header(h, sizeof h, &info), SGI_ERR_HEADER);
    /* levels against the grid, each header well formed: a 9 x 9 image (k 3)
     * takes 1 or 2 levels, not 3 */
    for (unsigned levels = 1; levels <= 3; levels++) {
        memcpy(h, stream, SGI_HDR_FIXED_SIZE);
        h[SGI_HDR_GRID_LOG2] = 3;
        h[SGI_HDR_LEVELS] = (uint8_t)levels;
        memset(h + SGI_HDR_CRC, 0, 4);
        at = SGI_HDR_FIXED_SIZE;
        for (unsigned l = 0; l <= levels; l++)
            h[at++] = 0; /* no planes */
        h[at++] = 0;     /* no payload */
        hc = sgi_crc32(0, h, at) & 0xFFFFu;
        h[at] = (uint8_t)hc, h[at + 1] = (uint8_t)(hc >> 8);
        assert_int_equal(sgi_read_header(h, at + 2, &info), levels < 3 ? SGI_OK : SGI_ERR_HEADER);
    }
    free(s);
}

static void bad_headers(void **state)
{
    (void)state;
    uint8_t *s = malloc(stream_len + 16);
    /* a damaged header is caught by its own check, even in a prefix */
    memcpy(s, stream, stream_len);
    s[SGI_HDR_FIXED_SIZE + 1] ^= 1;
    assert_int_equal(decode_status(s, stream_len / 2), SGI_ERR_CRC);
    /* trailing bytes */
    memcpy(s, stream, stream_len);
    s[stream_len] = 0;
    assert_int_equal(decode_status(s, stream_len + 1), SGI_ERR_TRAILING);
    free(s);
}

/* Every single-bit flip is caught (CRC or header check) and never makes
 * the decoder touch memory outside its buffer. */
static void bit_flips_are_caught(void **state)
{
    (void)state;
    uint8_t *s = malloc(stream_len);
    for (size_t bit = 0; bit < stream_len * 8; bit += 1 + bit / 64) {
        memcpy(s, stream, stream_len);
        s[bit / 8] ^= (uint8_t)(1u << (bit % 8));
        sgi_status st = decode_status(s, stream_len);
        assert_true(st < 0);
    }
    free(s);
}

/* Random garbage after a valid header, resealed so the CRC passes: the
 * decoder must still stay inside its memory and terminate. */
static void garbage_payload(void **state)
{
    (void)state;
    uint8_t *s = malloc(stream_len), *piece = malloc(stream_len);
    uint32_t end[SGI_MAX_LAYERS], seed = 99;
    unsigned layers = th_layout(stream, (uint32_t)stream_len, end, piece);
    assert_true(layers > 1 && end[layers - 1] == stream_len);
    for (int round = 0; round < 20; round++) {
        memcpy(s, stream, stream_len);
        /* garbage pieces under intact tables decode; garbage tables are
         * refused (a table holds little room for chance) */
        int tables_too = round >= 16;
        for (size_t i = end[0] - 1; i < stream_len; i++) {
            seed = seed * 1664525u + 1013904223u;
            if (piece[i] || tables_too)
                s[i] = (uint8_t)(seed >> 24);
        }
        reseal(s, stream_len);
        th_decode_result r = th_decode(s, stream_len, SGI_LEVEL_FINEST, 129, 0);
        if (tables_too)
            assert_true(r.status == SGI_OK || r.status == SGI_ERR_LAYER);
        else
            assert_int_equal(r.status, SGI_OK);
        assert_true(r.guards_intact);
        th_result_free(&r);
    }
    free(s);
    free(piece);
}

/* Every field of a layer table at its bounds, through sgi_read_layer, and
 * a damaged table in a stream refused with its status, even in a prefix. */
static void layer_tables(void **state)
{
    (void)state;
    sgi_info in;
    assert_int_equal(sgi_read_header(stream, stream_len, &in), SGI_OK);
    assert_true(in.levels == 4 && in.nplanes[0] > 0);
    in.nplanes[4] = 0; /* level 4 codes nothing in this table test */
    sgi_layer ly;
    struct {
        uint8_t bytes[8];
        unsigned n, index;
        uint32_t left;
        sgi_status expect;
    } cases[] = {
        {{0x00, 5}, 2, 0, 100, SGI_OK},             /* level 0 only, 5 bytes */
        {{0x02, 5, 0, 7}, 4, 0, 100, SGI_OK},        /* levels 0 .. 2 */
        {{0x02, 5, 0}, 3, 0, 100, SGI_NEED_MORE},    /* cut inside the table */
        {{0x10, 5}, 2, 0, 100, SGI_ERR_LAYER},      /* first above last */
        {{0x05, 1, 1, 1, 1, 0, 0}, 7, 0, 100, SGI_ERR_LAYER}, /* last above the levels */
        {{0x44, 1}, 2, 0, 100, SGI_ERR_LAYER},      /* bytes for a level without planes */
        {{0x44, 0}, 2, 0, 100, SGI_OK},             /* ... none is fine */
        {{0x00, 98}, 2, 0, 100, SGI_ERR_LAYER},     /* ends the payload: no room for the next */
        {{0x00, 99}, 2, 0, 100, SGI_ERR_LAYER},     /* past the payload */
        {{0x00, 98}, 2, in.layers - 1, 100, SGI_OK}, /* the last layer ends it exactly */
        {{0x00, 97}, 2, in.layers - 1, 100, SGI_ERR_LAYER}, /* ... and no earlier */
        {{0x00, 0xFF, 0xFF, 0xFF, 0x7F}, 5, 0, 1u << 29, SGI_OK},      /* 2^28 - 1 */
        {{0x00, 0xFF, 0xFF, 0xFF, 0xFF, 1}, 6, 0, 1u << 29, SGI_ERR_LAYER}, /* 5 bytes */
    };
    for (size_t i = 0; i < sizeof cases / sizeof *cases; i++) {
        sgi_status st = sgi_read_layer(cases[i].bytes, cases[i].n, &in, cases[i].index,
                                       cases[i].left, &ly);
        if (st != cases[i].expect)
            fail_msg("layer case %zu: status %d, want %d", i, st, cases[i].expect);
    }
    assert_int_equal(sgi_read_layer(cases[1].bytes, 4, &in, 0, 100, &ly), SGI_OK);
    assert_int_equal(ly.table_bytes, 4);
    assert_int_equal(ly.bytes, 4 + 5 + 0 + 7);
    assert_int_equal(ly.piece_bytes[2], 7);
    assert_int_equal(sgi_read_layer(cases[1].bytes, 4, &in, in.layers, 100, &ly), SGI_ERR_ARG);
    /* each pointer checked on its own */
    assert_int_equal(sgi_read_layer(NULL, 4, &in, 0, 100, &ly), SGI_ERR_ARG);
    assert_int_equal(sgi_read_layer(cases[1].bytes, 4, NULL, 0, 100, &ly), SGI_ERR_ARG);
    assert_int_equal(sgi_read_layer(cases[1].bytes, 4, &in, 0, 100, NULL), SGI_ERR_ARG);
    /* in a stream: layer 1's table names a level past the stream's */
    uint8_t *s = malloc(stream_len);
    uint32_t end[SGI_MAX_LAYERS];
    th_layout(stream, (uint32_t)stream_len, end, NULL);
    memcpy(s, stream, stream_len);
    s[end[0]] = 0x0F;
    reseal(s, stream_len);
    assert_int_equal(decode_status(s, stream_len), SGI_ERR_LAYER);
    assert_int_equal(decode_status(s, end[0] + 1), SGI_ERR_LAYER);
    /* a prefix cut inside a table decodes what came before it */
    assert_int_equal(decode_status(stream, end[0] + 1), SGI_PARTIAL);
    free(s);
}

static void api_misuse(void **state)
{
    (void)state;
    sgi_decoder d;
    static int32_t buf[5 * 5 * 3 + 1];
    sgi_image img;
    assert_int_equal(sgi_decoder_init(NULL, buf, sizeof buf, 0), SGI_ERR_ARG);
    assert_int_equal(sgi_decoder_init(&d, NULL, sizeof buf, 0), SGI_ERR_ARG);
    assert_int_equal(sgi_decoder_init(&d, (char *)buf + 1, 100, 0), SGI_ERR_ARG);
    assert_int_equal(sgi_decoder_init(&d, buf, sizeof buf, 200), SGI_ERR_ARG);
    /* a failed init's error sticks: that decoder answers with it */
    assert_int_equal(sgi_decoder_feed(&d, stream, 10), SGI_ERR_ARG);
    assert_int_equal(sgi_decoder_finish(&d, &img), SGI_ERR_ARG);
    assert_int_equal(sgi_decoder_init(&d, buf, sizeof buf, 0), SGI_OK);
    assert_int_equal(sgi_decoder_finish(&d, &img), SGI_ERR_TRUNCATED);
    assert_int_equal(sgi_decoder_feed(&d, stream, 10), SGI_ERR_TRUNCATED);
    assert_null(sgi_decoder_info(&d));
    /* every status has its own message; an unknown one says so */
    for (int a = -10; a <= 2; a++) {
        assert_string_not_equal(sgi_status_str((sgi_status)a), "unknown status");
        for (int b = -10; b < a; b++)
            assert_string_not_equal(sgi_status_str((sgi_status)a), sgi_status_str((sgi_status)b));
    }
    assert_string_equal(sgi_status_str((sgi_status)-100), "unknown status");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(decodes_in_exact_guarded_memory),
        cmocka_unit_test(any_chunking_same_result),
        cmocka_unit_test(prefixes_decode),
        cmocka_unit_test(coarse_levels),
        cmocka_unit_test(level_fit),
        cmocka_unit_test(memory_budget),
        cmocka_unit_test(header_field_bounds),
        cmocka_unit_test(bad_headers),
        cmocka_unit_test(bit_flips_are_caught),
        cmocka_unit_test(garbage_payload),
        cmocka_unit_test(layer_tables),
        cmocka_unit_test(api_misuse),
    };
    /* every test on a stream of each wavelet */
    wavelet = SGI_WAVELET_CDF97_FLAT;
    int failed = cmocka_run_group_tests_name("decoder (9/7)", tests, setup, teardown);
    wavelet = SGI_WAVELET_BUTTERFLY;
    return failed + cmocka_run_group_tests_name("decoder (Butterfly)", tests, setup, teardown);
}
