/* ivec.c - integer 3-vectors for the local frames. */
#include "ivec.h"

/* Newton's steps from above: the first from 2^k, within a factor sqrt 2 of
 * the root, needs no division and lands within 6.1 %; two more leave at
 * most floor + 1 (all 2^32 inputs checked against a digit-by-digit root) */
uint32_t sgi_isqrt32(uint32_t v)
{
    if (v == 0)
        return 0;
    unsigned k = sgi_bit_length(v) >> 1;
    uint32_t r = ((1u << k) + (v >> k)) >> 1;
    r = (r + v / r) >> 1;
    r = (r + v / r) >> 1;
    return (uint64_t)r * r > v ? r - 1 : r;
}

int sgi_ivec_unit(sgi_ivec a, sgi_ivec *u)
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

void sgi_ivec_frame(sgi_ivec normal, sgi_ivec tangent, sgi_ivec f[3])
{
    tangent = sgi_ivec_fitted(tangent);
    if (sgi_ivec_unit(normal, &f[2]) && sgi_ivec_unit(sgi_ivec_cross(tangent, f[2]), &f[0])) {
        f[1] = sgi_ivec_down(sgi_ivec_cross(f[2], f[0]), SGI_IVEC_Q);
        return;
    }
    for (int i = 0; i < 3; i++)
        for (int k = 0; k < 3; k++)
            f[i].v[k] = i == k ? SGI_IVEC_ONE : 0;
}
