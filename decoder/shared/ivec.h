/*
 * ivec.h - integer 3-vectors for the local frames (Q14 unit vectors).
 *
 * Both wavelets' frames are built from differences of decoded samples with
 * cross products and normalisation, in integers only, so that the decoder
 * needs no floating point and the encoder can compute the very same frames.
 */
#ifndef SGI_IVEC_H
#define SGI_IVEC_H

#include <stdint.h>

#define SGI_IVEC_Q 14
#define SGI_IVEC_ONE (1 << SGI_IVEC_Q)

/* Components are 32-bit: sums of two differences of samples (under 2^30 in
 * the sample range, sgi_format.h), or fitted and Q14 vectors. */
typedef struct {
    int32_t v[3];
} sgi_ivec;

/* bits needed for v (0 for 0) */
static inline unsigned sgi_bit_length(uint64_t v)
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

/* Round toward zero by 2^s (the same for either sign): a negative value is
 * raised by 2^s - 1 first, which needs no branch. */
static inline int64_t sgi_ivec_shift(int64_t v, unsigned s)
{
    return (v + (int64_t)((uint64_t)(v >> 63) & ((1ull << s) - 1u))) >> s;
}

static inline int32_t sgi_ivec_shift32(int32_t v, unsigned s)
{
    return (v + (int32_t)((uint32_t)(v >> 31) & ((1u << s) - 1u))) >> s;
}

/* The OR of the magnitudes of n values: as many bits as the largest. */
static inline uint64_t sgi_bits_of(const int64_t *v, int n)
{
    uint64_t any = 0;
    for (int k = 0; k < n; k++)
        any |= v[k] < 0 ? 0u - (uint64_t)v[k] : (uint64_t)v[k];
    return any;
}

static inline uint32_t sgi_abs32(int32_t v)
{
    return v < 0 ? 0u - (uint32_t)v : (uint32_t)v;
}

/* (the small loops here are written out: a compiler at -O2 need not) */
static inline uint32_t sgi_ivec_bits(sgi_ivec a)
{
    return sgi_abs32(a.v[0]) | sgi_abs32(a.v[1]) | sgi_abs32(a.v[2]);
}

/* The shift that brings magnitudes of these bits (an OR of them) under
 * 2^15, so that a cross product of two such vectors fits in 32 bits. */
static inline unsigned sgi_ivec_fit(uint64_t bits)
{
    unsigned len = sgi_bit_length(bits);
    return len > 15 ? len - 15 : 0;
}

/* Every component shifted down by s. */
static inline sgi_ivec sgi_ivec_down(sgi_ivec a, unsigned s)
{
    sgi_ivec d = {{sgi_ivec_shift32(a.v[0], s), sgi_ivec_shift32(a.v[1], s),
                   sgi_ivec_shift32(a.v[2], s)}};
    return d;
}

/* a brought under 2^15 */
static inline sgi_ivec sgi_ivec_fitted(sgi_ivec a)
{
    return sgi_ivec_down(a, sgi_ivec_fit(sgi_ivec_bits(a)));
}

/* (a - b) + (c - d) of four samples' xyz: under 2^30 in the sample range */
static inline sgi_ivec sgi_ivec_diff2(const int32_t *a, const int32_t *b, const int32_t *c,
                                      const int32_t *d)
{
    sgi_ivec v = {{a[0] - b[0] + (c[0] - d[0]), a[1] - b[1] + (c[1] - d[1]),
                   a[2] - b[2] + (c[2] - d[2])}};
    return v;
}

/* a x b for components under 2^15 (fitted, or Q14 units): each product is
 * under 2^30, the result under 2^31 */
static inline sgi_ivec sgi_ivec_cross(sgi_ivec a, sgi_ivec b)
{
    sgi_ivec c = {{a.v[1] * b.v[2] - a.v[2] * b.v[1], a.v[2] * b.v[0] - a.v[0] * b.v[2],
                   a.v[0] * b.v[1] - a.v[1] * b.v[0]}};
    return c;
}

/* floor(sqrt(v)) */
uint32_t sgi_isqrt32(uint32_t v);

/* a in Q14 unit length into *u; 0 (and *u untouched) when a vanishes. */
static inline int sgi_ivec_unit(sgi_ivec a, sgi_ivec *u)
{
    a = sgi_ivec_fitted(a);
    int32_t a0 = a.v[0], a1 = a.v[1], a2 = a.v[2]; /* |a| < 2^15 */
    uint32_t l = sgi_isqrt32((uint32_t)(a0 * a0) + (uint32_t)(a1 * a1) + (uint32_t)(a2 * a2));
    if (l == 0)
        return 0;
    u->v[0] = a0 * SGI_IVEC_ONE / (int32_t)l;
    u->v[1] = a1 * SGI_IVEC_ONE / (int32_t)l;
    u->v[2] = a2 * SGI_IVEC_ONE / (int32_t)l;
    return 1;
}

/* Frame rows f[0..2] = X, Y, N from a normal direction and a tangent:
 * N = unit(normal), X = unit(tangent x N), Y = N x X.  The identity when
 * either vanishes or they are parallel.  (Inline: the frames are the hot
 * loop of a detail-rich level.) */
static inline void sgi_ivec_frame(sgi_ivec normal, sgi_ivec tangent, sgi_ivec f[3])
{
    tangent = sgi_ivec_fitted(tangent);
    if (sgi_ivec_unit(normal, &f[2]) && sgi_ivec_unit(sgi_ivec_cross(tangent, f[2]), &f[0])) {
        f[1] = sgi_ivec_down(sgi_ivec_cross(f[2], f[0]), SGI_IVEC_Q);
        return;
    }
    static const sgi_ivec identity[3] = {{{SGI_IVEC_ONE, 0, 0}}, {{0, SGI_IVEC_ONE, 0}},
                                         {{0, 0, SGI_IVEC_ONE}}};
    f[0] = identity[0];
    f[1] = identity[1];
    f[2] = identity[2];
}

#endif
