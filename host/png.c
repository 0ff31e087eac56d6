/* png.c - a geometry image shaded for viewing (Hoppe & Praun, Fig. 2):
 * normals from neighbour differences across the boundary rules, lit by
 * two antipodal lights. */
#include <errno.h>
#include <math.h>
#include <png.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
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

/* an 8-bit RGB picture, rows top to bottom; `row` fills row y */
static int write_rgb(const char *path, int w, int h, void (*row)(const void *ctx, int y, unsigned char *out),
                     const void *ctx, char *err, size_t errlen)
{
    FILE *f = cli_create(path, err, errlen);
    if (!f)
        return -1;
    png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, NULL, NULL, NULL);
    png_infop info = png ? png_create_info_struct(png) : NULL;
    unsigned char *buf = malloc((size_t)w * 3);
    if (!png || !info || !buf || setjmp(png_jmpbuf(png))) {
        png_destroy_write_struct(&png, &info);
        free(buf);
        cli_close_written(f, 0, path, err, errlen);
        return -1;
    }
    png_init_io(png, f);
    png_set_IHDR(png, info, (png_uint_32)w, (png_uint_32)h, 8, PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
                 PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
    png_write_info(png, info);
    for (int y = 0; y < h; y++) {
        row(ctx, y, buf);
        png_write_row(png, buf);
    }
    png_write_end(png, NULL);
    png_destroy_write_struct(&png, &info);
    free(buf);
    return cli_close_written(f, 1, path, err, errlen);
}

static void shaded_row(const void *ctx, int y, unsigned char *out)
{
    const gim *g = ctx;
    for (int x = 0; x < g->n; x++)
        shade(g, x, y, out + 3 * x);
}

int gim_write_png(const char *path, const gim *g, char *err, size_t errlen)
{
    return write_rgb(path, g->n, g->n, shaded_row, g, err, errlen);
}

typedef struct {
    const unsigned char *rgb;
    int w;
} picture;

static void picture_row(const void *ctx, int y, unsigned char *out)
{
    const picture *p = ctx;
    memcpy(out, p->rgb + (size_t)3 * p->w * y, (size_t)3 * p->w);
}

int gim_write_rgb_png(const char *path, const unsigned char *rgb, int w, int h, char *err,
                      size_t errlen)
{
    picture p = {rgb, w};
    return write_rgb(path, w, h, picture_row, &p, err, errlen);
}
