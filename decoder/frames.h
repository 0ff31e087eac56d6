/*
 * frames.h - local tangential frames in integers (decoder side).
 *
 * Detail coefficients arrive as (X, Y, N) components in the frame of the
 * coarse level around them; this turns them back into x, y, z.  Unit
 * vectors are Q14; normalisation is an integer square root and divisions.
 */
#ifndef SGI_DEC_FRAMES_H
#define SGI_DEC_FRAMES_H

#include <stdint.h>

/* Rotate every detail sample of the m x m level grid (odd positions; the
 * even ones hold the coarse level) from its local frame to x, y, z, with
 * the frames of the stream's wavelet (SGI_WAVELET_*). */
void sgi_frames_to_xyz(int32_t *img, uint32_t n, uint32_t stride, uint32_t m, unsigned wavelet);

#endif
