/* frames.c - integer local frames from the reconstructed coarse level. */
#include "frames.h"

#include "shared/butterfly.h"
#include "shared/frame_stencil.h"
#include "shared/ivec.h"
#include "sgi_format.h"
#include "sgi_grid.h"

static sgi_ivec direction(const int32_t *img, uint32_t n, uint32_t stride, uint32_t m, int x, int y,
                          const signed char pairs[2][4])
{
    sgi_ivec d = {{0, 0, 0}};
    for (int p = 0; p < 2; p++) {
        const int32_t *a = img + sgi_grid_index(n, stride, m, x + pairs[p][0], y + pairs[p][1]);
        const int32_t *b = img + sgi_grid_index(n, stride, m, x + pairs[p][2], y + pairs[p][3]);
        for (int k = 0; k < 3; k++)
            d.v[k] += (int64_t)a[k] - b[k];
    }
    return d;
}

static sgi_ivec fitted(sgi_ivec a)
{
    return sgi_ivec_down(a, sgi_ivec_fit(sgi_ivec_bits(a)));
}

/* the image wavelets' frame: N = row x column, X = column x N, Y = N x X */
static void frame97(const int32_t *img, uint32_t n, uint32_t stride, uint32_t m, int x, int y,
                    sgi_ivec f[3])
{
    const sgi_frame_stencil *st = &sgi_frame_stencils[(x & 1) ? ((y & 1) ? 2 : 0) : 1];
    sgi_ivec r = fitted(direction(img, n, stride, m, x, y, st->row));
    sgi_ivec c = fitted(direction(img, n, stride, m, x, y, st->col));
    sgi_ivec_frame(sgi_ivec_cross(r, c), c, f);
}

static int32_t sat(int64_t v)
{
    if (v > 0x3FFFFFFF)
        return 0x3FFFFFFF;
    if (v < -0x3FFFFFFF)
        return -0x3FFFFFFF;
    return (int32_t)v;
}

typedef void frame_fn(const int32_t *img, uint32_t n, uint32_t stride, uint32_t m, int x, int y,
                      sgi_ivec f[3]);

void sgi_frames_to_xyz(int32_t *img, uint32_t n, uint32_t stride, uint32_t m, unsigned wavelet)
{
    /* called, not inlined: the stack holds one frame computation at a time */
    frame_fn *frame = wavelet == SGI_WAVELET_BUTTERFLY ? sgi_bfly_frame : frame97;
    for (uint32_t y = 0; y < m; y++) {
        for (uint32_t x = (y & 1) ? 0 : 1; x < m; x += (y & 1) ? 1 : 2) {
            int32_t *p = img + ((y * stride) * n + x * stride) * 3u;
            int64_t c0 = p[0], c1 = p[1], c2 = p[2];
            if (!(c0 | c1 | c2))
                continue; /* most fine details are zero: no frame needed */
            sgi_ivec f[3];
            frame(img, n, stride, m, (int)x, (int)y, f);
            for (int k = 0; k < 3; k++)
                p[k] = sat(sgi_ivec_shift(c0 * f[0].v[k] + c1 * f[1].v[k] + c2 * f[2].v[k],
                                          SGI_IVEC_Q));
        }
    }
}
