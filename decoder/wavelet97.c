/* wavelet97.c - fixed-point inverse 9/7 lifting with the boundary rules. */
#include "wavelet97.h"

#include "sgi_format.h"
#include "simd.h"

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

/* The same steps eight values at a time with AVX2, where the host has it
 * (simd.h): the finest level's columns as runs of contiguous samples, its
 * rows and the next level's columns (samples 6 values apart) as runs of 24
 * values, the coarser lines one sample in each group of eight; the same
 * bits as lift() and scaled_lift() (tests/test_wavelet.c compares them at
 * every level spacing). */
#ifdef SGI_HAVE_AVX2
#include <immintrin.h>

/* the rounded high words of the even and odd 64-bit lane sums */
__attribute__((target("avx2"))) static inline __m256i high_words(__m256i even, __m256i odd)
{
    const __m256i half = _mm256_set1_epi64x(0x80000000ll);
    even = _mm256_srli_epi64(_mm256_add_epi64(even, half), 32);
    odd = _mm256_add_epi64(odd, half);
    return _mm256_blend_epi32(even, odd, 0xAA);
}

/* one step on eight values x from their neighbours a and b */
__attribute__((target("avx2"))) static inline __m256i step8(__m256i x, __m256i a, __m256i b,
                                                            int32_t scale, int32_t c)
{
    const __m256i lo = _mm256_set1_epi32(SGI_SAMPLE_MIN), hi = _mm256_set1_epi32(SGI_SAMPLE_MAX);
    __m256i s4 = _mm256_slli_epi32(_mm256_add_epi32(a, b), 2), s4o = _mm256_srli_epi64(s4, 32), r;
    if (scale) {
        const __m256i vscale = _mm256_set1_epi32(scale), vneg = _mm256_set1_epi32(-c);
        __m256i x4 = _mm256_slli_epi32(x, 2), x4o = _mm256_srli_epi64(x4, 32);
        __m256i even = _mm256_add_epi64(_mm256_mul_epi32(x4, vscale), _mm256_mul_epi32(s4, vneg));
        __m256i odd = _mm256_add_epi64(_mm256_mul_epi32(x4o, vscale), _mm256_mul_epi32(s4o, vneg));
        r = high_words(even, odd);
    } else {
        const __m256i vc = _mm256_set1_epi32(c);
        r = _mm256_sub_epi32(x, high_words(_mm256_mul_epi32(s4, vc), _mm256_mul_epi32(s4o, vc)));
    }
    return _mm256_min_epi32(_mm256_max_epi32(r, lo), hi);
}

#define LOAD(q) _mm256_loadu_si256((const __m256i *)(const void *)(q))
#define STORE(q, v) _mm256_storeu_si256((__m256i *)(void *)(q), v)

/* n contiguous values; returns how many it did (a multiple of 8) */
__attribute__((target("avx2"))) static uint32_t run_avx2(int32_t *p, const int32_t *a,
                                                         const int32_t *b, uint32_t n,
                                                         int32_t scale, int32_t c)
{
    uint32_t j = 0;
    for (; j + 8 <= n; j += 8)
        STORE(p + j, step8(LOAD(p + j), LOAD(a + j), LOAD(b + j), scale, c));
    return j;
}

/* n samples, `pitch` values apart (6 or more) from p, a and b on: a group
 * of eight values holds one target sample (3 values), the rest is stored
 * back unchanged.  The next group is loaded before this one is stored (no
 * load waits on a store it overlaps); a group reads 5 values past its
 * sample, so the caller leaves the line's last sample out. */
__attribute__((target("avx2"))) static void strided_avx2(int32_t *p, const int32_t *a,
                                                         const int32_t *b, int32_t pitch,
                                                         uint32_t n, int32_t scale, int32_t c)
{
    __m256i x = LOAD(p), va = LOAD(a), vb = LOAD(b);
    for (uint32_t i = 0; i < n; i++, p += pitch, a += pitch, b += pitch) {
        __m256i xn = x, an = va, bn = vb;
        if (i + 1 < n) {
            xn = LOAD(p + pitch);
            an = LOAD(a + pitch);
            bn = LOAD(b + pitch);
        }
        STORE(p, _mm256_blend_epi32(x, step8(x, va, vb, scale, c), 0x07));
        x = xn;
        va = an;
        vb = bn;
    }
}

