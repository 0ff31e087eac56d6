/* render.c - a mesh flat-shaded with a z-buffer, orthographic. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "gim.h"

int gim_view_from_name(const char *name)
{
    static const char *const names[] = {"front", "side", "top"};
    for (int i = 0; i < 3; i++)
        if (!strcmp(name, names[i]))
            return i;
    return -1;
}

/* rotate so that the view axis becomes z */
static void view_point(gim_view view, const double *p, double q[3])
{
    if (view == GIM_VIEW_SIDE)
        q[0] = -p[2], q[1] = p[1], q[2] = p[0];
    else if (view == GIM_VIEW_TOP)
        q[0] = p[0], q[1] = -p[2], q[2] = p[1];
    else
        q[0] = p[0], q[1] = p[1], q[2] = p[2];
}

static void raster(const double P[3][3], double shade, const unsigned char *col, int W, float *z,
                   unsigned char *img)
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
            for (int k = 0; k < 3; k++)
                px[k] = (unsigned char)(col[k] * shade);
        }
}

int gim_render(const double *v, int nv, const int *f, int nf, const unsigned char *vcolor,
               gim_view view, int W, unsigned char *img)
{
    static const unsigned char plain[3] = {209, 214, 255};
    double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
    for (int i = 0; i < nv; i++) {
        double q[3];
        view_point(view, v + 3 * i, q);
        for (int k = 0; k < 3; k++)
            lo[k] = fmin(lo[k], q[k]), hi[k] = fmax(hi[k], q[k]);
    }
    double s = 0.92 * W / fmax(hi[0] - lo[0], hi[1] - lo[1]);
    float *z = malloc(sizeof(float) * (size_t)W * W);
    if (!z)
        return -1;
    memset(img, 0, (size_t)W * W * 3);
    for (long i = 0; i < (long)W * W; i++)
        z[i] = -INFINITY;
    for (int t = 0; t < nf; t++) {
        double P[3][3], u[3], w[3];
        unsigned col[3] = {0, 0, 0};
        unsigned char c[3];
        for (int j = 0; j < 3; j++) {
            double q[3];
            int vi = f[3 * t + j];
            view_point(view, v + 3 * vi, q);
            P[j][0] = W / 2.0 + (q[0] - 0.5 * (lo[0] + hi[0])) * s;
            P[j][1] = W / 2.0 - (q[1] - 0.5 * (lo[1] + hi[1])) * s;
            P[j][2] = q[2];
            for (int k = 0; k < 3; k++)
                col[k] += vcolor ? vcolor[3 * vi + k] : plain[k];
        }
        for (int k = 0; k < 3; k++)
            c[k] = (unsigned char)(col[k] / 3);
        for (int k = 0; k < 3; k++)
            u[k] = P[1][k] - P[0][k], w[k] = P[2][k] - P[0][k];
        /* screen-space normal (y flipped): its z part over its length */
        double nx = u[1] * w[2] / s - u[2] * w[1] / s, ny = u[2] * w[0] / s - u[0] * w[2] / s,
               nz = (u[0] * w[1] - u[1] * w[0]) / (s * s);
        double l = sqrt(nx * nx + ny * ny + nz * nz);
        if (l > 0)
            raster(P, 0.15 + 0.85 * fabs(nz) / l, c, W, z, img);
    }
    free(z);
    return 0;
}

/* blue (low) through cyan, green and yellow to red (high), t in [0, 1] */
void gim_ramp(double t, unsigned char rgb[3])
{
    static const double stops[5][3] = {{0.10, 0.15, 0.60}, {0.00, 0.65, 0.90}, {0.20, 0.80, 0.25},
                                       {0.95, 0.85, 0.10}, {0.85, 0.10, 0.08}};
    t = t < 0 ? 0 : t > 1 ? 1 : t;
    double x = t * 4;
    int i = x >= 4 ? 3 : (int)x;
    double a = x - i;
    for (int k = 0; k < 3; k++)
        rgb[k] = (unsigned char)(255 * ((1 - a) * stops[i][k] + a * stops[i + 1][k]));
}
