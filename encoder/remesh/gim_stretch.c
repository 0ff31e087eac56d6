/* gim_stretch.c - L2 stretch efficiency of a geometry image. */
#include "gim_stretch.h"

#include <stddef.h>

#include "sgi_grid.h"
#include "spherical.h"

/* adds one triangle's surface area, area-weighted squared stretch and
 * area-weighted area ratio (its domain triangle is half a pixel) */
static void add_triangle(const float *xyz, int n, const int c[3][2], double *area, double *l2,
                         double *ratio)
{
    double dom[3][3], srf[3][3];
    for (int k = 0; k < 3; k++) {
        const float *p = xyz + 3 * ((size_t)c[k][1] * n + c[k][0]);
        dom[k][0] = c[k][0], dom[k][1] = c[k][1], dom[k][2] = 0;
        srf[k][0] = p[0], srf[k][1] = p[1], srf[k][2] = p[2];
    }
    const double *d[3] = {dom[0], dom[1], dom[2]}, *s[3] = {srf[0], srf[1], srf[2]};
    double a = sg_tri_area(s[0], s[1], s[2]);
    if (a > 0) {
        *area += a;
        *l2 += a * sg_stretch2(d, s);
        *ratio += a * (a / 0.5);
    }
}

double sgi_gim_stretch_efficiency(const float *xyz, int n)
{
    return sgi_gim_stretch_parts(xyz, n, NULL, NULL);
}

double sgi_gim_stretch_parts(const float *xyz, int n, double *area_part, double *shape_part)
{
    double area = 0, l2 = 0, ratio = 0;
    if (area_part)
        *area_part = 0;
    if (shape_part)
        *shape_part = 0;
    for (int y = 0; y < n - 1; y++)
        for (int x = 0; x < n - 1; x++) {
            int a[2] = {x, y}, b[2] = {x + 1, y}, c[2] = {x, y + 1}, d[2] = {x + 1, y + 1};
            if (sgi_grid_cell_slash(n, x, y)) {
                const int t0[3][2] = {{a[0], a[1]}, {c[0], c[1]}, {b[0], b[1]}};
                const int t1[3][2] = {{b[0], b[1]}, {c[0], c[1]}, {d[0], d[1]}};
                add_triangle(xyz, n, t0, &area, &l2, &ratio);
                add_triangle(xyz, n, t1, &area, &l2, &ratio);
            } else {
                const int t0[3][2] = {{a[0], a[1]}, {c[0], c[1]}, {d[0], d[1]}};
                const int t1[3][2] = {{a[0], a[1]}, {d[0], d[1]}, {b[0], b[1]}};
                add_triangle(xyz, n, t0, &area, &l2, &ratio);
                add_triangle(xyz, n, t1, &area, &l2, &ratio);
            }
        }
    if (!(area > 0) || !(l2 > 0))
        return 0;
    double dom = (double)(n - 1) * (n - 1), eff = (area / dom) / (l2 / area);
    double even = (area / dom) / (ratio / area);
    if (area_part)
        *area_part = even;
    if (shape_part)
        *shape_part = eff / even;
    return eff;
}