/* n samples 6 values apart from p on, each from the values 6 apart from a
 * and b on (a finest-level line: a = p - 3, b = p + 3; a column of the next
 * level: the rows either side): every value of a run of 24 (four samples
 * and what lies between) is lifted, and only the samples' are stored.  Each
 * run is loaded before the one before it is stored (a line's neighbours
 * overlap that store), and a run reads up to 6 values past its last sample,
 * so the last samples are left to the caller; returns how many it did (a
 * multiple of four). */
__attribute__((target("avx2"))) static uint32_t run24_avx2(int32_t *p, const int32_t *a,
                                                          const int32_t *b, uint32_t n,
                                                          int32_t scale, int32_t c)
{
    uint32_t runs = n >= 5 ? (2 * n - 9) / 8 + 1 : 0; /* 24 r + 27 <= 6 n values */
    if (runs == 0)
        return 0;
    __m256i x0 = LOAD(p), x1 = LOAD(p + 8), x2 = LOAD(p + 16);
    __m256i a0 = LOAD(a), a1 = LOAD(a + 8), a2 = LOAD(a + 16);
    __m256i b0 = LOAD(b), b1 = LOAD(b + 8), b2 = LOAD(b + 16);
    for (uint32_t r = 0; r < runs; r++, p += 24, a += 24, b += 24) {
        __m256i o0 = _mm256_blend_epi32(x0, step8(x0, a0, b0, scale, c), 0xC7);
        __m256i o1 = _mm256_blend_epi32(x1, step8(x1, a1, b1, scale, c), 0x71);
        __m256i o2 = _mm256_blend_epi32(x2, step8(x2, a2, b2, scale, c), 0x1C);
        if (r + 1 < runs) {
            x0 = LOAD(p + 24), x1 = LOAD(p + 32), x2 = LOAD(p + 40);
            a0 = LOAD(a + 24), a1 = LOAD(a + 32), a2 = LOAD(a + 40);
            b0 = LOAD(b + 24), b1 = LOAD(b + 32), b2 = LOAD(b + 40);
        }
        STORE(p, o0);
        STORE(p + 8, o1);
        STORE(p + 16, o2);
    }
    return 4 * runs;
}
#define VEC_ON() sgi_simd() /* the processor is asked */
#define RUN_VEC run_avx2
#define STRIDED_VEC strided_avx2
#endif

/* The same steps four values at a time in WebAssembly's SIMD128 (built
 * with -msimd128: `make web`): the products as two extended multiplies,
 * their rounded high words picked by one shuffle (no 64-bit shift, which
 * SIMD128 engines emulate); contiguous runs four values a vector, strided
 * samples one a vector (three lanes kept).  The same bits as lift() and
 * scaled_lift() (the browser tests compare the decode with the native
 * one's checksum). */
#ifdef __wasm_simd128__
#include <wasm_simd128.h>

static inline v128_t step4(v128_t x, v128_t a, v128_t b, int32_t scale, int32_t c)
{
    const v128_t half = wasm_i64x2_splat(0x80000000ll);
    v128_t s4 = wasm_i32x4_shl(wasm_i32x4_add(a, b), 2), lo, hi, r;
    if (scale) {
        v128_t x4 = wasm_i32x4_shl(x, 2), vs = wasm_i32x4_splat(scale), vn = wasm_i32x4_splat(-c);
        lo = wasm_i64x2_add(wasm_i64x2_extmul_low_i32x4(x4, vs), wasm_i64x2_extmul_low_i32x4(s4, vn));
        hi = wasm_i64x2_add(wasm_i64x2_extmul_high_i32x4(x4, vs), wasm_i64x2_extmul_high_i32x4(s4, vn));
        r = wasm_i32x4_shuffle(wasm_i64x2_add(lo, half), wasm_i64x2_add(hi, half), 1, 3, 5, 7);
    } else {
        v128_t vc = wasm_i32x4_splat(c);
        lo = wasm_i64x2_add(wasm_i64x2_extmul_low_i32x4(s4, vc), half);
        hi = wasm_i64x2_add(wasm_i64x2_extmul_high_i32x4(s4, vc), half);
        r = wasm_i32x4_sub(x, wasm_i32x4_shuffle(lo, hi, 1, 3, 5, 7));
    }
    return wasm_i32x4_min(wasm_i32x4_max(r, wasm_i32x4_splat(SGI_SAMPLE_MIN)),
                          wasm_i32x4_splat(SGI_SAMPLE_MAX));
}

