/* mesh_encode.c - parametrizations tried in parallel, the best coded one kept. */
#include "mesh_encode.h"

#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "gim.h"
#include "grid_twins.h"
#include "sgi_grid.h"
#include "sgi_decoder.h"
#include "surface_distance.h"
#include "timer.h"

/* one parametrization and the images of its best rotations: the best coded
 * one kept in xyz and stream */
typedef struct {
    const sgi_trimesh *m;
    sgi_gim_options go;
    const sgi_encode_params *cp;
    int rotations, measure_all, passes;
    float *xyz, *trial;
    double *sphere;
    uint8_t *stream;
    size_t len;
    int count, kept;           /* candidates tried, best of them */
    sgi_candidate c[SGI_ORIENT_MAX];
} job;

/* the stream decoded, as world coordinates; 0, or -1 when out of memory */
static int decode_image(const uint8_t *s, size_t len, int n, gim *g)
{
    int32_t *buf = malloc(SGI_DECODER_BUFFER_SIZE((uint32_t)n));
    if (!buf)
        return -1;
    sgi_decoder d;
    sgi_image im;
    int rc = -1;
    g->n = 0, g->xyz = NULL;
    if (sgi_decoder_init(&d, buf, SGI_DECODER_BUFFER_SIZE((uint32_t)n), SGI_LEVEL_FINEST) >= 0 &&
        sgi_decoder_feed(&d, s, len) >= 0 && sgi_decoder_finish(&d, &im) >= 0) {
        const sgi_info *in = sgi_decoder_info(&d);
        rc = gim_from_decoded(im.samples, (int)im.grid, in->offset_bits, in->scale_bits, g);
    }
    free(buf);
    return rc;
}

/* the symmetric surface distance from the mesh to a decoded image, as
 * PSNR; -1 when out of memory */
static double measure(const sgi_trimesh *m, const gim *g)
{
    sgi_trimesh dm = {0, 0, NULL, NULL};
    sgi_surface_error e;
    double psnr = -1;
    if (gim_to_trimesh(g, &dm) == 0 &&
        sgi_surface_distance(m, &dm, SGI_CHOICE_SAMPLES, SGI_CHOICE_SEED, &e) == 0)
        psnr = e.psnr;
    sgi_trimesh_free(&dm);
    return psnr;
}

/* Each sample of decoded image g moved onto the mesh, to its nearest point,
 * and past it by SGI_REPROJECT_OVERSHOOT of the way it came, into xyz: the
 * same surface, sampled where the coded image put its samples, so that
 * what the coder dropped (the tangential drift of the samples over the
 * coarse levels it kept) is no longer detail to code, and the error the
 * coding left is asked back a little more than in full, as the next coding
 * will again fall short of it.  0, or -1 when out of memory. */
int sgi_reproject(const sgi_trimesh *m, const gim *g, float *xyz)
{
    int n = g->n;
    size_t count = (size_t)n * (size_t)n;
    double *p = calloc(3 * count, sizeof(double)); /* calloc: gcc 12 cannot tell the copy below fills it */
    if (!p)
        return -1;
    for (size_t i = 0; i < 3 * count; i++)
        p[i] = g->xyz[i];
    int rc = sgi_closest_points(m, p, (long)count, p);
    for (size_t i = 0; rc == 0 && i < 3 * count; i++)
        xyz[i] = (float)(p[i] + SGI_REPROJECT_OVERSHOOT * (p[i] - g->xyz[i]));
    /* boundary twins exactly equal, as the remesher leaves them */
    if (rc == 0)
        sgi_grid_copy_twins(xyz, n, 3 * sizeof(float));
    free(p);
    return rc;
}

/* the job's parametrization settings, as a candidate reports them */
static sgi_param_options settings(const job *j)
{
    sgi_param_options p = j->go.param;
    p.progress = NULL, p.progress_ctx = NULL;
    return p;
}

/* The n x n image's stream (coded with cp) measured against surface m,
 * then coded again from its reprojected decode, pass after pass (`passes`
 * at most, none with 0), the closest to m kept; c->psnr its measure.  The
 * image itself is not changed: a reprojected image suits the one budget
 * whose decode made it (the camel's at 3 KB samples the mesh to 74.7 dB,
 * against 87.3 for the remesh).  0, or -1 with c->err. */
