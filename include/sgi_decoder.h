/*
 * sgi_decoder.h - the sgi geometry-image decoder.
 *
 * C99, integer only, no allocation, no global state.  The caller owns all
 * memory: a decoder state (struct sgi_decoder, SGI_DECODER_STATE_BYTES; declare
 * it anywhere) and one coefficient buffer in which the geometry image is
 * reconstructed in place.  For an n x n image that buffer is
 * SGI_DECODER_BUFFER_SIZE(n) bytes (n*n*3 int32); nothing else is needed
 * but the state and at most SGI_DECODER_STACK_BYTES of stack.
 *
 *     static int32_t buf[129 * 129 * 3];
 *     sgi_decoder d;
 *     sgi_decoder_init(&d, buf, sizeof buf, SGI_LEVEL_FIT);
 *     while ((n = read(fd, chunk, sizeof chunk)) > 0)
 *         if (sgi_decoder_feed(&d, chunk, n) < 0) goto bad;
 *     sgi_image img;
 *     if (sgi_decoder_finish(&d, &img) < 0) goto bad;
 *     // img.samples[(y * img.grid + x) * 3 + c], world = offset + v * scale
 *
 * Bytes may arrive in chunks of any size.  A stream cut short still
 * decodes: its quality layers make every prefix about the best file of its
 * size (finish returns SGI_PARTIAL).  A decoder asked for a coarser level
 * skips the finer levels' pieces of every layer.  Hostile bytes never make the decoder read
 * or write outside the memory it was given.
 */
#ifndef SGI_DECODER_H
#define SGI_DECODER_H

#include <stddef.h>
#include <stdint.h>

#include "sgi_format.h"

