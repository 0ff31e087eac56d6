/* wavelet97.c - double-precision CDF 9/7 lifting on geometry images. */
#include "wavelet97.h"

/* Lifting coefficients of the CDF 9/7 (Daubechies & Sweldens 1998). */
static const double ALPHA = -1.586134342059924;
static const double BETA = -0.052980118572961;
static const double GAMMA = 0.882911075530934;
static const double DELTA = 0.443506852043971;
static const double KAPPA = 1.230174104914001;

#define AT(line, i, step, c) ((line)[(long)(i) * (step) + (c)])

/* odd samples: p += c * (left + right); both neighbours lie on the line */
static void lift_odd(double *a, int m, long step, double c)
{
    for (int i = 1; i < m; i += 2)
        for (int k = 0; k < 3; k++)
            AT(a, i, step, k) += c * (AT(a, i - 1, step, k) + AT(a, i + 1, step, k));
}

/* even samples: the ends borrow the partner line's second samples */
static void lift_even(double *a, const double *b, int m, long step, double c)
{
    for (int k = 0; k < 3; k++) {
        AT(a, 0, step, k) += c * (AT(b, 1, step, k) + AT(a, 1, step, k));
        AT(a, m - 1, step, k) += c * (AT(a, m - 2, step, k) + AT(b, m - 2, step, k));
    }
    for (int i = 2; i < m - 1; i += 2)
        for (int k = 0; k < 3; k++)
            AT(a, i, step, k) += c * (AT(a, i - 1, step, k) + AT(a, i + 1, step, k));
}

static void scale(double *a, int m, long step, double even, double odd)
{
    for (int i = 0; i < m; i++)
        for (int k = 0; k < 3; k++)
            AT(a, i, step, k) *= (i & 1) ? odd : even;
}

/* Apply one step to both lines; even steps read only odd samples, so the
 * order within a step does not matter. */
static void step_pair(double *a, double *b, int m, long step, double c, int odd)
{
    if (odd) {
        lift_odd(a, m, step, c);
        if (b != a)
            lift_odd(b, m, step, c);
    } else {
        /* the borrowed odd samples are read before either line changes its
         * even samples, so a and b may be updated one after the other */
        lift_even(a, b, m, step, c);
        if (b != a)
            lift_even(b, a, m, step, c);
    }
}

void sgi97_lines_forward(double *a, double *b, int m, long step)
{
    step_pair(a, b, m, step, ALPHA, 1);
    step_pair(a, b, m, step, BETA, 0);
    step_pair(a, b, m, step, GAMMA, 1);
    step_pair(a, b, m, step, DELTA, 0);
    scale(a, m, step, 1.0 / KAPPA, KAPPA / 2.0);
    if (b != a)
        scale(b, m, step, 1.0 / KAPPA, KAPPA / 2.0);
}

void sgi97_lines_inverse(double *a, double *b, int m, long step)
{
    scale(a, m, step, KAPPA, 2.0 / KAPPA);
    if (b != a)
        scale(b, m, step, KAPPA, 2.0 / KAPPA);
    step_pair(a, b, m, step, -DELTA, 0);
    step_pair(a, b, m, step, -GAMMA, 1);
    step_pair(a, b, m, step, -BETA, 0);
    step_pair(a, b, m, step, -ALPHA, 1);
}

typedef void (*line_fn)(double *, double *, int, long);

/* Rows y and m-1-y continue into each other, as do columns x and m-1-x. */
static void rows(double *img, int n, int stride, int m, line_fn f)
{
    long step = (long)stride * 3;
    for (int y = 0; y <= (m - 1) / 2; y++)
        f(img + (long)y * stride * n * 3, img + (long)(m - 1 - y) * stride * n * 3, m, step);
}

static void cols(double *img, int n, int stride, int m, line_fn f)
{
    long step = (long)stride * n * 3;
    for (int x = 0; x <= (m - 1) / 2; x++)
        f(img + (long)x * stride * 3, img + (long)(m - 1 - x) * stride * 3, m, step);
}

void sgi97_forward_level(double *img, int n, int stride, int m)
{
    rows(img, n, stride, m, sgi97_lines_forward);
    cols(img, n, stride, m, sgi97_lines_forward);
}

void sgi97_inverse_level(double *img, int n, int stride, int m)
{
    cols(img, n, stride, m, sgi97_lines_inverse);
    rows(img, n, stride, m, sgi97_lines_inverse);
}
