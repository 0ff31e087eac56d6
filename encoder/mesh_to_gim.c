/* mesh_to_gim.c - parametrization and remeshing, timed. */
#include "mesh_to_gim.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "timer.h"

void sgi_gim_defaults(sgi_gim_options *o)
{
    o->size = 513;
    o->param_faces = SGI_PARAM_FACES;
    o->serve_cuts = 1;
    o->drop_margin = SGI_DROP_MARGIN;
    sgi_octa_defaults(&o->octa);
    sgi_param_defaults(&o->param);
}

int sgi_mesh_to_remesher(const sgi_trimesh *m, const sgi_gim_options *o, int rotations,
                         double *sphere, sgi_remesher *r, sgi_gim_stats *stats, char *err,
                         size_t errlen)
{
    memset(stats, 0, sizeof *stats);
    if (sgi_remesh_check_size(o->size, err, errlen) < 0 ||
        sgi_sphere_parametrize(m, &o->param, sphere, &stats->param, err, errlen) < 0)
        return -1;
    if (o->param.progress)
        o->param.progress(o->param.progress_ctx, "remeshing", 0, o->size);
    double t0 = sgi_seconds();
    int rc = sgi_remesher_init(r, m, sphere, o->size, &o->octa, rotations, err, errlen);
    stats->seconds_remesh = sgi_seconds() - t0;
    stats->remesh = r->stats;
    return rc;
}

int sgi_gim_image(sgi_remesher *r, int i, float *xyz, int *face, sgi_gim_stats *stats, char *err,
                  size_t errlen)
{
    double t0 = sgi_seconds();
    int rc = sgi_remesher_image(r, i, xyz, face, err, errlen);
    stats->seconds_remesh += sgi_seconds() - t0;
    stats->remesh = r->stats;
    return rc;
}

int sgi_mesh_to_gim(const sgi_trimesh *m, const sgi_gim_options *o, float *xyz, double *sphere,
                    sgi_gim_stats *stats, char *err, size_t errlen)
{
    sgi_gim_stats dummy;
    if (!stats)
        stats = &dummy;
    double *s = sphere ? sphere : malloc(sizeof(double) * 3 * (size_t)m->nv);
    sgi_remesher r;
    int rc = -1;
    if (!s)
        snprintf(err, errlen, "out of memory");
    else if (sgi_mesh_to_remesher(m, o, 1, s, &r, stats, err, errlen) == 0) {
        rc = sgi_gim_image(&r, 0, xyz, NULL, stats, err, errlen);
        sgi_remesher_free(&r);
    }
    if (!sphere)
        free(s);
    return rc;
}
