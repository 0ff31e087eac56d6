/* frames.c - double-precision local frames for the forward transform. */
#include "frames.h"

#include <math.h>

#include "butterfly.h"
#include "frame_stencil.h"
#include "sgi_grid.h"

static const double *at(const double *img, int n, int stride, int m, int x, int y)
{
    sgi_grid_extend(m, &x, &y);
    return img + ((long)y * stride * n + (long)x * stride) * 3;
}

static void direction(const double *img, int n, int stride, int m, int x, int y,
                      const signed char pairs[2][4], double d[3])
{
    d[0] = d[1] = d[2] = 0;
    for (int p = 0; p < 2; p++) {
        const double *a = at(img, n, stride, m, x + pairs[p][0], y + pairs[p][1]);
        const double *b = at(img, n, stride, m, x + pairs[p][2], y + pairs[p][3]);
        for (int k = 0; k < 3; k++)
            d[k] += a[k] - b[k];
    }
}

static void cross(const double a[3], const double b[3], double c[3])
{
    c[0] = a[1] * b[2] - a[2] * b[1];
    c[1] = a[2] * b[0] - a[0] * b[2];
    c[2] = a[0] * b[1] - a[1] * b[0];
}

static int normalize(double v[3])
{
    double l = sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    if (!(l > 0))
        return 0;
    for (int k = 0; k < 3; k++)
        v[k] /= l;
    return 1;
}

static void frame(const double *img, int n, int stride, int m, int x, int y,
                  const sgi_frame_stencil *st, double f[3][3])
{
    double r[3], c[3];
    direction(img, n, stride, m, x, y, st->row, r);
    direction(img, n, stride, m, x, y, st->col, c);
    cross(r, c, f[2]);
    if (normalize(f[2])) {
        cross(c, f[2], f[0]);
        if (normalize(f[0])) {
            cross(f[2], f[0], f[1]);
            return;
        }
    }
    for (int i = 0; i < 3; i++)
        for (int k = 0; k < 3; k++)
            f[i][k] = i == k;
}

/* the detail at (x, y) of the level grid, from x, y, z onto the frame's rows */
static void rotate(double *img, int n, int stride, int x, int y, const double f[3][3])
{
    double *p = img + ((long)y * stride * n + (long)x * stride) * 3, d[3];
    for (int k = 0; k < 3; k++)
        d[k] = p[k];
    for (int i = 0; i < 3; i++)
        p[i] = f[i][0] * d[0] + f[i][1] * d[1] + f[i][2] * d[2];
}

void sgi_frames_from_coarse(double *img, const double *coarse, int n, int stride, int m)
{
    for (int y = 0; y < m; y++)
        for (int x = (y & 1) ? 0 : 1; x < m; x += (y & 1) ? 1 : 2) {
            double f[3][3];
            frame(coarse, n, stride, m, x, y, &sgi_frame_stencils[sgi_frame_kind(x, y)], f);
            rotate(img, n, stride, x, y, f);
        }
}

void sgi_frames_from_xyz(double *img, int n, int stride, int m)
{
    sgi_frames_from_coarse(img, img, n, stride, m);
}

void sgi_frames_bfly_from_coarse(double *img, const int32_t *coarse, int n, int stride, int m)
{
    for (int y = 0; y < m; y++)
        for (int x = (y & 1) ? 0 : 1; x < m; x += (y & 1) ? 1 : 2) {
            sgi_ivec q[3];
            sgi_bfly_frame(coarse, (uint32_t)n, (uint32_t)stride, (uint32_t)m, x, y, q);
            double f[3][3]; /* Q14 -> 1: a power of two, so exactly the decoder's frame */
            for (int i = 0; i < 3; i++)
                for (int k = 0; k < 3; k++)
                    f[i][k] = ldexp((double)q[i].v[k], -SGI_IVEC_Q);
            rotate(img, n, stride, x, y, f);
        }
}