#ifdef __cplusplus
extern "C" {
#endif

/* bytes of coefficient buffer for an n x n reconstruction */
#define SGI_DECODER_BUFFER_SIZE(n) ((size_t)(n) * (size_t)(n) * 3u * sizeof(int32_t))
/* upper bound of the stack any decoder call uses (measured on x86-64 by
 * tests/test_decoder.c: about 600 bytes; less on 32-bit Cortex-M) */
#define SGI_DECODER_STACK_BYTES 1024u

/* `level` arguments of sgi_decoder_init */
#define SGI_LEVEL_FINEST 255u /* the full resolution of the stream */
#define SGI_LEVEL_FIT 254u    /* the finest level that fits the buffer */

typedef enum {
    SGI_OK = 0,
    SGI_NEED_MORE = 1,      /* feed: all bytes taken, the stream goes on */
    SGI_PARTIAL = 2,        /* finish: the stream was cut short; decoded what came */
    SGI_ERR_ARG = -1,       /* null pointer, misaligned buffer, bad level */
    SGI_ERR_MAGIC = -2,     /* not an sgi stream */
    SGI_ERR_VERSION = -3,   /* a format version this decoder does not know */
    SGI_ERR_HEADER = -4,    /* header field out of range */
    SGI_ERR_BUFFER = -5,    /* buffer too small for the requested level */
    SGI_ERR_CRC = -6,       /* integrity check failed: the stream is corrupt */
    SGI_ERR_TRAILING = -7,  /* bytes after the end of the stream */
    SGI_ERR_TRUNCATED = -8, /* the stream ended inside its header */
    SGI_ERR_STATE = -9,     /* call out of order (e.g. feed after finish) */
    SGI_ERR_LAYER = -10     /* a layer table out of range */
} sgi_status;

/* Header fields, valid once sgi_decoder_info() returns non-NULL. */
typedef struct {
    uint8_t version;
    uint8_t wavelet;   /* SGI_WAVELET_* */
    uint8_t grid_log2; /* full grid: 2^grid_log2 + 1 samples per side */
    uint8_t levels;    /* wavelet levels; level 0 is the coarsest grid */
    uint8_t layers;    /* quality layers */
    uint16_t normal_weight_q8;
    int8_t quant_shift;
    uint8_t recon_q4;  /* reconstruction point inside an interval, 1/16ths */
    uint32_t offset_bits[3]; /* IEEE-754 binary32 bit patterns */
    uint32_t scale_bits;
    uint32_t crc;
    uint32_t header_bytes;
    uint32_t payload_bytes; /* the layers' bytes */
    /* version 4 (a part of a shape of several parts or with holes); a
     * version 3 stream is part 0 of 1, without a mask */
    uint16_t part, parts;    /* this part's index, 0 .. parts - 1 */
    uint8_t mask_log2;       /* hole mask of (2^m+1)^2 samples; 0: no holes */
    uint32_t mask_bytes;     /* between the header and the layers */
    /* the stream is header_bytes + mask_bytes + payload_bytes long */
    uint8_t nplanes[SGI_MAX_LEVELS + 1];
} sgi_info;

/* One quality layer's table: the bytes of each level's piece. */
typedef struct {
    uint8_t first, last;  /* the levels with a piece in this layer */
    uint32_t table_bytes; /* the table itself; the pieces follow it */
    uint32_t bytes;       /* the table and its pieces */
    uint32_t piece_bytes[SGI_MAX_LEVELS + 1]; /* 0 outside first .. last */
} sgi_layer;

/* The reconstruction, in the caller's buffer.  With a hole mask
 * (info->mask_log2), a sample in a hole holds SGI_HOLE in all three
 * coordinates, and the triangles touching it are not part of the surface. */
typedef struct {
    int32_t *samples; /* grid * grid xyz triples, row-major */
    uint32_t grid;    /* samples per side */
    uint8_t level;    /* decoded level (info.levels = full resolution) */
    const sgi_info *info;
} sgi_image;

/* Decoder state: allocate it yourself (static, stack or a struct member);
 * its contents are private.  decoder/decoder.c checks that it is large
 * enough for the state it holds. */
#define SGI_DECODER_STATE_BYTES 8192u
typedef union sgi_decoder {
    uint64_t align_;
    unsigned char bytes_[SGI_DECODER_STATE_BYTES];
} sgi_decoder;

/* Prepare to decode into `buffer` (4-byte aligned, buffer_bytes long) at
 * `level`: 0 (coarsest) .. levels, SGI_LEVEL_FINEST or SGI_LEVEL_FIT.
 * SGI_ERR_ARG for a bad argument; that decoder then answers every call
 * with it.  Any error of any call sticks the same way. */
sgi_status sgi_decoder_init(sgi_decoder *d, void *buffer, size_t buffer_bytes, unsigned level);

/* Take the next len bytes of the stream.  SGI_NEED_MORE while the stream
 * goes on, SGI_OK once it is complete, or an error (then stop). */
sgi_status sgi_decoder_feed(sgi_decoder *d, const uint8_t *data, size_t len);

/* The same, for a file of several parts (version 4): takes bytes only up
 * to the end of the current part and says in *used how many it took.
 * SGI_OK once the part is complete: finish it, then init the decoder again
 * (the same buffer will do) and feed it the rest, data + *used, for the
 * next part (info->part + 1 of info->parts). */
sgi_status sgi_decoder_feed_part(sgi_decoder *d, const uint8_t *data, size_t len, size_t *used);

/* The header, once it has arrived (NULL before). */
const sgi_info *sgi_decoder_info(const sgi_decoder *d);

/* Parse a header from the first len bytes of a stream, without a decoder:
 * SGI_OK, SGI_NEED_MORE (too few bytes) or the error.  Lets a caller size
 * the buffer before decoding. */
sgi_status sgi_read_header(const uint8_t *data, size_t len, sgi_info *info);

/* Parse the table of layer `index` from the first len bytes at data,
 * `left` payload bytes before the end of the stream: SGI_OK,
 * SGI_NEED_MORE or SGI_ERR_LAYER (SGI_ERR_ARG for a NULL pointer or an
 * index past the stream's layers).  With sgi_read_header it walks a stream's
 * layout (sgi-info does). */
sgi_status sgi_read_layer(const uint8_t *data, size_t len, const sgi_info *info, unsigned index,
                          uint32_t left, sgi_layer *layer);

/* Grid size (samples per side) of `level` of the stream, or 0. */
uint32_t sgi_level_grid(const sgi_info *info, unsigned level);

/* Reconstruct what has arrived.  SGI_OK for a complete, verified stream,
 * SGI_PARTIAL for a stream cut short (its CRC cannot be checked), or an
 * error, in which case the buffer holds nothing usable. */
sgi_status sgi_decoder_finish(sgi_decoder *d, sgi_image *out);

/* One-line English description of a status. */
const char *sgi_status_str(sgi_status s);

/* ---- checksums ------------------------------------------------------------ */

/* CRC-32 (IEEE 802.3, reflected, as zlib), incremental: start with crc = 0,
 * feed the pieces in order; the result is the CRC. */
uint32_t sgi_crc32(uint32_t crc, const uint8_t *data, size_t len);

/* The stream's own CRC-32, as its header holds it: the CRC of the file with
 * the header's CRC field read as zero.  Incremental like sgi_crc32;
 * `offset` is where data[0] lies in the file. */
uint32_t sgi_stream_crc(uint32_t crc, const uint8_t *data, size_t len, size_t offset);

/* The checksum of a decoded image (what sgi-decode --checksum prints and a
 * device reports): the CRC-32 of its samples, row by row, each coordinate
 * an int32 in little-endian order. */
uint32_t sgi_image_checksum(const sgi_image *img);

#ifdef __cplusplus
}
#endif

#endif
