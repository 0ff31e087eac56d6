/*
 * bitstream.h - writes a .sgi file: header, then the quality layers, each a
 * table and one piece of every level's packet (docs/FORMAT.md).
 */
#ifndef SGI_BITSTREAM_H
#define SGI_BITSTREAM_H

#include <stddef.h>
#include <stdint.h>

#include "packet_coder.h"
#include "sgi_format.h"

typedef struct {
    int grid_log2;
    int levels;
    unsigned normal_weight_q8;
    int quant_shift;
    unsigned recon_q4;
    float offset[3];
    float scale;
    unsigned wavelet; /* SGI_WAVELET_* */
} sgi_stream_params;

/* Where the packets are cut: layers 0 .. j hold the first cut[j][p] bytes
 * of packet p (non-decreasing in j). */
typedef struct {
    int npackets; /* levels + 1 */
    int nlayers;
    size_t cut[SGI_MAX_LAYERS][SGI_MAX_LEVELS + 1];
} sgi_layout;

/* Bytes of the header of a stream with this payload. */
size_t sgi_header_bytes(int npackets, size_t payload);

/* Bytes of the table of a layer that takes packet p from from[p] to to[p]
 * bytes. */
size_t sgi_layer_table_bytes(int npackets, const size_t *from, const size_t *to);

/* What the layers below layer j hold of each packet (zeros for layer 0). */
const size_t *sgi_layout_below(const sgi_layout *lo, int j);

/* Bytes of the tables of the first `layers` layers; of those layers, tables
 * and pieces. */
size_t sgi_tables_bytes(const sgi_layout *lo, int layers);
size_t sgi_layers_bytes(const sgi_layout *lo, int layers);

/* Assemble the stream.  Returns a malloc'd buffer (length in *len), or NULL
 * when out of memory. */
uint8_t *sgi_write_stream(const sgi_stream_params *sp, const sgi_packet *pk, const sgi_layout *lo,
                          size_t *len);

/* A part of a file of several parts or with holes (version 4): the
 * version 3 stream v3[0 .. len) with the part fields (index `part` of
 * `parts`) and the hole mask (mask_log2, 0 for none, and its coded bytes)
 * in its header.  Returns a malloc'd buffer (its length in *out_len), or
 * NULL when v3 is not a whole stream or out of memory. */
uint8_t *sgi_write_part(const uint8_t *v3, size_t len, unsigned part, unsigned parts,
                        unsigned mask_log2, const uint8_t *mask, size_t mask_len, size_t *out_len);

/* Bytes the part fields add to a stream (those of a mask of mask_len
 * bytes among them). */
size_t sgi_part_overhead(size_t mask_len);

#endif
