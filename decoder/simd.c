/* simd.c - the switch of the host's AVX2 paths, and the zero-block skip. */
#include "simd.h"

static int simd_off; /* written only by sgi_use_simd: a decode only reads */

int sgi_simd(void)
{
#ifdef SGI_HAVE_AVX2
    return !simd_off && __builtin_cpu_supports("avx2");
#else
    return 0;
#endif
}

int sgi_use_simd(int on)
{
    simd_off = !on;
    return sgi_simd();
}

#ifdef SGI_HAVE_AVX2
#include <immintrin.h>

/* blocks of 24 ints: eight contiguous samples (pitch 3), or four samples
 * and what lies between them (pitch 6: masked out, and the block is taken
 * only where a sample follows it, so that it reads nothing past the n);
 * the plain loop after it finds the first nonzero sample in the block
 * where it stops */
__attribute__((target("avx2"))) static uint32_t zero_blocks_avx2(const int32_t *p, uint32_t pitch,
                                                                 uint32_t n)
{
    const __m256i ones = _mm256_set1_epi32(-1);
    __m256i m0 = ones, m1 = ones, m2 = ones;
    uint32_t per = 8, i = 0;
    if (pitch == 6) { /* the samples' ints among 0..23: 0-2, 6-8, 12-14, 18-20 */
        m0 = _mm256_setr_epi32(-1, -1, -1, 0, 0, 0, -1, -1);
        m1 = _mm256_setr_epi32(-1, 0, 0, 0, -1, -1, -1, 0);
        m2 = _mm256_setr_epi32(0, 0, -1, -1, -1, 0, 0, 0);
        per = 4;
    }
    for (; i + per + (pitch == 6) <= n; i += per, p += 24) {
        __m256i a = _mm256_and_si256(_mm256_loadu_si256((const __m256i *)(const void *)p), m0);
        __m256i b = _mm256_and_si256(_mm256_loadu_si256((const __m256i *)(const void *)(p + 8)), m1);
        __m256i c = _mm256_and_si256(_mm256_loadu_si256((const __m256i *)(const void *)(p + 16)), m2);
        __m256i any = _mm256_or_si256(_mm256_or_si256(a, b), c);
        if (!_mm256_testz_si256(any, any))
            break;
    }
    return i;
}

uint32_t sgi_zero_blocks(const int32_t *p, uint32_t pitch, uint32_t n)
{
    return (pitch == 3 || pitch == 6) && sgi_simd() ? zero_blocks_avx2(p, pitch, n) : 0;
}
#endif
