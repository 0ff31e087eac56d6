/* sgi_web.c - what JavaScript needs beside the decoder's own functions to
 * call it from WebAssembly: where the fields of its structs lie, so that
 * sgi.mjs reads them by name, not by a layout copied by hand.  The
 * decoder itself is built unmodified beside this file. */
#include <stddef.h>

#include "sgi_decoder.h"

enum {
    SGI_WEB_STATE_BYTES,
    SGI_WEB_IMAGE_BYTES,
    SGI_WEB_INFO_BYTES,
    SGI_WEB_IMAGE_SAMPLES,
    SGI_WEB_IMAGE_GRID,
    SGI_WEB_IMAGE_LEVEL,
    SGI_WEB_INFO_VERSION,
    SGI_WEB_INFO_GRID_LOG2,
    SGI_WEB_INFO_LEVELS,
    SGI_WEB_INFO_LAYERS,
    SGI_WEB_INFO_OFFSET_BITS,
    SGI_WEB_INFO_SCALE_BITS,
    SGI_WEB_INFO_HEADER_BYTES,
    SGI_WEB_INFO_PAYLOAD_BYTES,
    SGI_WEB_INFO_PART,
    SGI_WEB_INFO_PARTS,
    SGI_WEB_INFO_MASK_BYTES,
    SGI_WEB_LAYER_BYTES,
    SGI_WEB_LAYER_LENGTH
};

/* the size or byte offset `what` (the enum above, in sgi.mjs's order) */
unsigned sgi_web_layout(int what)
{
    static const unsigned at[] = {
        sizeof(sgi_decoder),
        sizeof(sgi_image),
        sizeof(sgi_info),
        offsetof(sgi_image, samples),
        offsetof(sgi_image, grid),
        offsetof(sgi_image, level),
        offsetof(sgi_info, version),
        offsetof(sgi_info, grid_log2),
        offsetof(sgi_info, levels),
        offsetof(sgi_info, layers),
        offsetof(sgi_info, offset_bits),
        offsetof(sgi_info, scale_bits),
        offsetof(sgi_info, header_bytes),
        offsetof(sgi_info, payload_bytes),
        offsetof(sgi_info, part),
        offsetof(sgi_info, parts),
        offsetof(sgi_info, mask_bytes),
        sizeof(sgi_layer),
        offsetof(sgi_layer, bytes),
    };
    return what >= 0 && what < (int)(sizeof at / sizeof at[0]) ? at[what] : 0;
}

/* The world positions of decoded image img into out (grid^2 xyz floats):
 * offset + sample * scale, NaN for a sample in a hole.  Here, not in
 * JavaScript, where the loop took twice the decode's own time. */
void sgi_web_positions(const sgi_image *img, float *out)
{
    union {
        uint32_t u;
        float f;
    } o[3], s, nan = {0x7fc00000u};
    for (int k = 0; k < 3; k++)
        o[k].u = img->info->offset_bits[k];
    s.u = img->info->scale_bits;
    size_t n = (size_t)img->grid * img->grid * 3;
    for (size_t i = 0; i < n; i++) {
        int32_t v = img->samples[i];
        out[i] = v == SGI_HOLE ? nan.f : o[i % 3].f + (float)v * s.f;
    }
}