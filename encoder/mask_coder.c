/* mask_coder.c - the hole mask, range-coded bit by bit in raster order. */
#include "mask_coder.h"

#include <stdlib.h>

#include "range_coder.h"
#include "mask_model.h"

uint8_t *sgi_mask_encode(const uint8_t *hole, unsigned m, size_t *len)
{
    uint32_t w = (1u << m) + 1u;
    sgi_mask_model *mm = malloc(sizeof *mm);
    if (!mm)
        return NULL;
    sgi_rc_enc rc;
    sgi_rc_enc_init(&rc);
    for (uint32_t y = 0; y < w; y++) {
        sgi_mask_row_start(mm, y);
        for (uint32_t x = 0; x < w; x++) {
            int b = hole[(size_t)y * w + x] != 0;
            sgi_rc_enc_bit(&rc, sgi_mask_context(mm, x, y), b);
            if (b)
                sgi_mask_set(mm, x, y);
        }
    }
    sgi_rc_enc_finish(&rc);
    free(mm);
    if (rc.oom) {
        sgi_rc_enc_free(&rc);
        return NULL;
    }
    *len = rc.len;
    return rc.buf; /* the coder's own buffer, handed over */
}
