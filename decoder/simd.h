/*
 * simd.h - the host's AVX2 paths (9/7 lifting, passing zero samples):
 * built on x86-64 with GCC or Clang unless -DSGI_NO_SIMD, taken where the
 * processor has AVX2.  Each gives the portable C's bits (tests compare
 * them); on a Cortex-M, and elsewhere, the portable C alone.
 */
#ifndef SGI_DEC_SIMD_H
#define SGI_DEC_SIMD_H

#include <stdint.h>

#if defined(__x86_64__) && defined(__GNUC__) && !defined(SGI_NO_SIMD)
#define SGI_HAVE_AVX2 1
#endif

/* 1 when the AVX2 paths run (the processor is asked each time: a load and
 * a test), 0 otherwise */
int sgi_simd(void);

/* sgi_use_simd(0) keeps to the portable C, sgi_use_simd(1) goes back to
 * AVX2 where the processor has it (for the tests; not to be called while
 * another thread decodes).  Returns sgi_simd(). */
int sgi_use_simd(int on);

/* With AVX2 (and 0 without): how many of the n samples from p on, `pitch`
 * ints apart, lie in all-zero blocks of 24 ints before the first block that
 * is not, for the finest level's pitches 3 and 6 (0 for others). */
uint32_t sgi_zero_blocks(const int32_t *p, uint32_t pitch, uint32_t n);

/* How many of the n samples from p on, `pitch` ints apart, have all three
 * words zero before the first that has not: most detail samples of a fine
 * level are zero, and the passes after the scan skip them in blocks where
 * the host has AVX2 (inline: a nonzero sample costs one test, and on a
 * Cortex-M it is the plain loop). */
static inline uint32_t sgi_zero_samples(const int32_t *p, uint32_t pitch, uint32_t n)
{
    uint32_t i = 0;
    if (n == 0 || (p[0] | p[1] | p[2]))
        return 0;
#ifdef SGI_HAVE_AVX2
    i = sgi_zero_blocks(p, pitch, n);
    p += i * pitch;
#endif
    for (; i < n && !(p[0] | p[1] | p[2]); i++)
        p += pitch;
    return i;
}

#endif
