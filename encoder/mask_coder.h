/*
 * mask_coder.h - the hole mask's coder (its decoder is decoder/mask.c, the
 * model both share decoder/shared/mask_model.h).
 */
#ifndef SGI_MASK_CODER_H
#define SGI_MASK_CODER_H

#include <stddef.h>
#include <stdint.h>

/* Code the (2^m+1)^2 mask hole[] (row-major, nonzero = a hole) as the
 * decoder reads it.  Returns a malloc'd buffer (its length in *len), or
 * NULL when out of memory. */
uint8_t *sgi_mask_encode(const uint8_t *hole, unsigned m, size_t *len);

#endif
