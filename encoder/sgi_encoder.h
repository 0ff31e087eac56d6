/*
 * sgi_encoder.h - the host encoder's coding stage: geometry image -> .sgi.
 *
 * Forward 9/7 or Butterfly wavelets with the spherical boundary rules, details in local
 * frames with the normal weighted over the tangential components,
 * embedded bit-plane coding of each level, and rate allocation to a byte
 * budget by truncation.
 */
#ifndef SGI_ENCODER_H
#define SGI_ENCODER_H

#include <stddef.h>
#include <stdint.h>

#include "sgi_format.h"

typedef struct {
    size_t max_bytes;     /* budget for the whole file (default 12000) */
    int levels;           /* wavelet levels, 1..grid_log2-1; 0 (default): down
                           * to the 5x5 level, i.e. 7 levels for 513x513 */
    double normal_weight; /* weight of the normal component (default 3) */
    int layers;           /* quality layers, 1..SGI_MAX_LAYERS, geometric from
                           * 800 bytes to the budget; 0 (default): at 800
                           * bytes and each 1.25 times the one before */
    int search;           /* 1 (default): also try the normal weight times 2/3
                           * and 4/3, and closed-loop frames (the details in
                           * the frames the decoder computes from the coarse
                           * levels it decodes), and keep the stream whose
                           * estimated surface error is least; 2: the weight
                           * as given, open and closed loop; 0: the weight
                           * as given, open loop */
    int rd_threshold;     /* 1 (default): code as zero, at each level's last
                           * bit plane in the file, the coefficients that
                           * would be significant there alone in their
                           * quadtree nodes and remove less error than their
                           * bits would elsewhere (packet_coder.h); 0: code
                           * every coefficient */
    unsigned wavelet;     /* SGI_WAVELET_CDF97_FLAT (default: 9/7 image
                           * wavelets), SGI_WAVELET_BUTTERFLY (lifted
                           * Butterfly spherical wavelets, for images of the
                           * regular octahedron), or 0: code with both and
                           * keep the stream whose estimated error is least */
    int min_axes;         /* a budget that decodes the image to less than half
                           * its extent along more than 3 - min_axes axes is
                           * refused (default 3: a point, a segment or a flat
                           * patch is refused; a part of several, small
                           * against the shape, may flatten: 1) */
} sgi_encode_params;

typedef struct {
    double seconds_transform, seconds_coding, seconds_rate, seconds_search;
    double normal_weight; /* of the stream kept */
    int closed_loop;      /* 1 when its frames are the decoder's */
    int wavelet;          /* SGI_WAVELET_* of the stream kept */
    double estimated_psnr; /* dB against the bounding-box diagonal, from the
                            * encoder's estimate of its surface error (with
                            * search or both wavelets; 0 without) */
    int levels; /* as used */
    size_t bytes;
    size_t header_bytes;
    int layers;
    size_t layer_end[SGI_MAX_LAYERS];          /* file bytes up to each layer's end */
    size_t packet_bytes[SGI_MAX_LEVELS + 1];   /* kept */
    size_t packet_coded[SGI_MAX_LEVELS + 1];   /* coded before truncation */
    int nplanes[SGI_MAX_LEVELS + 1];
} sgi_encode_stats;

void sgi_encode_defaults(sgi_encode_params *p);

/* Encode an n x n geometry image (xyz float triples, row-major, n = 2^k+1,
 * boundary twins equal).  On success returns 0 and a malloc'd stream in
 * *out / *out_len; on failure returns -1 with a message in err. */
int sgi_encode_image(const float *xyz, int n, const sgi_encode_params *params, uint8_t **out,
                     size_t *out_len, sgi_encode_stats *stats, char *err, size_t errlen);

#endif
