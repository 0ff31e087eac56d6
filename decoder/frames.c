/* frames.c - integer local frames from the reconstructed coarse level. */
#include "frames.h"

#include "shared/frame_stencil.h"
#include "sgi_grid.h"

#define Q 14
#define ONE (1 << Q)

typedef struct {
    int64_t v[3];
} vec;

static const int32_t *at(const int32_t *img, uint32_t n, uint32_t stride, uint32_t m, int x,
                         int y)
{
    if ((unsigned)x >= m || (unsigned)y >= m) /* only outside the grid do the rules apply */
        sgi_grid_extend((int)m, &x, &y);
    return img + (((uint32_t)y * stride) * n + (uint32_t)x * stride) * 3u;
}

static vec direction(const int32_t *img, uint32_t n, uint32_t stride, uint32_t m, int x, int y,
                     const signed char pairs[2][4])
{
    vec d = {{0, 0, 0}};
    for (int p = 0; p < 2; p++) {
        const int32_t *a = at(img, n, stride, m, x + pairs[p][0], y + pairs[p][1]);
        const int32_t *b = at(img, n, stride, m, x + pairs[p][2], y + pairs[p][3]);
        for (int k = 0; k < 3; k++)
            d.v[k] += (int64_t)a[k] - b[k];
    }
    return d;
}

static int64_t shift_down(int64_t v, unsigned s)
{
    return v < 0 ? -((-v) >> s) : v >> s;
}

/* bits needed for v (0 for 0) */
static unsigned bit_length(uint64_t v)
{
#if defined(__GNUC__)
    return v ? 64u - (unsigned)__builtin_clzll(v) : 0u; /* CLZ on Cortex-M3 and up */
#else
    unsigned b = 0;
    while (v) {
        v >>= 1;
        b++;
    }
    return b;
#endif
}

/* scale a vector down so every component fits in 15 bits */
static vec reduce(vec a)
{
    uint64_t any = 0; /* as many bits as the largest magnitude */
    for (int k = 0; k < 3; k++)
        any |= a.v[k] < 0 ? (uint64_t)-a.v[k] : (uint64_t)a.v[k];
    unsigned len = bit_length(any), s = len > 15 ? len - 15 : 0;
    for (int k = 0; k < 3; k++)
        a.v[k] = shift_down(a.v[k], s);
    return a;
}

static vec cross(vec a, vec b)
{
    vec c = {{a.v[1] * b.v[2] - a.v[2] * b.v[1], a.v[2] * b.v[0] - a.v[0] * b.v[2],
              a.v[0] * b.v[1] - a.v[1] * b.v[0]}};
    return c;
}

static uint32_t isqrt32(uint32_t v)
{
    uint32_t r = 0, bit = v ? 1u << ((bit_length(v) - 1) & ~1u) : 0;
    while (bit) { /* without branches: the digits are unpredictable */
        uint32_t t = r + bit, take = 0u - (uint32_t)(v >= t);
        v -= t & take;
        r = (r >> 1) + (bit & take);
        bit >>= 2;
    }
    return r;
}

/* unit vector in Q14; 0 when the vector vanishes */
static int unit(vec a, vec *u)
{
    a = reduce(a);
    uint32_t l2 = (uint32_t)(a.v[0] * a.v[0] + a.v[1] * a.v[1] + a.v[2] * a.v[2]);
    uint32_t l = isqrt32(l2);
    if (l == 0)
        return 0;
    for (int k = 0; k < 3; k++)
        u->v[k] = (int32_t)a.v[k] * ONE / (int32_t)l; /* |a| < 2^15: 32-bit */
    return 1;
}

/* frame rows X, Y, N (Q14); the identity when the coarse level is flat */
static void frame(const int32_t *img, uint32_t n, uint32_t stride, uint32_t m, int x, int y,
                  const sgi_frame_stencil *st, vec f[3])
{
    vec r = reduce(direction(img, n, stride, m, x, y, st->row));
    vec c = reduce(direction(img, n, stride, m, x, y, st->col));
    if (unit(cross(r, c), &f[2]) && unit(cross(c, f[2]), &f[0])) {
        f[1] = cross(f[2], f[0]);
        for (int k = 0; k < 3; k++)
            f[1].v[k] = shift_down(f[1].v[k], Q);
        return;
    }
    for (int i = 0; i < 3; i++)
        for (int k = 0; k < 3; k++)
            f[i].v[k] = i == k ? ONE : 0;
}

static int32_t sat(int64_t v)
{
    if (v > 0x3FFFFFFF)
        return 0x3FFFFFFF;
    if (v < -0x3FFFFFFF)
        return -0x3FFFFFFF;
    return (int32_t)v;
}

void sgi_frames_to_xyz(int32_t *img, uint32_t n, uint32_t stride, uint32_t m)
{
    for (uint32_t y = 0; y < m; y++) {
        for (uint32_t x = (y & 1) ? 0 : 1; x < m; x += (y & 1) ? 1 : 2) {
            int32_t *p = img + ((y * stride) * n + x * stride) * 3u;
            int64_t c0 = p[0], c1 = p[1], c2 = p[2];
            if (!(c0 | c1 | c2))
                continue; /* most fine details are zero: no frame needed */
            int band = (x & 1) ? ((y & 1) ? 3 : 1) : 2;
            vec f[3];
            frame(img, n, stride, m, (int)x, (int)y, &sgi_frame_stencils[band - 1], f);
            for (int k = 0; k < 3; k++)
                p[k] = sat(shift_down(c0 * f[0].v[k] + c1 * f[1].v[k] + c2 * f[2].v[k], Q));
        }
    }
}
