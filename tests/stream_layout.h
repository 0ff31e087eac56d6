/* stream_layout.h - where a stream's layers lie, for tests that damage
 * the pieces and keep the tables (host and Cortex-M4 tests). */
#ifndef SGI_TEST_STREAM_LAYOUT_H
#define SGI_TEST_STREAM_LAYOUT_H

#include "sgi_decoder.h"

/* Walk the layer tables of s[0..len): end[j] = the offset where layer j
 * ends; piece[i] = 1 for bytes of a piece (when piece is not NULL), 0 for
 * the header and the tables.  Returns the layers found whole. */
static inline unsigned th_layout(const uint8_t *s, uint32_t len, uint32_t *end, uint8_t *piece)
{
    sgi_info in;
    if (sgi_read_header(s, len, &in) != SGI_OK)
        return 0;
    uint32_t pos = in.header_bytes + in.mask_bytes, left = in.payload_bytes;
    for (uint32_t i = 0; piece && i < len; i++)
        piece[i] = 0;
    unsigned j = 0;
    for (; j < in.layers; j++) {
        sgi_layer ly;
        if (pos > len || sgi_read_layer(s + pos, len - pos, &in, j, left, &ly) != SGI_OK)
            break;
        if (ly.bytes > len - pos)
            break;
        for (uint32_t i = pos + ly.table_bytes; piece && i < pos + ly.bytes; i++)
            piece[i] = 1;
        pos += ly.bytes;
        left -= ly.bytes;
        end[j] = pos;
    }
    return j;
}

#endif
