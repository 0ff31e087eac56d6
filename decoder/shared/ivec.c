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
