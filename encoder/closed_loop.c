/* closed_loop.c - what the encoder learns by decoding its own stream. */
#include "closed_loop.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "frames.h"
#include "sgi_decoder.h"
#include "sgi_grid.h"

/* the decoded sample's offset from the original along the original
 * surface's normal at (x, y); the whole offset where no normal exists */
static double normal_offset(const double *orig, const int32_t *dec, int n, int x, int y)
{
    int xs[4] = {x + 1, x - 1, x, x}, ys[4] = {y, y, y + 1, y - 1};
    const double *q[4];
    for (int k = 0; k < 4; k++) {
        sgi_grid_extend(n, &xs[k], &ys[k]);
        q[k] = orig + ((size_t)ys[k] * (size_t)n + (size_t)xs[k]) * 3;
    }
    double u[3], v[3], nn[3], d[3];
    const double *o = orig + ((size_t)y * (size_t)n + (size_t)x) * 3;
    const int32_t *s = dec + ((size_t)y * (size_t)n + (size_t)x) * 3;
    for (int c = 0; c < 3; c++) {
        u[c] = q[0][c] - q[1][c];
        v[c] = q[2][c] - q[3][c];
        d[c] = s[c] - o[c];
    }
    nn[0] = u[1] * v[2] - u[2] * v[1];
    nn[1] = u[2] * v[0] - u[0] * v[2];
    nn[2] = u[0] * v[1] - u[1] * v[0];
    double l = sqrt(nn[0] * nn[0] + nn[1] * nn[1] + nn[2] * nn[2]);
    if (!(l > 0))
        return sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    return (d[0] * nn[0] + d[1] * nn[1] + d[2] * nn[2]) / l;
}

/* the finest level of `stream`, n x n, decoded into a buffer of its own
 * (the caller frees *buf); NULL when out of memory */
static const int32_t *decode_finest(const uint8_t *stream, size_t len, int n, int32_t **buf)
{
    *buf = malloc(SGI_DECODER_BUFFER_SIZE(n));
    if (!*buf)
        return NULL;
    sgi_decoder d;
    sgi_image im;
    sgi_decoder_init(&d, *buf, SGI_DECODER_BUFFER_SIZE(n), SGI_LEVEL_FINEST);
    sgi_decoder_feed(&d, stream, len);
    sgi_decoder_finish(&d, &im);
    return im.samples;
}

double sgi_surface_error(const double *orig, const uint8_t *stream, size_t len, int n)
{
    int32_t *buf;
    const int32_t *samples = decode_finest(stream, len, n, &buf);
    if (!samples)
        return -1;
    double sum = 0;
    long count = 0;
    for (int y = 0; y < n; y++)
        for (int x = 0; x < n; x++)
            if (!sgi_grid_is_copy(n, x, y)) {
                double e = normal_offset(orig, samples, n, x, y);
                sum += e * e;
                count++;
            }
    free(buf);
    return sqrt(sum / (double)count);
}

int sgi_decoder_frames(double *img, const double *wave, const uint8_t *stream, size_t len, int n,
                       int levels, unsigned wavelet)
{
    size_t cells = (size_t)n * n * 3;
    uint32_t g = (uint32_t)(n - 1) / 2 + 1; /* the finest coarse level */
    int32_t *buf = malloc(SGI_DECODER_BUFFER_SIZE(g));
    /* the decoded coarse level in the image's layout (the Butterfly's frames
     * are the decoder's integer ones) */
    double *coarse = wavelet == SGI_WAVELET_BUTTERFLY ? NULL : calloc(cells, sizeof *coarse);
    int32_t *icoarse = wavelet == SGI_WAVELET_BUTTERFLY ? calloc(cells, sizeof *icoarse) : NULL;
    if (!buf || (!coarse && !icoarse)) {
        free(buf);
        free(coarse);
        free(icoarse);
        return -1;
    }
    memcpy(img, wave, cells * sizeof *img);
    for (int l = 1; l <= levels; l++) {
        sgi_decoder d;
        sgi_image im;
        sgi_decoder_init(&d, buf, SGI_DECODER_BUFFER_SIZE(g), (unsigned)(l - 1));
        sgi_decoder_feed(&d, stream, len);
        sgi_decoder_finish(&d, &im);
        size_t cs = (size_t)1 << (levels - l + 1); /* level l-1's spacing */
        for (size_t y = 0; y < im.grid; y++)
            for (size_t x = 0; x < im.grid; x++)
                for (int c = 0; c < 3; c++) {
                    size_t i = (y * cs * (size_t)n + x * cs) * 3 + (size_t)c;
                    int32_t v = im.samples[(y * im.grid + x) * 3 + (size_t)c];
                    if (icoarse)
                        icoarse[i] = v;
                    else
                        coarse[i] = v;
                }
        int stride = 1 << (levels - l), m = (n - 1) / stride + 1;
        if (icoarse)
            sgi_frames_bfly_from_coarse(img, icoarse, n, stride, m);
        else
            sgi_frames_from_coarse(img, coarse, n, stride, m);
    }
    free(buf);
    free(coarse);
    free(icoarse);
    return 0;
}

int sgi_decoded_extent(const double *orig, const uint8_t *stream, size_t len, int n, double ratio[3])
{
    int32_t *buf;
    const int32_t *samples = decode_finest(stream, len, n, &buf);
    if (!samples)
        return -1;
    double lo[2][3], hi[2][3];
    for (int c = 0; c < 3; c++)
        lo[0][c] = lo[1][c] = INFINITY, hi[0][c] = hi[1][c] = -INFINITY;
    for (size_t i = 0; i < (size_t)n * (size_t)n; i++)
        for (int c = 0; c < 3; c++) {
            double o = orig[3 * i + (size_t)c], v = samples[3 * i + (size_t)c];
            lo[0][c] = fmin(lo[0][c], o), hi[0][c] = fmax(hi[0][c], o);
            lo[1][c] = fmin(lo[1][c], v), hi[1][c] = fmax(hi[1][c], v);
        }
    for (int c = 0; c < 3; c++) {
        double e = hi[0][c] - lo[0][c];
        ratio[c] = e > 0 ? (hi[1][c] - lo[1][c]) / e : 1;
    }
    free(buf);
    return 0;
}
