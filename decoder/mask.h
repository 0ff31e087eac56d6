/* mask.h - the hole mask applied to a reconstruction (docs/FORMAT.md, 6.2). */
#ifndef SGI_DEC_MASK_H
#define SGI_DEC_MASK_H

#include <stdint.h>

#include "shared/mask_model.h"

/* Decode the mask bytes[0 .. len) of a (2^m+1)^2 grid and write SGI_HOLE
 * into each sample of the (2^G+1)^2 image at `samples` that lies within
 * half a spacing of the coarser grid of a hole of the mask.  A mask cut
 * short leaves the rest of the surface whole.  mm is scratch. */
void sgi_mask_apply(sgi_mask_model *mm, const uint8_t *bytes, uint32_t len, unsigned m,
                    int32_t *samples, unsigned G);

#endif