static int reproject_passes(const sgi_trimesh *m, int n, const sgi_encode_params *cp, int passes,
                            sgi_candidate *c, uint8_t **stream, size_t *len)
{
    int rc = -1;
    double t0 = sgi_seconds();
    gim g = {0, NULL};
    float *img = malloc(sizeof(float) * 3 * (size_t)n * (size_t)n);
    if (!img || decode_image(*stream, *len, n, &g) < 0 || (c->psnr = measure(m, &g)) < 0) {
        snprintf(c->err, sizeof c->err, "out of memory measuring the decoded stream");
        goto done;
    }
    c->pass_psnr[0] = c->psnr;
    /* the passes code with the normal weight the first coding's search
     * chose, open and closed loop (against the full search, from bunny00,
     * camel, armadillo and man at 1.5 / 3 / 12 KB: the same figure in 10 of
     * 12 files, the other two -0.04 and +0.08 dB; 1.1 s less) */
    sgi_encode_params pass = *cp;
    if (pass.search)
        pass.search = 2, pass.normal_weight = c->code.normal_weight;
    for (int k = 1; k <= passes; k++) {
        uint8_t *s = NULL;
        size_t l = 0;
        sgi_encode_stats st;
        double psnr = -1;
        if (sgi_reproject(m, &g, img) < 0 ||
            sgi_encode_image(img, n, &pass, &s, &l, &st, c->err, sizeof c->err) < 0)
            goto done;
        gim_free(&g);
        if (decode_image(s, l, n, &g) < 0 || (psnr = measure(m, &g)) < 0) {
            free(s);
            snprintf(c->err, sizeof c->err, "out of memory measuring the decoded stream");
            goto done;
        }
        c->pass_psnr[k] = psnr;
        c->passes = k;
        if (!(psnr > c->psnr)) { /* no better: the best so far stays */
            free(s);
            break;
        }
        free(*stream);
        *stream = s, *len = l;
        c->psnr = psnr, c->code = st, c->passes_kept = k;
    }
    rc = 0;
done:
    c->seconds_reproject = sgi_seconds() - t0;
    gim_free(&g);
    free(img);
    return rc;
}

/* image, stream and (if there are others to beat, or passes to choose
 * among) measure of candidate c under rotation i of r; 0, or -1 with
 * c->err */
static int code_rotation(job *j, sgi_remesher *r, const sgi_gim_stats *front, int i,
                         sgi_candidate *c, uint8_t **stream, size_t *len)
{
    int n = j->go.size;
    c->param = settings(j);
    c->rotation = i;
    c->gim = *front;
    if (sgi_gim_image(r, i, j->trial, &c->gim, c->err, sizeof c->err) < 0 ||
        sgi_encode_image(j->trial, n, j->cp, stream, len, &c->code, c->err, sizeof c->err) < 0)
        return -1;
    if (j->passes > 0 || j->measure_all || r->rotations > 1) {
        if (reproject_passes(j->m, n, j->cp, j->passes, c, stream, len) < 0)
            return -1;
    }
    c->ok = 1;
    return 0;
}

static void *run(void *arg)
{
    job *j = arg;
    int n = j->go.size;
    sgi_gim_stats front;
    sgi_remesher r;
    j->kept = -1;
    j->c[0].param = settings(j);
    j->xyz = malloc(sizeof(float) * 3 * (size_t)n * (size_t)n);
    j->trial = malloc(sizeof(float) * 3 * (size_t)n * (size_t)n);
    j->sphere = malloc(sizeof(double) * 3 * (size_t)j->m->nv);
    j->count = 1;
    if (!j->xyz || !j->trial || !j->sphere) {
        snprintf(j->c[0].err, sizeof j->c[0].err, "out of memory");
        return NULL;
    }
    if (sgi_mesh_to_remesher(j->m, &j->go, j->rotations, j->sphere, &r, &front, j->c[0].err,
                             sizeof j->c[0].err) < 0)
        return NULL;
    j->count = r.rotations;
    for (int i = 0; i < r.rotations; i++) {
        uint8_t *s = NULL;
        size_t len = 0;
        sgi_candidate *c = &j->c[i];
        if (code_rotation(j, &r, &front, i, c, &s, &len) < 0 ||
            (j->kept >= 0 && c->psnr <= j->c[j->kept].psnr)) {
            free(s);
            continue;
        }
        float *t = j->xyz; /* the best so far */
        j->xyz = j->trial, j->trial = t;
        free(j->stream);
        j->stream = s, j->len = len, j->kept = i;
    }
    sgi_remesher_free(&r);
    return NULL;
}

double sgi_normals_for_budget(double s, size_t bytes)
{
    if (bytes >= SGI_NORMALS_FULL_BYTES)
        return s;
    double b = bytes < SGI_NORMALS_LOW_BYTES ? SGI_NORMALS_LOW_BYTES : (double)bytes;
    /* to three decimals, so that the options -v prints ask for this very map */
    return round(s * pow(SGI_NORMALS_FULL_BYTES / b, SGI_NORMALS_POWER) * 1000) / 1000;
}

