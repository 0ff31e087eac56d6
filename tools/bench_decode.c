/*
 * bench_decode - decoder and encoder speed on this machine.
 *
 * Encodes an analytic 513x513 shape to a byte budget, then decodes it many
 * times (whole stream, and the 129x129 level), reporting the median and
 * best wall-clock times.  Usage: bench_decode [BYTES] [RUNS] [SHAPE] [WAVELET]
 * [OUT.sgi] (WAVELET cdf97, the default, or butterfly; OUT.sgi keeps the
 * stream, for another decoder to be timed on the same bytes)
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "timer.h"

#include "gim.h"
#include "sgi_decoder.h"
#include "sgi_encoder.h"

static int cmp(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static double decode_ms(const uint8_t *s, size_t len, unsigned level, int32_t *buf, size_t size,
                        int runs, double *best)
{
    double *t = malloc((size_t)runs * sizeof *t);
    for (int r = 0; r < runs; r++) {
        sgi_decoder d;
        sgi_image img;
        double t0 = sgi_seconds();
        sgi_decoder_init(&d, buf, size, level);
        sgi_status st = sgi_decoder_feed(&d, s, len);
        if (st >= 0)
            st = sgi_decoder_finish(&d, &img);
        t[r] = (sgi_seconds() - t0) * 1e3;
        if (st != SGI_OK) {
            fprintf(stderr, "bench_decode: %s\n", sgi_status_str(st));
            exit(1);
        }
    }
    qsort(t, (size_t)runs, sizeof *t, cmp);
    double med = t[runs / 2];
    *best = t[0];
    free(t);
    return med;
}

int main(int argc, char **argv)
{
    size_t bytes = argc > 1 ? (size_t)atol(argv[1]) : 12000;
    int runs = argc > 2 ? atoi(argv[2]) : 50;
    int shape = argc > 3 ? gim_shape_from_name(argv[3]) : GIM_BLOB;
    int bfly = argc > 4 && !strcmp(argv[4], "butterfly");
    if (!bytes || runs < 1 || shape < 0 || (argc > 4 && !bfly && strcmp(argv[4], "cdf97"))) {
        fprintf(stderr, "usage: bench_decode [BYTES] [RUNS] [SHAPE] [cdf97|butterfly]\n");
        return 2;
    }
    gim g;
    if (gim_make_shape((gim_shape)shape, 513, &g) < 0)
        return 1;
    sgi_encode_params p;
    sgi_encode_defaults(&p);
    p.max_bytes = bytes;
    p.wavelet = bfly ? SGI_WAVELET_BUTTERFLY : SGI_WAVELET_CDF97_FLAT;
    uint8_t *s;
    size_t len;
    char err[256];
    double t0 = sgi_seconds();
    if (sgi_encode_image(g.xyz, g.n, &p, &s, &len, NULL, err, sizeof err) < 0) {
        fprintf(stderr, "bench_decode: %s\n", err);
        return 1;
    }
    double enc = sgi_seconds() - t0;
    FILE *out = argc > 5 ? fopen(argv[5], "wb") : NULL;
    if (argc > 5 && (!out || fwrite(s, 1, len, out) != len || fclose(out) != 0)) {
        fprintf(stderr, "bench_decode: %s: cannot write the stream\n", argv[5]);
        return 1;
    }
    size_t size = SGI_DECODER_BUFFER_SIZE(513);
    int32_t *buf = malloc(size);
    double best, best129;
    double med = decode_ms(s, len, SGI_LEVEL_FINEST, buf, size, runs, &best);
    sgi_info info;
    sgi_read_header(s, len, &info);
    double med129 = decode_ms(s, len, info.levels - 2, buf, SGI_DECODER_BUFFER_SIZE(129), runs * 4,
                              &best129);
    printf("| %s 513x513, %s, %zu-byte stream | encode %.0f ms | decode 513x513: median %.2f ms "
           "(best %.2f) | decode 129x129 level: median %.2f ms (best %.2f) |\n",
           gim_shape_name((gim_shape)shape), bfly ? "butterfly" : "cdf97", len, enc * 1e3, med, best, med129, best129);
    free(buf);
    free(s);
    gim_free(&g);
    return 0;
}
