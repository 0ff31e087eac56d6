/* sgi_web.c - what JavaScript needs beside the decoder's own functions to
 * call it from WebAssembly: where the fields of its structs lie, so that
 * sgi.mjs reads them by name, not by a layout copied by hand.  The
 * decoder itself is built unmodified beside this file. */
#include <stddef.h>

#include "sgi_decoder.h"
#include "sgi_grid.h"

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
 * JavaScript, where the loop took twice the decode's own time.  Returns
 * the count of samples in holes. */
uint32_t sgi_web_positions(const sgi_image *img, float *out)
{
    uint32_t holes = 0;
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
        holes += v == SGI_HOLE && i % 3 == 0;
    }
    return holes;
}

/* The decoder's mesh of image img, whose positions sgi_web_positions wrote:
 * the grid's triangles (sgi_grid_cell_slash) over canonical samples (a
 * boundary twin's index is its canonical sample's), those touching a hole
 * left out, as vertex triples into out (at most 2 (grid-1)^2 of them),
 * turned outward as sgi-decode turns them (host/gim_mesh.c: an image with
 * holes always, a closed one when its volume is negative).  Returns the
 * count of triangles. */
uint32_t sgi_web_triangles(const sgi_image *img, const float *pos, uint32_t *out)
{
    int m = (int)img->grid, holes = 0;
    for (size_t i = 0; i < (size_t)m * (size_t)m && !holes; i++)
        holes = img->samples[3 * i] == SGI_HOLE;
    uint32_t nt = 0;
    float volume = 0;
    for (int y = 0; y < m - 1; y++)
        for (int x = 0; x < m - 1; x++) {
            uint32_t c[4];
            if (x > 0 && y > 0 && x < m - 2 && y < m - 2) { /* no corner on the boundary */
                c[0] = (uint32_t)(y * m + x), c[1] = c[0] + 1, c[2] = c[0] + (uint32_t)m, c[3] = c[2] + 1;
            } else {
                int cx[4] = {x, x + 1, x, x + 1}, cy[4] = {y, y, y + 1, y + 1};
                for (int k = 0; k < 4; k++) {
                    sgi_grid_canonical(m, &cx[k], &cy[k]);
                    c[k] = (uint32_t)(cy[k] * m + cx[k]);
                }
            }
            /* a, c, b and b, c, d, or a, c, d and a, d, b (a b / c d) */
            static const int slash[6] = {0, 2, 1, 1, 2, 3}, back[6] = {0, 2, 3, 0, 3, 1};
            const int *q = sgi_grid_cell_slash(m, x, y) ? slash : back;
            for (int t = 0; t < 6; t += 3) {
                uint32_t v[3] = {c[q[t]], c[q[t + 1]], c[q[t + 2]]};
                if (holes) { /* a triangle touching a hole is left out; the orientation is known */
                    if (img->samples[3 * v[0]] == SGI_HOLE || img->samples[3 * v[1]] == SGI_HOLE ||
                        img->samples[3 * v[2]] == SGI_HOLE)
                        continue;
                } else { /* a closed image: its volume says which way it turns */
                    const float *a = pos + 3 * v[0], *b = pos + 3 * v[1], *d = pos + 3 * v[2];
                    volume += a[0] * (b[1] * d[2] - b[2] * d[1]) - a[1] * (b[0] * d[2] - b[2] * d[0]) +
                              a[2] * (b[0] * d[1] - b[1] * d[0]);
                }
                out[3 * nt] = v[0], out[3 * nt + 1] = v[1], out[3 * nt + 2] = v[2];
                nt++;
            }
        }
    if (holes || volume < 0)
        for (uint32_t t = 0; t < nt; t++) {
            uint32_t s = out[3 * t + 1];
            out[3 * t + 1] = out[3 * t + 2], out[3 * t + 2] = s;
        }
    return nt;
}

/* Each of the nv vertices' normal from the nt triangles over them: the sum
 * of their faces' cross products (area-weighted), made unit length (0 0 0
 * for a vertex in no triangle); three.js's computeVertexNormals, which took
 * ten times the decode's time on a 513 x 513 grid. */
void sgi_web_normals(const float *pos, uint32_t nv, const uint32_t *tri, uint32_t nt, float *out)
{
    for (uint32_t i = 0; i < 3 * nv; i++)
        out[i] = 0;
    for (uint32_t t = 0; t < nt; t++) {
        const uint32_t *v = tri + 3 * t;
        const float *a = pos + 3 * v[0], *b = pos + 3 * v[1], *c = pos + 3 * v[2];
        float u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]}, w[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
        float n[3] = {u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]};
        for (int j = 0; j < 3; j++)
            for (int k = 0; k < 3; k++)
                out[3 * v[j] + k] += n[k];
    }
    for (uint32_t i = 0; i < nv; i++) {
        float *n = out + 3 * i, l2 = n[0] * n[0] + n[1] * n[1] + n[2] * n[2];
        if (l2 > 0) {
            float r = 1 / __builtin_sqrtf(l2);
            n[0] *= r, n[1] *= r, n[2] *= r;
        }
    }
}
