/*
 * closed_loop.h - what the encoder learns by decoding its own stream.
 *
 * The encoder has the decoder (libsgidec) at hand, so it can see exactly
 * what a decoder of its stream will reconstruct: the coarse levels from
 * which the decoder computes the local frames of the finer details, and
 * the final shape, whose error it can estimate to choose between codings.
 */
#ifndef SGI_CLOSED_LOOP_H
#define SGI_CLOSED_LOOP_H

#include <stddef.h>
#include <stdint.h>

/* An estimate of the surface error of `stream` against the n x n image
 * orig (coordinate units): the RMS of each decoded sample's offset along
 * the original surface's normal there (central differences on the grid).
 * An offset along the surface hardly changes the distance between the
 * surfaces, which a sample error would count in full.  -1 when out of
 * memory. */
double sgi_surface_error(const double *orig, const uint8_t *stream, size_t len, int n);

/* The extent of `stream`'s decode along each axis, as a fraction of the
 * extent of `orig` (the image in coordinate units): what tells a shape
 * from the point or segment a too small budget decodes to.  0, or -1 when
 * out of memory. */
int sgi_decoded_extent(const double *orig, const uint8_t *stream, size_t len, int n, double ratio[3]);

/* Closed-loop frames: img = wave (the transform with its details in x, y,
 * z) with every detail put into the frame a decoder of `stream` computes
 * from the coarse level it decodes, instead of the exact coarse level's
 * frame (the frames of `wavelet`, SGI_WAVELET_*).  0, or -1 when out of
 * memory. */
int sgi_decoder_frames(double *img, const double *wave, const uint8_t *stream, size_t len, int n,
                       int levels, unsigned wavelet);

#endif
