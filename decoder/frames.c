/* frames.c - integer local frames from the reconstructed coarse level. */
#include "frames.h"

#include "shared/butterfly.h"
#include "shared/frame_stencil.h"
#include "shared/ivec.h"
#include "sgi_format.h"
#include "sgi_grid.h"
#include "simd.h"

/* the image wavelets' frame: N = row x column, X = column x N, Y = N x X */
static void frame97(const int32_t *img, uint32_t n, uint32_t stride, uint32_t m, int x, int y,
                    sgi_ivec f[3])
{
    const sgi_frame_stencil *st = &sgi_frame_stencils[sgi_frame_kind(x, y)];
    int inside = x >= 2 && y >= 2 && x + 2 < (int)m && y + 2 < (int)m;
    sgi_ivec r = sgi_ivec_fitted(sgi_frame_direction(img, n, stride, m, x, y, inside, st->row));
    sgi_ivec c = sgi_ivec_fitted(sgi_frame_direction(img, n, stride, m, x, y, inside, st->col));
    sgi_ivec_frame(sgi_ivec_cross(r, c), c, f);
}

/* component k of c0 X + c1 Y + c2 N: Q14 rows, 32 x 32 -> 64-bit products */
static inline int32_t rotate(int64_t c0, int64_t c1, int64_t c2, const sgi_ivec f[3], int k)
{
    return sgi_sample_sat(sgi_ivec_shift(c0 * f[0].v[k] + c1 * f[1].v[k] + c2 * f[2].v[k], SGI_IVEC_Q));
}

typedef void frame_fn(const int32_t *img, uint32_t n, uint32_t stride, uint32_t m, int x, int y,
                      sgi_ivec f[3]);

void sgi_frames_to_xyz(int32_t *img, uint32_t n, uint32_t stride, uint32_t m, unsigned wavelet)
{
    /* called, not inlined: the stack holds one frame computation at a time */
    frame_fn *frame = wavelet == SGI_WAVELET_BUTTERFLY ? sgi_bfly_frame : frame97;
    for (uint32_t y = 0; y < m; y++) {
        uint32_t dx = (y & 1) ? 1 : 2, pitch = dx * stride * 3u;
        for (uint32_t x = (y & 1) ? 0 : 1; x < m; x += dx) {
            int32_t *p = img + ((y * stride) * n + x * stride) * 3u;
            /* most fine details are zero: no frame needed */
            uint32_t zeros = sgi_zero_samples(p, pitch, (m - x + dx - 1) / dx);
            x += zeros * dx;
            if (x >= m)
                break;
            p += zeros * pitch;
            int64_t c0 = p[0], c1 = p[1], c2 = p[2];
            sgi_ivec f[3];
            frame(img, n, stride, m, (int)x, (int)y, f);
            p[0] = rotate(c0, c1, c2, f, 0);
            p[1] = rotate(c0, c1, c2, f, 1);
            p[2] = rotate(c0, c1, c2, f, 2);
        }
    }
}
