/*
 * wavelet97.h - CDF 9/7 lifting in double precision with the spherical
 * boundary rules (the encoder's forward transform and a reference inverse).
 *
 * Samples are xyz triples; a level grid of m x m samples sits in an n x n
 * image at a stride.  Normalisation: the low band has DC gain 1 (a coarse
 * level is itself a geometry image in the same units), the high band is
 * scaled by K/2; the decoder's fixed-point inverse uses the same convention.
 */
#ifndef SGI_ENC_WAVELET97_H
#define SGI_ENC_WAVELET97_H

/* One 1D lifting pass over a line of odd length m, samples `step` doubles
 * apart; `partner` is the line the boundary rules continue into (equal to
 * `line` for a self-symmetric line).  Both lines are transformed. */
void sgi97_lines_forward(double *line, double *partner, int m, long step);
void sgi97_lines_inverse(double *line, double *partner, int m, long step);

/* One 2D level on the m x m level grid (samples at `stride` in an n x n
 * image of xyz triples): rows then columns, forward; the reverse inverse. */
void sgi97_forward_level(double *img, int n, int stride, int m);
void sgi97_inverse_level(double *img, int n, int stride, int m);

#endif
