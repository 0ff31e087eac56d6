/* remesh.c - the geometry image of a spherically parametrized mesh. */
#include "remesh.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sgi_grid.h"
#include "timer.h"

int sgi_remesh_check_size(int n, char *err, size_t errlen)
{
    if (n >= SGI_REMESH_MIN_SIZE && n <= 1025 && !((n - 1) & (n - 2)))
        return 0;
    snprintf(err, errlen, "size %d: the geometry image is 2^k+1 from %d to 1025", n, SGI_REMESH_MIN_SIZE);
    return -1;
}

int sgi_remesher_init(sgi_remesher *r, const sgi_trimesh *m, const double *sphere, int n,
                      const sgi_octa_options *o, int rotations, char *err, size_t errlen)
{
    static const double identity[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
    memset(r, 0, sizeof *r);
    if (sgi_remesh_check_size(n, err, errlen) < 0)
        return -1;
    if (rotations < 1 || rotations > SGI_ORIENT_MAX) {
        snprintf(err, errlen, "%d rotations: 1 to %d", rotations, SGI_ORIENT_MAX);
        return -1;
    }
    r->n = n;
    r->rotations = 1;
    memcpy(r->R[0], identity, sizeof identity);
    if (sgi_locator_init(&r->L, m, sphere) < 0) {
        snprintf(err, errlen, "point location failed: the spherical map is not a triangulation");
        goto fail;
    }
    r->dir = malloc(sizeof(double) * 3 * (size_t)n * n);
    if (!r->dir || sgi_octa_map(n, o, r->dir, &r->stats.octa_efficiency) < 0) {
        snprintf(err, errlen, "out of memory");
        goto fail;
    }
    if (o->orient) {
        double t0 = sgi_seconds();
        sgi_orient_stats os;
        r->rotations = sgi_orient_sphere(&r->L, r->dir, n, rotations, r->R, r->efficiency, &os);
        if (r->rotations < 1) {
            snprintf(err, errlen, "orienting the sphere failed: out of memory, or a point off the map");
            goto fail;
        }
        r->stats.orient_before = os.before;
        r->stats.orient_after = os.after;
        r->stats.seconds_orient = sgi_seconds() - t0;
    }
    return 0;
fail:
    sgi_remesher_free(r);
    return -1;
}

int sgi_remesher_image(sgi_remesher *r, int i, float *xyz, int *face, char *err, size_t errlen)
{
    int n = r->n, bad[2];
    if (i < 0 || i >= r->rotations) {
        snprintf(err, errlen, "rotation %d of %d", i, r->rotations);
        return -1;
    }
    const double *R = r->R[i];
    long steps0 = r->L.steps;
    if (sgi_locate_grid(&r->L, R, r->dir, n, xyz, face, bad) < 0) {
        snprintf(err, errlen, "sample (%d, %d) could not be located on the sphere", bad[0], bad[1]);
        return -1;
    }
    r->stats.walk_steps = r->L.steps - steps0;
    memcpy(r->stats.rotation, R, sizeof r->stats.rotation);
    r->stats.orient_after = r->efficiency[i]; /* 0 when not oriented */
    return 0;
}

void sgi_remesher_free(sgi_remesher *r)
{
    sgi_locator_free(&r->L);
    free(r->dir);
    r->dir = NULL;
}
