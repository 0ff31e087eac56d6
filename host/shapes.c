/* shapes.c - analytic test shapes sampled through the octahedral map. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "gim.h"
#include "octa_map.h"

static const char *const names[GIM_NSHAPES] = {"sphere", "ellipsoid", "blob", "superquadric"};

const char *gim_shape_name(gim_shape s)
{
    return (unsigned)s < GIM_NSHAPES ? names[s] : "?";
}

int gim_shape_from_name(const char *name)
{
    for (int i = 0; i < GIM_NSHAPES; i++)
        if (strcmp(name, names[i]) == 0)
            return i;
    return -1;
}

void gim_octahedral_dir(int n, int x, int y, double d[3])
{
    sgi_octahedron_point(n - 1, x, y, d);
    double l = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    for (int k = 0; k < 3; k++)
        d[k] /= l;
}

/* radius of a star-shaped surface along unit direction d */
static double radius(gim_shape s, const double d[3])
{
    switch (s) {
    case GIM_ELLIPSOID: {
        double a = 1.0, b = 0.7, c = 0.45;
        return 1.0 / sqrt(d[0] * d[0] / (a * a) + d[1] * d[1] / (b * b) + d[2] * d[2] / (c * c));
    }
    case GIM_BLOB:
        return 1.0 + 0.18 * sin(4.0 * d[0] + 1.0) * cos(3.0 * d[1]) + 0.12 * sin(6.0 * d[2]) +
               0.06 * cos(9.0 * d[0] * d[1]);
    case GIM_SUPERQUADRIC: {
        double p = 8.0;
        return pow(pow(fabs(d[0]), p) + pow(fabs(d[1]), p) + pow(fabs(d[2]), p), -1.0 / p);
    }
    default:
        return 1.0;
    }
}

int gim_make_shape(gim_shape s, int n, gim *g)
{
    g->n = n;
    g->xyz = malloc((size_t)n * n * 3 * sizeof(float));
    if (!g->xyz)
        return -1;
    for (int y = 0; y < n; y++)
        for (int x = 0; x < n; x++) {
            double d[3];
            gim_octahedral_dir(n, x, y, d);
            double r = radius(s, d);
            for (int k = 0; k < 3; k++)
                g->xyz[((size_t)y * n + x) * 3 + k] = (float)(r * d[k]);
        }
    return 0;
}