/* n contiguous values; returns how many it did (a multiple of 4) */
static uint32_t run_simd128(int32_t *p, const int32_t *a, const int32_t *b, uint32_t n,
                            int32_t scale, int32_t c)
{
    uint32_t j = 0;
    for (; j + 4 <= n; j += 4)
        wasm_v128_store(p + j, step4(wasm_v128_load(p + j), wasm_v128_load(a + j),
                                     wasm_v128_load(b + j), scale, c));
    return j;
}

/* n samples `pitch` values apart (6 or more), one a vector: each reads one
 * value past its sample (and stores it back unchanged), so the caller
 * leaves the line's last sample out */
static void strided_simd128(int32_t *p, const int32_t *a, const int32_t *b, int32_t pitch,
                            uint32_t n, int32_t scale, int32_t c)
{
    /* the next sample loaded before this one is stored: a load that
     * overlaps the store before it waits for it */
    const v128_t keep = wasm_i32x4_make(-1, -1, -1, 0);
    v128_t x = wasm_v128_load(p), va = wasm_v128_load(a), vb = wasm_v128_load(b);
    for (uint32_t i = 0; i < n; i++, p += pitch, a += pitch, b += pitch) {
        v128_t xn = x, an = va, bn = vb;
        if (i + 1 < n)
            xn = wasm_v128_load(p + pitch), an = wasm_v128_load(a + pitch), bn = wasm_v128_load(b + pitch);
        wasm_v128_store(p, wasm_v128_bitselect(step4(x, va, vb, scale, c), x, keep));
        x = xn, va = an, vb = bn;
    }
}
#define VEC_ON() 1 /* built in */
#define RUN_VEC run_simd128
#define STRIDED_VEC strided_simd128
#endif

/* One lifting step on n samples (xyz triples): p_i from a_i and b_i, each
 * walking by its own stride in ints (negative for a mirrored partner line),
 * none of them written by the others; scale != 0 folds in the band
 * scaling.  The three components unrolled, the loop the only branch. */
static void samples_step(int32_t *p, const int32_t *a, const int32_t *b, int32_t ps, int32_t as,
                         int32_t bs, uint32_t n, int32_t scale, int32_t c)
{
#if defined(SGI_HAVE_AVX2) || defined(__wasm_simd128__)
    int vec = VEC_ON();
    if (ps == 3 && as == 3 && bs == 3 && vec) { /* contiguous: 3 n values */
        for (uint32_t j = RUN_VEC(p, a, b, 3 * n, scale, c); j < 3 * n; j++) /* the last few */
            p[j] = scale ? scaled_lift(p[j], scale, a[j], b[j], c) : lift(p[j], a[j], b[j], c);
        return;
    }
#ifdef SGI_HAVE_AVX2
    if (ps == 6 && as == 6 && bs == 6 && vec) { /* four samples in three groups */
        uint32_t done = run24_avx2(p, a, b, n, scale, c);
        p += 6 * done, a += 6 * done, b += 6 * done, n -= done;
    }
#endif
    if (ps >= 6 && as == ps && bs == ps && n > 1 && vec) { /* one sample a group */
        STRIDED_VEC(p, a, b, ps, n - 1, scale, c);
        p += (n - 1) * ps, a += (n - 1) * ps, b += (n - 1) * ps, n = 1;
    }
#endif
    if (scale) {
        for (; n; n--, p += ps, a += as, b += bs) {
            p[0] = scaled_lift(p[0], scale, a[0], b[0], c);
            p[1] = scaled_lift(p[1], scale, a[1], b[1], c);
            p[2] = scaled_lift(p[2], scale, a[2], b[2], c);
        }
    } else {
        for (; n; n--, p += ps, a += as, b += bs) {
            p[0] = lift(p[0], a[0], b[0], c);
            p[1] = lift(p[1], a[1], b[1], c);
            p[2] = lift(p[2], a[2], b[2], c);
        }
    }
}

