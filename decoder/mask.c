/* mask.c - the hole mask: decoded bit by bit, each hole stamped onto the
 * image at once, so that nothing but the model's three rows is kept. */
#include "mask.h"

#include "range_coder.h"

/* SGI_HOLE into the samples of the g x g image (a step of 2^sx in the
 * finer grid's units) within h of (I, J) */
static void stamp(int32_t *samples, uint32_t g, uint32_t I, uint32_t J, uint32_t h, unsigned sx)
{
    uint32_t one = (1u << sx) - 1u;
    uint32_t x0 = ((I > h ? I - h : 0) + one) >> sx, x1 = (I + h) >> sx;
    uint32_t y0 = ((J > h ? J - h : 0) + one) >> sx, y1 = (J + h) >> sx;
    if (x1 >= g)
        x1 = g - 1;
    if (y1 >= g)
        y1 = g - 1;
    for (uint32_t y = y0; y <= y1; y++)
        for (uint32_t x = x0; x <= x1; x++) {
            int32_t *p = samples + 3u * (y * g + x);
            p[0] = p[1] = p[2] = SGI_HOLE;
        }
}

void sgi_mask_apply(sgi_mask_model *mm, const uint8_t *bytes, uint32_t len, unsigned m,
                    int32_t *samples, unsigned G)
{
    uint32_t w = (1u << m) + 1u, g = (1u << G) + 1u;
    unsigned F = m > G ? m : G, lo = m < G ? m : G;
    uint32_t h = F == lo ? 0 : 1u << (F - lo - 1u); /* half the coarser spacing */
    sgi_rc_dec rc;
    const uint8_t *in = bytes, *end = bytes + len;
    sgi_rc_dec_init(&rc);
    for (uint32_t y = 0; y < w; y++) {
        sgi_mask_row_start(mm, y);
        for (uint32_t x = 0; x < w; x++) {
            int b = sgi_rc_dec_bit(&rc, sgi_mask_context(mm, x, y), &in, end);
            if (b < 0)
                return; /* cut short */
            if (b) {
                sgi_mask_set(mm, x, y);
                stamp(samples, g, x << (F - m), y << (F - m), h, F - G);
            }
        }
    }
}