int sgi_default_params(const sgi_param_options *base, size_t bytes, sgi_param_options *out)
{
    out[0] = out[1] = *base;
    out[1].barrier = SGI_STRONG_BARRIER;
    out[1].density = 0;
    out[1].normals = SGI_STRONG_NORMALS;
    for (int i = 0; i < 2; i++)
        out[i].normals = sgi_normals_for_budget(out[i].normals, bytes);
    return 2;
}

int sgi_encode_mesh(const sgi_trimesh *m, const sgi_gim_options *go, const sgi_encode_params *cp,
                    const sgi_param_options *params, int nb, int rotations, int passes,
                    sgi_mesh_stream *out, char *err, size_t errlen)
{
    memset(out, 0, sizeof *out);
    if (nb < 1 || nb > SGI_MAX_PARAMS || rotations < 1 || rotations > SGI_ORIENT_MAX ||
        passes < 0 || passes > SGI_MAX_PASSES) {
        snprintf(err, errlen,
                 "%d parametrizations, %d rotations and %d passes: 1 to %d, 1 to %d and 0 to %d",
                 nb, rotations, passes, SGI_MAX_PARAMS, SGI_ORIENT_MAX, SGI_MAX_PASSES);
        return -1;
    }
    job *jobs = calloc((size_t)nb, sizeof *jobs);
    pthread_t th[SGI_MAX_PARAMS];
    int started[SGI_MAX_PARAMS] = {0};
    if (!jobs) {
        snprintf(err, errlen, "out of memory");
        return -1;
    }
    for (int i = 0; i < nb; i++) {
        jobs[i].m = m, jobs[i].go = *go, jobs[i].cp = cp;
        jobs[i].rotations = rotations, jobs[i].measure_all = nb > 1, jobs[i].passes = passes;
        jobs[i].go.param = params[i];
        if (i == 0) /* one progress bar */
            jobs[i].go.param.progress = go->param.progress,
            jobs[i].go.param.progress_ctx = go->param.progress_ctx;
        else
            jobs[i].go.param.progress = NULL;
    }
    /* the first parametrization in this thread, the others beside it (in
     * turn if a thread cannot be had) */
    for (int i = 1; i < nb; i++)
        started[i] = pthread_create(&th[i], NULL, run, &jobs[i]) == 0;
    run(&jobs[0]);
    for (int i = 1; i < nb; i++) {
        if (started[i])
            pthread_join(th[i], NULL);
        else
            run(&jobs[i]);
    }
    /* every candidate in order; the closest of the jobs' best kept */
    job *k = NULL;
    out->kept = -1;
    for (int i = 0; i < nb; i++) {
        job *j = &jobs[i];
        int best = j->kept >= 0 && (out->kept < 0 || j->c[j->kept].psnr > out->cand[out->kept].psnr);
        if (best)
            out->kept = out->count + j->kept, k = j;
        memcpy(out->cand + out->count, j->c, sizeof j->c[0] * (size_t)j->count);
        out->count += j->count;
    }
    for (int i = 0; i < nb; i++) {
        free(jobs[i].trial);
        if (&jobs[i] != k) {
            free(jobs[i].xyz);
            free(jobs[i].sphere);
            free(jobs[i].stream);
        }
    }
    int rc = 0;
    if (!k) {
        snprintf(err, errlen, "%s", out->cand[0].err);
        rc = -1;
    } else {
        out->xyz = k->xyz, out->sphere = k->sphere;
        out->stream = k->stream, out->len = k->len;
    }
    free(jobs);
    return rc;
}

int sgi_encode_image_reprojected(const float *xyz, int n, int passes, const sgi_encode_params *cp,
                                 uint8_t **stream, size_t *len, sgi_candidate *c, char *err,
                                 size_t errlen)
{
    memset(c, 0, sizeof *c);
    *stream = NULL, *len = 0;
    if (passes < 0 || passes > SGI_MAX_PASSES) {
        snprintf(err, errlen, "%d passes: 0 to %d", passes, SGI_MAX_PASSES);
        return -1;
    }
    if (sgi_encode_image(xyz, n, cp, stream, len, &c->code, err, errlen) < 0)
        return -1;
    if (passes == 0)
        return 0;
    /* the image's own surface, as the decoder triangulates it */
    gim g = {n, (float *)xyz};
    sgi_trimesh m = {0, 0, NULL, NULL};
    int rc = gim_to_trimesh(&g, &m) < 0 ? -1 : reproject_passes(&m, n, cp, passes, c, stream, len);
    if (rc < 0) {
        snprintf(err, errlen, "%s", c->err[0] ? c->err : "out of memory");
        free(*stream);
        *stream = NULL, *len = 0;
    }
    sgi_trimesh_free(&m);
    return rc;
}

void sgi_mesh_stream_free(sgi_mesh_stream *s)
{
    free(s->xyz);
    free(s->sphere);
    free(s->stream);
    memset(s, 0, sizeof *s);
}
