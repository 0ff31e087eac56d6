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

typedef struct {
    int64_t v[3];
} sgi_ivec;

/* Round toward zero by 2^s (the same for either sign). */
int64_t sgi_ivec_shift(int64_t v, unsigned s);

/* The OR of a's component magnitudes: as many bits as the largest. */
uint64_t sgi_ivec_bits(sgi_ivec a);

/* The shift that brings magnitudes of these bits (an OR of them) under
 * 2^15, so that a cross product of two such vectors fits in 32 bits. */
unsigned sgi_ivec_fit(uint64_t bits);

/* Every component shifted down by s. */
sgi_ivec sgi_ivec_down(sgi_ivec a, unsigned s);

sgi_ivec sgi_ivec_cross(sgi_ivec a, sgi_ivec b);

/* a in Q14 unit length into *u; 0 (and *u untouched) when a vanishes. */
int sgi_ivec_unit(sgi_ivec a, sgi_ivec *u);

/* Frame rows f[0..2] = X, Y, N from a normal direction and a tangent:
 * N = unit(normal), X = unit(tangent x N), Y = N x X.  The identity when
 * either vanishes or they are parallel. */
void sgi_ivec_frame(sgi_ivec normal, sgi_ivec tangent, sgi_ivec f[3]);

#endif
