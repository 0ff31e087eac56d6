/* mesh_to_gim.c - parametrization and remeshing, timed. */
#include "mesh_to_gim.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "timer.h"

void sgi_gim_defaults(sgi_gim_options *o)
{
    o->size = 513;
    sgi_octa_defaults(&o->octa);
    sgi_param_defaults(&o->param);
}

int sgi_mesh_to_gim(const sgi_trimesh *m, const sgi_gim_options *o, float *xyz, double *sphere,
                    sgi_gim_stats *stats, char *err, size_t errlen)
{
    sgi_gim_stats dummy;
    if (!stats)
        stats = &dummy;
    memset(stats, 0, sizeof *stats);
    int n = o->size;
    if (n < 65 || n > 1025 || ((n - 1) & (n - 2))) {
        snprintf(err, errlen, "size %d: the geometry image is 2^k+1 from 65 to 1025", n);
        return -1;
    }
    double *s = sphere ? sphere : malloc(sizeof(double) * 3 * (size_t)m->nv);
    if (!s) {
        snprintf(err, errlen, "out of memory");
        return -1;
    }
    int rc = sgi_sphere_parametrize(m, &o->param, s, &stats->param, err, errlen);
    if (rc == 0) {
        if (o->param.progress)
            o->param.progress(o->param.progress_ctx, "remeshing", 0, 1);
        double t0 = sgi_seconds();
        rc = sgi_remesh(m, s, n, &o->octa, xyz, &stats->remesh, err, errlen);
        stats->seconds_remesh = sgi_seconds() - t0;
    }
    if (!sphere)
        free(s);
    return rc;
}
