/* sample_error.c - the error of every sample of a geometry image. */
#include "sample_error.h"

#include <stdlib.h>
#include <string.h>

#include "sgi_grid.h"
#include "surface_distance.h"

/* the triangles of cell (x, y) as corner offsets (dx, dy), and which of
 * its corners a, b, c, d ((0,0), (1,0), (0,1), (1,1)) each one has */
static void cell_triangles(int n, int x, int y, int t[2][3][2])
{
    static const int slash[2][3][2] = {{{0, 0}, {0, 1}, {1, 0}}, {{1, 0}, {0, 1}, {1, 1}}};
    static const int back[2][3][2] = {{{0, 0}, {0, 1}, {1, 1}}, {{0, 0}, {1, 1}, {1, 0}}};
    memcpy(t, sgi_grid_cell_slash(n, x, y) ? slash : back, sizeof slash);
}

int sgi_sample_errors(const sgi_trimesh *ref, const gim *g, double *err_out)
{
    int n = g->n;
    long ns = (long)n * n, nt = 2L * (n - 1) * (n - 1);
    double *pts = calloc((size_t)(ns + nt), 3 * sizeof(double)), *d = malloc(sizeof(double) * (size_t)(ns + nt));
    if (!pts || !d) {
        free(pts), free(d);
        return -1;
    }
    for (long i = 0; i < 3 * ns; i++)
        pts[i] = g->xyz[i];
    for (int y = 0; y < n - 1; y++)
        for (int x = 0; x < n - 1; x++) {
            int t[2][3][2];
            cell_triangles(n, x, y, t);
            for (int k = 0; k < 2; k++) {
                double *c = pts + 3 * (ns + 2L * ((long)y * (n - 1) + x) + k);
                c[0] = c[1] = c[2] = 0;
                for (int v = 0; v < 3; v++)
                    for (int j = 0; j < 3; j++)
                        c[j] += g->xyz[3 * ((long)(y + t[k][v][1]) * n + x + t[k][v][0]) + j] / 3.0;
            }
        }
    int rc = sgi_point_distances(ref, pts, ns + nt, d);
    for (long i = 0; rc == 0 && i < ns; i++)
        err_out[i] = d[i];
    for (int y = 0; rc == 0 && y < n - 1; y++)
        for (int x = 0; x < n - 1; x++) {
            int t[2][3][2];
            cell_triangles(n, x, y, t);
            for (int k = 0; k < 2; k++) {
                double dt = d[ns + 2L * ((long)y * (n - 1) + x) + k];
                for (int v = 0; v < 3; v++) {
                    double *e = err_out + (long)(y + t[k][v][1]) * n + x + t[k][v][0];
                    if (dt > *e)
                        *e = dt;
                }
            }
        }
    free(pts), free(d);
    return rc;
}

