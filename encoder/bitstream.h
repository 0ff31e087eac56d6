/*
 * bitstream.h - writes a .sgi file: header, packet table, packets, CRC.
 */
#ifndef SGI_BITSTREAM_H
#define SGI_BITSTREAM_H

#include <stddef.h>
#include <stdint.h>

#include "packet_coder.h"

typedef struct {
    int grid_log2;
    int levels;
    unsigned normal_weight_q8;
    int quant_shift;
    float offset[3];
    float scale;
} sgi_stream_params;

/* Bytes of the header for these packet lengths (each packet entry: its
 * bit planes, and its length as LEB128). */
size_t sgi_header_bytes(int npackets, const size_t *len);

/* Assemble the stream from the first keep[p] bytes of each packet.
 * Returns a malloc'd buffer (length in *len), or NULL when out of memory. */
uint8_t *sgi_write_stream(const sgi_stream_params *sp, const sgi_packet *pk, const size_t *keep,
                          size_t *len);

#endif
