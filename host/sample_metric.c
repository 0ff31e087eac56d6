/* metric.c - sample-wise errors between geometry images, and conversion
 * of decoded samples to world coordinates. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "gim.h"
#include "sgi_format.h"

double gim_bbox_diagonal(const gim *g)
{
    double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
    for (size_t i = 0; i < (size_t)g->n * g->n; i++)
        for (int k = 0; k < 3; k++) {
            double v = g->xyz[3 * i + k];
            lo[k] = v < lo[k] ? v : lo[k];
            hi[k] = v > hi[k] ? v : hi[k];
        }
    double d2 = 0;
    for (int k = 0; k < 3; k++)
        d2 += (hi[k] - lo[k]) * (hi[k] - lo[k]);
    return sqrt(d2);
}

double gim_rms_error(const gim *a, const gim *b, int stride)
{
    double e = 0;
    for (int y = 0; y < b->n; y++)
        for (int x = 0; x < b->n; x++) {
            const float *p = a->xyz + ((size_t)y * stride * a->n + (size_t)x * stride) * 3;
            const float *q = b->xyz + ((size_t)y * b->n + x) * 3;
            for (int k = 0; k < 3; k++)
                e += ((double)p[k] - q[k]) * ((double)p[k] - q[k]);
        }
    return sqrt(e / ((double)b->n * b->n));
}

double gim_psnr(const gim *ref, const gim *b, int stride)
{
    double rms = gim_rms_error(ref, b, stride);
    return rms > 0 ? 20 * log10(gim_bbox_diagonal(ref) / rms) : INFINITY;
}

static float from_bits(uint32_t u)
{
    float f;
    memcpy(&f, &u, sizeof f);
    return f;
}

int gim_from_decoded(const int32_t *v, int n, const uint32_t offset_bits[3], uint32_t scale_bits,
                     gim *g)
{
    g->n = n;
    g->xyz = malloc((size_t)n * n * 3 * sizeof(float));
    if (!g->xyz)
        return -1;
    double s = from_bits(scale_bits);
    for (size_t i = 0; i < (size_t)n * n * 3; i++)
        g->xyz[i] = v[i] == SGI_HOLE ? NAN : (float)(from_bits(offset_bits[i % 3]) + (double)v[i] * s);
    return 0;
}