/* n samples of a line, 2 step ints apart from p on, each from its
 * neighbours step ints either side */
static void line_run(int32_t *p, int32_t step, uint32_t n, int32_t scale, int32_t c)
{
    samples_step(p, p - step, p + step, 2 * step, 2 * step, 2 * step, n, scale, c);
}

/* One step along a line of m samples `step` ints apart: the odd samples
 * from their even neighbours, or the even ones from their odd neighbours,
 * an end's missing neighbour the partner line's (x -> m-1-x). */
static void line_step(int32_t *l, const int32_t *partner, uint32_t m, int32_t step, int odd,
                      int32_t scale, int32_t c)
{
    if (odd) {
        line_run(l + step, step, (m - 1) / 2, scale, c);
        return;
    }
    int32_t *last = l + (int32_t)(m - 1) * step;
    samples_step(l, partner + step, l + step, 0, 0, 0, 1, scale, c);
    samples_step(last, last - step, partner + (int32_t)(m - 2) * step, 0, 0, 0, 1, scale, c);
    line_run(l + 2 * step, step, (m - 3) / 2, scale, c);
}

/* the four steps, in order; each on both lines of a pair before the next
 * (the even step reads the partner's odd samples before they change) */
static const int32_t step_scale[4] = {Q_KAPPA, Q_2_KAPPA, 0, 0};
static const int32_t step_c[4] = {Q_DELTA_2_KAPPA, Q_GAMMA, Q_BETA, Q_ALPHA};

static void lines_inverse(int32_t *a, int32_t *b, uint32_t m, int32_t step)
{
    for (int k = 0; k < 4; k++) {
        line_step(a, b, m, step, k & 1, step_scale[k], step_c[k]);
        if (b != a)
            line_step(b, a, m, step, k & 1, step_scale[k], step_c[k]);
    }
}

/* Lifting step k down every column at once, on row y (of the step's
 * parity) from the rows above and below.  An end row's missing neighbour is
 * the partner column's (x -> m-1-x), as in lines_inverse. */
static void column_row_step(int32_t *img, uint32_t m, int32_t col_step, int32_t row_step,
                            uint32_t y, int k)
{
    int32_t back = (int32_t)(m - 1) * row_step; /* the last sample of a row */
    int32_t *row = img + (int32_t)y * col_step;
    if (y == 0)
        samples_step(row, row + col_step + back, row + col_step, row_step, -row_step, row_step, m,
                     step_scale[k], step_c[k]);
    else if (y + 1 == m)
        samples_step(row, row - col_step, row - col_step + back, row_step, row_step, -row_step, m,
                     step_scale[k], step_c[k]);
    else
        samples_step(row, row - col_step, row + col_step, row_step, row_step, row_step, m,
                     step_scale[k], step_c[k]);
}

/* The four column steps in one sweep down the rows, so that a level much
 * larger than the cache passes through it once, not four times: at even row
 * y, step 0 on row y, step 1 on y - 1, step 2 on y - 2, step 3 on y - 3.
 * Each reads rows the step before has just finished (y - 1's step 1 reads
 * y - 2 and y after step 0) and no row a later step has changed yet, so
 * every sample sees the same values as in four whole passes. */
static void columns_inverse(int32_t *img, uint32_t m, int32_t col_step, int32_t row_step)
{
    for (uint32_t y = 0; y <= m + 1; y += 2)
        for (int k = 0; k < 4; k++)
            if (y >= (uint32_t)k && y - (uint32_t)k < m)
                column_row_step(img, m, col_step, row_step, y - (uint32_t)k, k);
}

void sgi97_inverse_fixed(int32_t *img, uint32_t n, uint32_t stride, uint32_t m)
{
    int32_t col_step = (int32_t)(stride * n * 3), row_step = (int32_t)(stride * 3);
    /* the same steps as lines_inverse, in the same order per sample */
    columns_inverse(img, m, col_step, row_step);
    for (uint32_t y = 0; y <= (m - 1) / 2; y++)
        lines_inverse(img + (int32_t)y * col_step, img + (int32_t)(m - 1 - y) * col_step, m, row_step);
}
