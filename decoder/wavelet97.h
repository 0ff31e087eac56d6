/*
 * wavelet97.h - inverse CDF 9/7 lifting in fixed point, in place (the
 * forward transform is encoder/wavelet97.c).
 *
 * The same lines-and-partners structure as the encoder's forward transform
 * (encoder/wavelet97.c): a row continues, past either end, into the row it
 * is paired with by the boundary rules, so one lifting pass over a row pair
 * is exact on the sphere.  Every step is 32-bit arithmetic with one rounded
 * high-word product, and every result saturates to the sample range, so no
 * input overflows.
 */
#ifndef SGI_DEC_WAVELET97_H
#define SGI_DEC_WAVELET97_H

#include <stdint.h>

/* Undo one 2D level on the m x m level grid at `stride` in an n x n image
 * of xyz int32 triples: columns first, then rows. */
void sgi97_inverse_fixed(int32_t *img, uint32_t n, uint32_t stride, uint32_t m);

/* (On an x86-64 host with AVX2, simd.h, the lines go eight values at a
 * time.) */

#endif
