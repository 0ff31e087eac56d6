/* png.c - a geometry image shaded for viewing (Hoppe & Praun, Fig. 2):
 * normals from neighbour differences across the boundary rules, lit by
 * two antipodal lights. */
#include <errno.h>
#include <math.h>
#include <png.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "gim.h"
#include "sgi_grid.h"

static const float *sample(const gim *g, int x, int y)
{
    sgi_grid_extend(g->n, &x, &y);
    return g->xyz + ((size_t)y * g->n + x) * 3;
}

static void shade(const gim *g, int x, int y, unsigned char rgb[3])
{
    const float *l = sample(g, x - 1, y), *r = sample(g, x + 1, y), *u = sample(g, x, y - 1),
                *d = sample(g, x, y + 1);
    double a[3], b[3], n[3];
    for (int k = 0; k < 3; k++)
        a[k] = (double)r[k] - l[k], b[k] = (double)d[k] - u[k];
    n[0] = a[1] * b[2] - a[2] * b[1];
    n[1] = a[2] * b[0] - a[0] * b[2];
    n[2] = a[0] * b[1] - a[1] * b[0];
    double len = sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    double L[3] = {0.48, 0.6, 0.64}, c = len > 0 ? (n[0] * L[0] + n[1] * L[1] + n[2] * L[2]) / len : 0;
    /* warm light along L, cool light along -L */
    double warm = c > 0 ? c : 0, cool = c < 0 ? -c : 0;
    double col[3] = {0.08 + 0.92 * warm + 0.35 * cool, 0.08 + 0.75 * warm + 0.55 * cool,
                     0.08 + 0.45 * warm + 0.9 * cool};
    for (int k = 0; k < 3; k++)
        rgb[k] = (unsigned char)(255 * (col[k] > 1 ? 1 : col[k]));
}

int gim_write_png(const char *path, const gim *g, char *err, size_t errlen)
{
    FILE *f = fopen(path, "wb");
    if (!f) {
        snprintf(err, errlen, "%s: %s", path, strerror(errno));
        return -1;
    }
    png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, NULL, NULL, NULL);
    png_infop info = png ? png_create_info_struct(png) : NULL;
    unsigned char *row = malloc((size_t)g->n * 3);
    if (!png || !info || !row || setjmp(png_jmpbuf(png))) {
        png_destroy_write_struct(&png, &info);
        free(row);
        fclose(f);
        snprintf(err, errlen, "%s: PNG write failed", path);
        return -1;
    }
    png_init_io(png, f);
    png_set_IHDR(png, info, (png_uint_32)g->n, (png_uint_32)g->n, 8, PNG_COLOR_TYPE_RGB,
                 PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
    png_write_info(png, info);
    for (int y = 0; y < g->n; y++) {
        for (int x = 0; x < g->n; x++)
            shade(g, x, y, row + 3 * x);
        png_write_row(png, row);
    }
    png_write_end(png, NULL);
    png_destroy_write_struct(&png, &info);
    free(row);
    if (fclose(f) != 0) {
        snprintf(err, errlen, "%s: write failed: %s", path, strerror(errno));
        return -1;
    }
    return 0;
}
