/*
 * packet_coder.h - codes one wavelet level into an embedded packet.
 *
 * The quantised coefficients are walked in the bit-plane order of
 * decoder/scan.c and range coded.  Alongside the bytes the coder records,
 * for every byte count T, how much weighted squared error a decoder that
 * holds only the first T bytes has removed: the packet's rate-distortion
 * curve, from which the rate allocator picks a truncation point.
 */
#ifndef SGI_PACKET_CODER_H
#define SGI_PACKET_CODER_H

#include <stddef.h>
#include <stdint.h>

#include "sgi_format.h"

typedef struct {
    uint8_t *bytes;  /* the coded packet */
    size_t len;
    double *gain;    /* gain[T], T = 0 .. len: error removed by T bytes */
    double total;    /* error of the level when nothing is decoded */
    int nplanes;
    uint64_t symbols;
    int8_t *plane_at; /* plane_at[T], T = 0 .. len: the bit plane the scan is in
                       * when a decoder has T bytes */
} sgi_packet;

typedef struct {
    const double *coef; /* n x n xyz: low band and frame-space details */
    int n;              /* full grid size */
    int grid_log2;      /* n = 2^grid_log2 + 1 */
    int levels;
    unsigned normal_weight_q8;
    int quant_shift;
    unsigned recon_q4;  /* where the decoder reconstructs in an interval */
    unsigned wavelet;   /* SGI_WAVELET_*: whose step table */
} sgi_coef_image;

/* Quantiser step (coordinate units) of a tree of `level`. */
double sgi_tree_step(const sgi_coef_image *ci, int level, int band, int normal);

/* Largest quantised magnitude over all levels (to choose quant_shift). */
double sgi_max_quantized(const sgi_coef_image *ci);

/* Rate-distortion thresholding: at each level's last bit plane in the file,
 * a coefficient that becomes significant there alone in its quadtree nodes
 * is coded as zero when the error it removes is worth less than the bits it
 * costs.  Its bits buy more elsewhere: in a quadtree scan a lone
 * coefficient pays for every node it alone turns on. */
typedef struct {
    int plane[SGI_MAX_LEVELS + 1]; /* per level: the plane of the file's cut, -1: none */
    double gain_per_bit;           /* error a bit removes there (the allocation's slope) */
} sgi_threshold;

/* Code level `level` (0 = low band), stopping once a decoder would need more
 * than cap bytes, thresholded by th (NULL: every coefficient as it is).
 * Returns 0, or -1 when out of memory. */
int sgi_code_packet(const sgi_coef_image *ci, int level, size_t cap, const sgi_threshold *th,
                    sgi_packet *out);

void sgi_packet_free(sgi_packet *p);

#endif
