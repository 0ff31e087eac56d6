/* helpers.c - test helpers (see helpers.h). */
#include "helpers.h"

#include <dirent.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "sgi_encoder.h"

#define GUARD_BYTES 4096
#define GUARD 0xA5

static char tmp_dir[512];

/* the directory holds only files the tests named */
static void remove_tmp_dir(void)
{
    DIR *d = opendir(tmp_dir);
    struct dirent *e;
    char p[1024];
    while (d && (e = readdir(d)))
        if (strcmp(e->d_name, ".") && strcmp(e->d_name, "..")) {
            snprintf(p, sizeof p, "%s/%s", tmp_dir, e->d_name);
            remove(p);
        }
    if (d)
        closedir(d);
    rmdir(tmp_dir);
}

const char *th_tmp(const char *name)
{
    static char path[1024];
    if (!tmp_dir[0]) {
        const char *t = getenv("TMPDIR");
        snprintf(tmp_dir, sizeof tmp_dir, "%s/sgi-test.XXXXXX", t && *t ? t : "/tmp");
        if (!mkdtemp(tmp_dir)) {
            perror("mkdtemp");
            abort();
        }
        atexit(remove_tmp_dir);
    }
    snprintf(path, sizeof path, "%s/%s", tmp_dir, name);
    return path;
}

gim th_shape(gim_shape s, int n)
{
    gim g;
    if (gim_make_shape(s, n, &g) < 0)
        abort();
    return g;
}

uint8_t *th_encode_shape(gim_shape s, int n, size_t bytes, int levels, size_t *len)
{
    return th_encode_shape_with(s, n, bytes, levels, SGI_WAVELET_CDF97_FLAT, len);
}

uint8_t *th_encode_shape_with(gim_shape s, int n, size_t bytes, int levels, unsigned wavelet,
                              size_t *len)
{
    gim g = th_shape(s, n);
    sgi_encode_params p;
    sgi_encode_defaults(&p);
    p.max_bytes = bytes;
    p.wavelet = wavelet;
    if (levels)
        p.levels = levels;
    uint8_t *out = NULL;
    char err[256];
    if (sgi_encode_image(g.xyz, n, &p, &out, len, NULL, err, sizeof err) < 0) {
        fprintf(stderr, "encode failed: %s\n", err);
        abort();
    }
    gim_free(&g);
    return out;
}

static uint32_t next_rand(uint32_t *s)
{
    *s = *s * 1664525u + 1013904223u;
    return *s >> 8;
}

th_decode_result th_decode(const uint8_t *data, size_t len, unsigned level, uint32_t grid,
                           long chunk)
{
    th_decode_result r;
    memset(&r, 0, sizeof r);
    if (!grid) {
        sgi_info info;
        if (sgi_read_header(data, len, &info) == SGI_OK)
            grid = sgi_level_grid(&info, level == SGI_LEVEL_FINEST ? info.levels : level);
        if (!grid)
            grid = 5;
    }
    size_t size = SGI_DECODER_BUFFER_SIZE(grid);
    uint8_t *mem = malloc(size + 2 * GUARD_BYTES);
    if (!mem)
        abort();
    memset(mem, GUARD, GUARD_BYTES);
    memset(mem + GUARD_BYTES + size, GUARD, GUARD_BYTES);
    sgi_decoder d;
    sgi_image img;
    sgi_status st = sgi_decoder_init(&d, mem + GUARD_BYTES, size, level);
    uint32_t seed = 12345;
    size_t off = 0;
    while (st >= 0 && off < len) {
        size_t c = chunk > 0 ? (size_t)chunk : chunk == 0 ? len : 1 + next_rand(&seed) % 97;
        if (c > len - off)
            c = len - off;
        st = sgi_decoder_feed(&d, data + off, c);
        off += c;
    }
    r.feed_status = st;
    if (st >= 0)
        st = sgi_decoder_finish(&d, &img);
    r.status = st;
    if (st >= 0) {
        r.grid = img.grid;
        r.level = img.level;
        if (gim_from_decoded(img.samples, (int)img.grid, img.info->offset_bits,
                             img.info->scale_bits, &r.image) < 0)
            abort();
    }
    r.guards_intact = 1;
    for (size_t i = 0; i < GUARD_BYTES; i++)
        if (mem[i] != GUARD || mem[GUARD_BYTES + size + i] != GUARD)
            r.guards_intact = 0;
    free(mem);
    return r;
}

void th_result_free(th_decode_result *r)
{
    gim_free(&r->image);
}
