/* helpers.h - shared by the test programs: streams of analytic shapes and a
 * decoder run inside guarded fixed memory. */
#ifndef SGI_TEST_HELPERS_H
#define SGI_TEST_HELPERS_H

/* 1 in the tree built under AddressSanitizer (make sanitize): its suites
 * leave out the costliest repeats of code they run anyway, whose figures
 * the plain tree checks */
#ifdef __SANITIZE_ADDRESS__
#define SANITIZED 1
#else
#define SANITIZED 0
#endif

#include <stddef.h>
#include <stdint.h>

#include "gim.h"
#include "sgi_decoder.h"

/* Encode shape s at grid n into at most `bytes` bytes (levels 0 = default).
 * Aborts the test program on failure. */
uint8_t *th_encode_shape(gim_shape s, int n, size_t bytes, int levels, size_t *len);

/* The same with the given wavelet (SGI_WAVELET_*). */
uint8_t *th_encode_shape_with(gim_shape s, int n, size_t bytes, int levels, unsigned wavelet,
                              size_t *len);

/* A decode into exactly SGI_DECODER_BUFFER_SIZE(grid) bytes that sit
 * between two guard zones; the guards are checked after the decode. */
typedef struct {
    sgi_status feed_status;
    sgi_status status;   /* of finish (or the first error) */
    int guards_intact;
    uint32_t grid;
    unsigned level;
    gim image;           /* world coordinates, when status >= 0 */
} th_decode_result;

/* Decode data[0..len) in chunks of `chunk` bytes (0 = one piece; a negative
 * value = pseudo-random sizes) at `level` into a buffer for `grid` samples
 * per side (0 = exactly what the level needs). */
th_decode_result th_decode(const uint8_t *data, size_t len, unsigned level, uint32_t grid,
                           long chunk);
void th_result_free(th_decode_result *r);

/* A path for `name` in a directory of this process's own (made on first
 * use under $TMPDIR or /tmp, removed with its files at exit), so that
 * test runs at the same time never share a file.  The returned buffer is
 * reused by the next call. */
const char *th_tmp(const char *name);

/* Reference shape (as encoded) */
gim th_shape(gim_shape s, int n);

#endif
