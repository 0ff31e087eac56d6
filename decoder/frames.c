/* frames.c - integer local frames from the reconstructed coarse level. */
#include "frames.h"

#include "shared/butterfly.h"
#include "shared/frame_stencil.h"
#include "shared/ivec.h"
#include "sgi_format.h"
#include "sgi_grid.h"

/* sum of (a - b) over the stencil's two pairs of points; inside the grid
 * the points are plain offsets, outside the boundary rules say where */
static sgi_ivec direction(const int32_t *img, uint32_t n, uint32_t stride, uint32_t m, int x, int y,
                          const signed char pairs[2][4])
{
    sgi_ivec d = {{0, 0, 0}};
    int inside = x >= 2 && y >= 2 && x + 2 < (int)m && y + 2 < (int)m; /* offsets are within 2 */
    int32_t dx = (int32_t)(stride * 3u), dy = (int32_t)(stride * n * 3u);
    const int32_t *at = img + sgi_grid_index(n, stride, m, x, y);
    for (int p = 0; p < 2; p++) {
        const int32_t *a, *b;
        if (inside) {
            a = at + pairs[p][0] * dx + pairs[p][1] * dy;
            b = at + pairs[p][2] * dx + pairs[p][3] * dy;
        } else {
            a = img + sgi_grid_index(n, stride, m, x + pairs[p][0], y + pairs[p][1]);
            b = img + sgi_grid_index(n, stride, m, x + pairs[p][2], y + pairs[p][3]);
        }
        for (int k = 0; k < 3; k++)
            d.v[k] += a[k] - b[k]; /* under 2^30: samples are under 2^28 */
    }
    return d;
}

/* the image wavelets' frame: N = row x column, X = column x N, Y = N x X */
static void frame97(const int32_t *img, uint32_t n, uint32_t stride, uint32_t m, int x, int y,
                    sgi_ivec f[3])
{
    const sgi_frame_stencil *st = &sgi_frame_stencils[(x & 1) ? ((y & 1) ? 2 : 0) : 1];
    sgi_ivec r = sgi_ivec_fitted(direction(img, n, stride, m, x, y, st->row));
    sgi_ivec c = sgi_ivec_fitted(direction(img, n, stride, m, x, y, st->col));
    sgi_ivec_frame(sgi_ivec_cross(r, c), c, f);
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
            for (int k = 0; k < 3; k++) /* Q14 rows: 32 x 32 -> 64-bit products */
                p[k] = sgi_sample_sat(sgi_ivec_shift(c0 * f[0].v[k] + c1 * f[1].v[k] + c2 * f[2].v[k],
                                          SGI_IVEC_Q));
        }
    }
}
