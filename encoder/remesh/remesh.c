/* remesh.c - the geometry image of a spherically parametrized mesh. */
#include "remesh.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "orient.h"
#include "sgi_grid.h"
#include "sphere_locate.h"
#include "timer.h"

int sgi_remesh(const sgi_trimesh *m, const double *sphere, int n, const sgi_octa_options *o,
               float *xyz, sgi_remesh_stats *stats, char *err, size_t errlen)
{
    sgi_remesh_stats dummy;
    if (!stats)
        stats = &dummy;
    memset(stats, 0, sizeof *stats);
    double *dir = malloc(sizeof(double) * 3 * (size_t)n * n);
    double R[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
    sgi_locator L;
    int rc = -1;
    if (sgi_locator_init(&L, m, sphere) < 0) {
        snprintf(err, errlen, "point location failed: the spherical map is not a triangulation");
        goto done;
    }
    if (!dir || sgi_octa_map(n, o, dir, &stats->octa_efficiency) < 0) {
        snprintf(err, errlen, "out of memory");
        goto done;
    }
    if (o->orient) {
        double t0 = sgi_seconds();
        sgi_orient_stats os;
        if (sgi_orient_sphere(&L, dir, n, R, &os) < 0) {
            snprintf(err, errlen, "orienting the sphere failed: out of memory, or a point off the map");
            goto done;
        }
        stats->orient_before = os.before;
        stats->orient_after = os.after;
        stats->seconds_orient = sgi_seconds() - t0;
    }
    int hint = -1;
    for (int y = 0; y < n; y++)
        for (int x = 0; x < n; x++) {
            if (sgi_grid_is_copy(n, x, y))
                continue;
            double s[3], q[3];
            sgi_rotate(R, dir + 3 * ((size_t)y * n + x), s);
            if (sgi_locate(&L, s, &hint, q) < 0) {
                snprintf(err, errlen, "sample (%d, %d) could not be located on the sphere", x, y);
                goto done;
            }
            for (int k = 0; k < 3; k++)
                xyz[3 * ((size_t)y * n + x) + k] = (float)q[k];
        }
    for (int y = 0; y < n; y++)
        for (int x = 0; x < n; x++)
            if (sgi_grid_is_copy(n, x, y)) {
                int cx = x, cy = y;
                sgi_grid_canonical(n, &cx, &cy);
                memcpy(xyz + 3 * ((size_t)y * n + x), xyz + 3 * ((size_t)cy * n + cx), 3 * sizeof(float));
            }
    stats->walk_steps = L.steps;
    memcpy(stats->rotation, R, sizeof R);
    rc = 0;
done:
    sgi_locator_free(&L);
    free(dir);
    return rc;
}
