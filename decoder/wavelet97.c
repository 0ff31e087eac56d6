/* wavelet97.c - fixed-point inverse 9/7 lifting with the boundary rules. */
#include "wavelet97.h"

#include "sgi_format.h"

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

/* Samples stay in the range of sgi_format.h, so a sum of two, times 4, is
 * a 32-bit integer and each step is 32-bit arithmetic with one rounded
 * high-word product: round(s c / 2^30) = hi32(4 s c + 2^31), exactly.  On
 * a Cortex-M4 these are single instructions (SSAT, SMMULR); elsewhere the
 * same bits in C. */
#if defined(__ARM_FEATURE_SAT) && defined(__ARM_FEATURE_DSP)
#include <arm_acle.h>
#define SAT_BITS 29 /* [-2^28, 2^28 - 1] */
static inline int32_t sat(int32_t v)
{
    return __ssat(v, SAT_BITS);
}

static inline int32_t mul_round_hi(int32_t a, int32_t b)
{
    int32_t r;
    __asm__("smmulr %0, %1, %2" : "=r"(r) : "r"(a), "r"(b));
    return r;
}
#else
static inline int32_t sat(int32_t v)
{
    return v > SGI_SAMPLE_MAX ? SGI_SAMPLE_MAX : v < SGI_SAMPLE_MIN ? SGI_SAMPLE_MIN : v;
}

static inline int32_t mul_round_hi(int32_t a, int32_t b)
{
    return (int32_t)(((int64_t)a * b + 0x80000000ll) >> 32);
}
#endif

static inline int32_t times4(int32_t v)
{
    return (int32_t)((uint32_t)v << 2);
}

/* x - c * (a + b), rounded: |x - t| < 2^28 + 2^29.7 */
static inline int32_t lift(int32_t x, int32_t a, int32_t b, int32_t c)
{
    return sat(x - mul_round_hi(times4(a + b), c));
}

/* scale * x - c * (a + b), rounded once (the first two steps fold in the
 * band scaling): the products sum to under 2^62, the result to 2^30.8 */
static inline int32_t scaled_lift(int32_t x, int32_t scale, int32_t a, int32_t b, int32_t c)
{
    int64_t p = 0x80000000ll + (int64_t)times4(x) * scale + (int64_t)times4(a + b) * -c;
    return sat((int32_t)(p >> 32));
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

/* x - c * (a + b) over n contiguous values; the rows do not overlap. */
static void lift_run(int32_t *restrict p, const int32_t *restrict a, const int32_t *restrict b,
                     uint32_t n, int32_t c)
{
    for (uint32_t j = 0; j < n; j++)
        p[j] = lift(p[j], a[j], b[j], c);
}

static void scaled_run(int32_t *restrict p, const int32_t *restrict a, const int32_t *restrict b,
                       uint32_t n, int32_t scale, int32_t c)
{
    for (uint32_t j = 0; j < n; j++)
        p[j] = scaled_lift(p[j], scale, a[j], b[j], c);
}

/* One lifting step down every column at once, sweeping rows in memory
 * order: the rows of one parity from the rows above and below.  An end
 * row's missing neighbour is the partner column's (x -> m-1-x), as in
 * lines_inverse; scale != 0 folds in the band scaling. */
static void columns_step(int32_t *img, uint32_t m, uint32_t col_step, uint32_t row_step, int odd,
                         int32_t scale, int32_t c)
{
    for (uint32_t y = odd ? 1 : 0; y < m; y += 2) {
        int32_t *row = img + y * col_step;
        const int32_t *up = y > 0 ? row - col_step : row + col_step;
        const int32_t *down = y + 1 < m ? row + col_step : row - col_step;
        if (y > 0 && y + 1 < m && row_step == 3) { /* the finest level: contiguous */
            if (scale)
                scaled_run(row, up, down, 3 * m, scale, c);
            else
                lift_run(row, up, down, 3 * m, c);
            continue;
        }
        int mirror_up = y == 0, mirror_down = y + 1 == m;
        for (uint32_t x = 0; x < m; x++) {
            int32_t *p = row + x * row_step;
            const int32_t *a = up + (mirror_up ? m - 1 - x : x) * row_step;
            const int32_t *b = down + (mirror_down ? m - 1 - x : x) * row_step;
            for (int k = 0; k < 3; k++)
                p[k] = scale ? scaled_lift(p[k], scale, a[k], b[k], c) : lift(p[k], a[k], b[k], c);
        }
    }
}

void sgi97_inverse_fixed(int32_t *img, uint32_t n, uint32_t stride, uint32_t m)
{
    uint32_t col_step = stride * n * 3, row_step = stride * 3;
    /* the same steps as lines_inverse, in the same order per sample */
    columns_step(img, m, col_step, row_step, 0, Q_KAPPA, Q_DELTA_2_KAPPA);
    columns_step(img, m, col_step, row_step, 1, Q_2_KAPPA, Q_GAMMA);
    columns_step(img, m, col_step, row_step, 0, 0, Q_BETA);
    columns_step(img, m, col_step, row_step, 1, 0, Q_ALPHA);
    for (uint32_t y = 0; y <= (m - 1) / 2; y++)
        lines_inverse(img + y * col_step, img + (m - 1 - y) * col_step, m, row_step);
}
