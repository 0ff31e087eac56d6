/* lift97.c - fixed-point inverse 9/7 lifting with the boundary rules. */
#include "lift97.h"

/* Q30 lifting constants of the CDF 9/7 (see encoder/wavelet97.c).  Low-band
 * samples are as large as the coordinates (2^20), so the constants need far
 * more precision than the result: Q16 would cost tens of units. */
#define Q 30
#define Q_ALPHA (-1703098782) /* -1.586134342 */
#define Q_BETA (-56886969)    /* -0.052980119 */
#define Q_GAMMA 948018549     /*  0.882911076 */
#define Q_DELTA 476211856     /*  0.443506852 */
#define Q_KAPPA 1320889387    /*  1.230174105 */
#define Q_2_KAPPA 1745674567  /*  2 / 1.230174105 */
#define Q_DELTA_2_KAPPA 774218632 /* 2 delta / K = 0.721047290 */

#define SAT_LIMIT 0x3FFFFFFF

static int32_t sat(int64_t v)
{
    if (v > SAT_LIMIT)
        return SAT_LIMIT;
    if (v < -SAT_LIMIT)
        return -SAT_LIMIT;
    return (int32_t)v;
}

/* x - c * (a + b), rounded */
static int32_t lift(int32_t x, int32_t a, int32_t b, int32_t c)
{
    int64_t p = ((int64_t)a + b) * c;
    return sat((int64_t)x - ((p + (1 << (Q - 1))) >> Q));
}

static void unlift_odd(int32_t *l, uint32_t m, uint32_t step, int32_t c)
{
    for (uint32_t i = 1; i < m; i += 2) {
        int32_t *p = l + i * step;
        for (int k = 0; k < 3; k++)
            p[k] = lift(p[k], p[k - (int32_t)step], p[k + step], c);
    }
}

static void unlift_even(int32_t *l, const int32_t *partner, uint32_t m, uint32_t step, int32_t c)
{
    int32_t *first = l, *last = l + (m - 1) * step;
    for (int k = 0; k < 3; k++) {
        first[k] = lift(first[k], partner[step + k], first[step + k], c);
        last[k] = lift(last[k], last[k - (int32_t)step], partner[(m - 2) * step + k], c);
    }
    for (uint32_t i = 2; i < m - 1; i += 2) {
        int32_t *p = l + i * step;
        for (int k = 0; k < 3; k++)
            p[k] = lift(p[k], p[k - (int32_t)step], p[k + step], c);
    }
}

/* The first two steps with the band scaling folded in (one pass fewer):
 * even: s = K s - (2 delta / K) (d- + d+), on the unscaled odd samples;
 * odd:  d = (2 / K) d - gamma (s- + s+). */
static int32_t scaled_lift(int32_t x, int32_t scale, int32_t a, int32_t b, int32_t c)
{
    int64_t p = (int64_t)x * scale - ((int64_t)a + b) * c;
    return sat((p + (1 << (Q - 1))) >> Q);
}

static void first_even(int32_t *l, const int32_t *partner, uint32_t m, uint32_t step)
{
    int32_t *first = l, *last = l + (m - 1) * step;
    for (int k = 0; k < 3; k++) {
        first[k] = scaled_lift(first[k], Q_KAPPA, partner[step + k], first[step + k], Q_DELTA_2_KAPPA);
        last[k] = scaled_lift(last[k], Q_KAPPA, last[k - (int32_t)step], partner[(m - 2) * step + k],
                              Q_DELTA_2_KAPPA);
    }
    for (uint32_t i = 2; i < m - 1; i += 2) {
        int32_t *p = l + i * step;
        for (int k = 0; k < 3; k++)
            p[k] = scaled_lift(p[k], Q_KAPPA, p[k - (int32_t)step], p[k + step], Q_DELTA_2_KAPPA);
    }
}

static void first_odd(int32_t *l, uint32_t m, uint32_t step)
{
    for (uint32_t i = 1; i < m; i += 2) {
        int32_t *p = l + i * step;
        for (int k = 0; k < 3; k++)
            p[k] = scaled_lift(p[k], Q_2_KAPPA, p[k - (int32_t)step], p[k + step], Q_GAMMA);
    }
}

static void step_pair(int32_t *a, int32_t *b, uint32_t m, uint32_t step, int32_t c, int odd)
{
    if (odd) {
        unlift_odd(a, m, step, c);
        if (b != a)
            unlift_odd(b, m, step, c);
    } else {
        unlift_even(a, b, m, step, c);
        if (b != a)
            unlift_even(b, a, m, step, c);
    }
}

static void lines_inverse(int32_t *a, int32_t *b, uint32_t m, uint32_t step)
{
    /* the even pass reads the partner's odd samples before they are scaled,
     * and both lines' even samples before the odd pass reads them */
    first_even(a, b, m, step);
    if (b != a)
        first_even(b, a, m, step);
    first_odd(a, m, step);
    if (b != a)
        first_odd(b, m, step);
    step_pair(a, b, m, step, Q_BETA, 0);
    step_pair(a, b, m, step, Q_ALPHA, 1);
}

void sgi_lift97_inverse_level(int32_t *img, uint32_t n, uint32_t stride, uint32_t m)
{
    uint32_t col_step = stride * n * 3, row_step = stride * 3;
    for (uint32_t x = 0; x <= (m - 1) / 2; x++)
        lines_inverse(img + x * row_step, img + (m - 1 - x) * row_step, m, col_step);
    for (uint32_t y = 0; y <= (m - 1) / 2; y++)
        lines_inverse(img + y * col_step, img + (m - 1 - y) * col_step, m, row_step);
}
