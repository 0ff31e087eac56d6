/* ivec.c - integer 3-vectors for the local frames. */
#include "ivec.h"

int64_t sgi_ivec_shift(int64_t v, unsigned s)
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

uint64_t sgi_ivec_bits(sgi_ivec a)
{
    uint64_t any = 0;
    for (int k = 0; k < 3; k++)
        any |= a.v[k] < 0 ? (uint64_t)-a.v[k] : (uint64_t)a.v[k];
    return any;
}

unsigned sgi_ivec_fit(uint64_t bits)
{
    unsigned len = bit_length(bits);
    return len > 15 ? len - 15 : 0;
}

sgi_ivec sgi_ivec_down(sgi_ivec a, unsigned s)
{
    for (int k = 0; k < 3; k++)
        a.v[k] = sgi_ivec_shift(a.v[k], s);
    return a;
}

sgi_ivec sgi_ivec_cross(sgi_ivec a, sgi_ivec b)
{
    sgi_ivec c = {{a.v[1] * b.v[2] - a.v[2] * b.v[1], a.v[2] * b.v[0] - a.v[0] * b.v[2],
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

int sgi_ivec_unit(sgi_ivec a, sgi_ivec *u)
{
    a = sgi_ivec_down(a, sgi_ivec_fit(sgi_ivec_bits(a)));
    uint32_t l2 = (uint32_t)(a.v[0] * a.v[0] + a.v[1] * a.v[1] + a.v[2] * a.v[2]);
    uint32_t l = isqrt32(l2);
    if (l == 0)
        return 0;
    for (int k = 0; k < 3; k++)
        u->v[k] = (int32_t)a.v[k] * SGI_IVEC_ONE / (int32_t)l; /* |a| < 2^15: 32-bit */
    return 1;
}

void sgi_ivec_frame(sgi_ivec normal, sgi_ivec tangent, sgi_ivec f[3])
{
    tangent = sgi_ivec_down(tangent, sgi_ivec_fit(sgi_ivec_bits(tangent)));
    if (sgi_ivec_unit(normal, &f[2]) && sgi_ivec_unit(sgi_ivec_cross(tangent, f[2]), &f[0])) {
        f[1] = sgi_ivec_down(sgi_ivec_cross(f[2], f[0]), SGI_IVEC_Q);
        return;
    }
    for (int i = 0; i < 3; i++)
        for (int k = 0; k < 3; k++)
            f[i].v[k] = i == k ? SGI_IVEC_ONE : 0;
}
