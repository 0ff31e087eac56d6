/* sgi-render - a quick look at a mesh: flat-shaded, orthographic, PNG. */
#include <math.h>
#include <png.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "sgi_mesh.h"

static void usage(FILE *f)
{
    fprintf(f, "usage: sgi-render MESH OUT.png [--size N] [--view front|side|top]\n"
               "Renders a mesh (OFF, OBJ, PLY, STL) flat-shaded with a z-buffer, looking\n"
               "down -z (front), -x (side) or -y (top); default 512 pixels.\n"
               "exit status: 0 ok, 1 failure, 2 usage error\n");
}

/* rotate so that the view axis becomes z */
static void view_point(int view, const double *p, double q[3])
{
    if (view == 1)
        q[0] = -p[2], q[1] = p[1], q[2] = p[0];
    else if (view == 2)
        q[0] = p[0], q[1] = -p[2], q[2] = p[1];
    else
        q[0] = p[0], q[1] = p[1], q[2] = p[2];
}

static void raster(const double P[3][3], double shade, int W, float *z, unsigned char *img)
{
    int x0 = (int)fmax(0, floor(fmin(P[0][0], fmin(P[1][0], P[2][0]))));
    int x1 = (int)fmin(W - 1, ceil(fmax(P[0][0], fmax(P[1][0], P[2][0]))));
    int y0 = (int)fmax(0, floor(fmin(P[0][1], fmin(P[1][1], P[2][1]))));
    int y1 = (int)fmin(W - 1, ceil(fmax(P[0][1], fmax(P[1][1], P[2][1]))));
    double den = (P[1][1] - P[2][1]) * (P[0][0] - P[2][0]) + (P[2][0] - P[1][0]) * (P[0][1] - P[2][1]);
    if (fabs(den) < 1e-12)
        return;
    for (int y = y0; y <= y1; y++)
        for (int x = x0; x <= x1; x++) {
            double a = ((P[1][1] - P[2][1]) * (x - P[2][0]) + (P[2][0] - P[1][0]) * (y - P[2][1])) / den;
            double b = ((P[2][1] - P[0][1]) * (x - P[2][0]) + (P[0][0] - P[2][0]) * (y - P[2][1])) / den;
            double c = 1 - a - b;
            if (a < 0 || b < 0 || c < 0)
                continue;
            float d = (float)(a * P[0][2] + b * P[1][2] + c * P[2][2]);
            if (d <= z[y * W + x])
                continue;
            z[y * W + x] = d;
            unsigned char *px = img + 3 * (y * W + x);
            px[0] = (unsigned char)(255 * shade * 0.82);
            px[1] = (unsigned char)(255 * shade * 0.84);
            px[2] = (unsigned char)(255 * shade);
        }
}

static int write_png(const char *path, const unsigned char *img, int W)
{
    FILE *f = fopen(path, "wb");
    if (!f)
        return -1;
    png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, NULL, NULL, NULL);
    png_infop info = png ? png_create_info_struct(png) : NULL;
    if (!png || !info || setjmp(png_jmpbuf(png))) {
        png_destroy_write_struct(&png, &info);
        fclose(f);
        return -1;
    }
    png_init_io(png, f);
    png_set_IHDR(png, info, (png_uint_32)W, (png_uint_32)W, 8, PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
                 PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
    png_write_info(png, info);
    for (int y = 0; y < W; y++)
        png_write_row(png, (png_bytep)(img + 3 * y * W));
    png_write_end(png, NULL);
    png_destroy_write_struct(&png, &info);
    return fclose(f) == 0 ? 0 : -1;
}

int main(int argc, char **argv)
{
    const char *in = NULL, *out = NULL;
    long W = 512;
    int view = 0;
    for (int i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "-h") || !strcmp(argv[i], "--help")) {
            usage(stdout);
            return CLI_OK;
        } else if (!strcmp(argv[i], "--size") && i + 1 < argc) {
            if ((W = cli_parse_count(argv[++i], 8192)) < 16) {
                fprintf(stderr, "sgi-render: --size takes 16..8192\n");
                return CLI_USAGE;
            }
        } else if (!strcmp(argv[i], "--view") && i + 1 < argc) {
            const char *v = argv[++i];
            view = !strcmp(v, "front") ? 0 : !strcmp(v, "side") ? 1 : !strcmp(v, "top") ? 2 : -1;
            if (view < 0) {
                fprintf(stderr, "sgi-render: --view is front, side or top\n");
                return CLI_USAGE;
            }
        } else if (cli_two_paths(argv[i], &in, &out)) {
            continue;
        } else {
            usage(stderr);
            return CLI_USAGE;
        }
    }
    int bad = cli_need_in_out("sgi-render", in, out, usage);
    if (bad)
        return bad;
    sgi_trimesh m;
    char err[1024];
    if (sgi_mesh_read_any(in, &m, err, sizeof err) < 0) {
        fprintf(stderr, "sgi-render: %s\n", err);
        return CLI_FAIL;
    }
    double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
    for (int i = 0; i < m.nv; i++) {
        double q[3];
        view_point(view, m.v + 3 * i, q);
        for (int k = 0; k < 3; k++)
            lo[k] = fmin(lo[k], q[k]), hi[k] = fmax(hi[k], q[k]);
    }
    double s = 0.92 * W / fmax(hi[0] - lo[0], hi[1] - lo[1]);
    float *z = malloc(sizeof(float) * (size_t)W * W);
    unsigned char *img = calloc((size_t)W * W * 3, 1);
    if (!z || !img) {
        fprintf(stderr, "sgi-render: out of memory\n");
        return CLI_FAIL;
    }
    for (long i = 0; i < W * W; i++)
        z[i] = -INFINITY;
    for (int f = 0; f < m.nf; f++) {
        double P[3][3], u[3], w[3];
        for (int j = 0; j < 3; j++) {
            double q[3];
            view_point(view, m.v + 3 * m.f[3 * f + j], q);
            P[j][0] = W / 2.0 + (q[0] - 0.5 * (lo[0] + hi[0])) * s;
            P[j][1] = W / 2.0 - (q[1] - 0.5 * (lo[1] + hi[1])) * s;
            P[j][2] = q[2];
        }
        for (int k = 0; k < 3; k++)
            u[k] = P[1][k] - P[0][k], w[k] = P[2][k] - P[0][k];
        /* screen-space normal (y flipped): its z part over its length */
        double nx = u[1] * w[2] / s - u[2] * w[1] / s, ny = u[2] * w[0] / s - u[0] * w[2] / s,
               nz = (u[0] * w[1] - u[1] * w[0]) / (s * s);
        double l = sqrt(nx * nx + ny * ny + nz * nz);
        if (l > 0)
            raster(P, 0.15 + 0.85 * fabs(nz) / l, (int)W, z, img);
    }
    int rc = write_png(out, img, (int)W);
    free(z);
    free(img);
    sgi_trimesh_free(&m);
    if (rc < 0) {
        fprintf(stderr, "sgi-render: %s: write failed\n", out);
        return CLI_FAIL;
    }
    return CLI_OK;
}
