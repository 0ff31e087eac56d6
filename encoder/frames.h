/*
 * frames.h - local tangential frames in double precision (encoder side).
 *
 * The same frames as decoder/frames.c, computed from the coarse level the
 * forward transform just produced: detail vectors go from x, y, z into
 * (X, Y, N) components so that the normal one can be weighted and coded
 * apart from the tangential ones.
 */
#ifndef SGI_ENC_FRAMES_H
#define SGI_ENC_FRAMES_H

#include <stdint.h>

/* Rotate every detail sample of the m x m level grid at `stride` in an
 * n x n image of xyz doubles into its local frame. */
void sgi_frames_from_xyz(double *img, int n, int stride, int m);

/* The same, with the frames taken from the coarse samples (even positions
 * of the level grid) of another image: the coarse level a decoder will
 * have, for closed-loop coding. */
void sgi_frames_from_coarse(double *img, const double *coarse, int n, int stride, int m);

/* The Butterfly's frames (decoder/shared/butterfly.h), from the coarse
 * samples of an int32 image of the same layout: the very frames a decoder
 * computes from the same coarse level. */
void sgi_frames_bfly_from_coarse(double *img, const int32_t *coarse, int n, int stride, int m);

#endif
