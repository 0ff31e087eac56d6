/* boundary.c - boundary twin filling and averaging. */
#include "boundary.h"

#include "sgi_grid.h"

static int32_t *px(int32_t *img, uint32_t n, uint32_t stride, uint32_t x, uint32_t y)
{
    return img + ((y * stride) * n + x * stride) * 3u;
}

static void fill(int32_t *img, uint32_t n, uint32_t stride, uint32_t m, uint32_t x, uint32_t y)
{
    int cx = (int)x, cy = (int)y;
    sgi_grid_canonical((int)m, &cx, &cy);
    int32_t *d = px(img, n, stride, x, y), *s = px(img, n, stride, (uint32_t)cx, (uint32_t)cy);
    for (int k = 0; k < 3; k++)
        d[k] = s[k];
}

void sgi_boundary_fill_copies(int32_t *img, uint32_t n, uint32_t stride, uint32_t m)
{
    uint32_t e = m - 1;
    for (uint32_t i = 0; i <= e; i++) {
        fill(img, n, stride, m, i, 0);
        fill(img, n, stride, m, i, e);
        fill(img, n, stride, m, 0, i);
        fill(img, n, stride, m, e, i);
    }
}

static void average_pair(int32_t *a, int32_t *b)
{
    for (int k = 0; k < 3; k++) {
        int64_t s = (int64_t)a[k] + b[k];
        a[k] = b[k] = (int32_t)(s >= 0 ? s >> 1 : -((-s) >> 1));
    }
}

void sgi_boundary_average(int32_t *img, uint32_t n, uint32_t stride, uint32_t m)
{
    uint32_t e = m - 1;
    for (uint32_t i = 1; i < e / 2; i++) {
        average_pair(px(img, n, stride, i, 0), px(img, n, stride, e - i, 0));
        average_pair(px(img, n, stride, i, e), px(img, n, stride, e - i, e));
        average_pair(px(img, n, stride, 0, i), px(img, n, stride, 0, e - i));
        average_pair(px(img, n, stride, e, i), px(img, n, stride, e, e - i));
    }
    /* the four corners are one point (the pole opposite the centre) */
    int32_t *c[4] = {px(img, n, stride, 0, 0), px(img, n, stride, e, 0), px(img, n, stride, 0, e),
                     px(img, n, stride, e, e)};
    for (int k = 0; k < 3; k++) {
        int64_t s = (int64_t)c[0][k] + c[1][k] + c[2][k] + c[3][k];
        int32_t a = (int32_t)(s >= 0 ? (s + 2) >> 2 : -((-s + 2) >> 2));
        for (int j = 0; j < 4; j++)
            c[j][k] = a;
    }
}
