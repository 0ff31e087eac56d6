/* mesh_encode.c - parametrizations tried in parallel, the best coded one kept. */
#include "mesh_encode.h"

#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "surface_distance.h"
#include "timer.h"


/* one parametrization and the images of its best rotations: the best coded
 * one kept in xyz and stream */
typedef struct {
    const sgi_trimesh *m;
    const sgi_trimesh *pm;     /* the mesh parametrized and remeshed: m, or m simplified */
    const sgi_surface *ready, *own_ready; /* m and the side hook's own faces made ready for
                                           * queries once for all jobs (or NULL) */
    sgi_gim_options go;
    const sgi_encode_params *cp;
    const sgi_side_data *side;
    int rotations, measure_all, passes;
    int threads;               /* 2: the job runs alone, its reprojection may use both cores */
    float *xyz, *trial;
    int *face, *face_trial; /* with a side hook: the faces of xyz and trial */
    uint8_t *hole;          /* with a side hook: trial's samples in holes */
    double *sphere;
    uint8_t *stream;
    size_t len;
    int count, kept;           /* candidates tried, best of them */
    sgi_candidate c[SGI_ORIENT_MAX];
    struct decider *decider;   /* the parallel jobs' choice after their first coding, or NULL */
    int index, posted;         /* this job's place in it; its figure given */
    int slot;                  /* its slot of side->cache */
} job;

/* The parallel parametrizations, each coded once and measured, wait for
 * one another: a job whose figure trails the closest by more than
 * drop_margin codes no pass, and one left alone takes both cores for
 * its passes.  A job that fails before its figure gives -INFINITY at its
 * end; `off` (a job without a thread of its own, which runs only after
 * the others) lets every job go on. */
typedef struct decider {
    pthread_mutex_t mu;
    pthread_cond_t cv;
    int count, posted, off;
    double margin; /* sgi_gim_options' drop_margin */
    double psnr[SGI_MAX_PARAMS];
} decider;

static void post(decider *d, job *j, double psnr)
{
    pthread_mutex_lock(&d->mu);
    d->psnr[j->index] = psnr;
    d->posted++;
    j->posted = 1;
    pthread_cond_broadcast(&d->cv);
    pthread_mutex_unlock(&d->mu);
}

/* sgi_target's go_on: 0 (no pass) for a job far behind, else 1, or 2 when
 * every other job is far behind or failed */
static int go_on(void *ctx, double psnr)
{
    job *j = ctx;
    decider *d = j->decider;
    post(d, j, psnr);
    pthread_mutex_lock(&d->mu);
    while (d->posted < d->count && !d->off)
        pthread_cond_wait(&d->cv, &d->mu);
    int threads = 1;
    if (!d->off) {
        double best = -INFINITY;
        for (int i = 0; i < d->count; i++)
            best = fmax(best, d->psnr[i]);
        int near = 0;
        for (int i = 0; i < d->count; i++)
            near += d->psnr[i] >= best - d->margin;
        threads = psnr < best - d->margin ? 0 : near == 1 ? 2 : 1;
    }
    pthread_mutex_unlock(&d->mu);
    return threads;
}

/* the job's parametrization settings, as a candidate reports them */
static sgi_param_options settings(const job *j)
{
    sgi_param_options p = j->go.param;
    p.progress = NULL, p.progress_ctx = NULL;
    return p;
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
    sgi_encode_params cp = *j->cp;
    if (sgi_gim_image(r, i, j->trial, j->face_trial, &c->gim, c->err, sizeof c->err) < 0)
        return -1;
    if (j->side) { /* the budget less what the file holds beside the stream */
        c->side_bytes = j->side->bytes(j->side->ctx, j->trial, j->face_trial, n, j->hole);
        if (c->side_bytes < 0 || (size_t)c->side_bytes >= cp.max_bytes) {
            snprintf(c->err, sizeof c->err, c->side_bytes < 0 ? "out of memory"
                     : "what the file holds beside the stream takes the whole budget");
            return -1;
        }
        cp.max_bytes -= (size_t)c->side_bytes;
    }
    if (sgi_encode_image(j->trial, n, &cp, stream, len, &c->code, c->err, sizeof c->err) < 0)
        return -1;
    if (j->passes > 0 || j->measure_all || r->rotations > 1) {
        sgi_target t = {.surface = j->m, /* whole, however simplified pm is */
                        .own = j->side ? j->side->own : NULL,
                        .hole = j->side ? j->hole : NULL,
                        .surface_ready = j->ready,
                        .own_ready = j->own_ready,
                        .cuts = j->go.serve_cuts,
                        .go_on = j->decider ? go_on : NULL,
                        .go_on_ctx = j};
        if (sgi_reproject_passes(&t, n, &cp, j->passes, j->threads, &c->rp, &c->code, stream,
                                 len, c->err, sizeof c->err) < 0)
            return -1;
    }
    c->ok = 1;
    return 0;
}

/* the options a remeshing depends on, as sgi_remesh_slot keeps them:
 * every field of sgi_param_options but its progress report, and of
 * sgi_octa_options (the sizes below catch a field added to either) */
_Static_assert(sizeof(sgi_param_options) == 5 * sizeof(double) + 2 * sizeof(int) + 2 * sizeof(void *),
               "sgi_param_options changed: compare its new field in same_remeshing");
_Static_assert(sizeof(sgi_octa_options) == sizeof(sgi_domain) + 4 * sizeof(int),
               "sgi_octa_options changed: compare its new field in same_remeshing");
static int same_remeshing(const sgi_remesh_slot *s, const job *j, const sgi_param_options *p)
{
    const sgi_param_options *q = &s->param;
    const sgi_octa_options *a = &s->octa, *b = &j->go.octa;
    return s->sphere && s->pm == j->pm && s->size == j->go.size && s->rotations == j->rotations &&
           q->growth == p->growth && q->tolerance == p->tolerance &&
           q->max_sweeps == p->max_sweeps && q->final_sweeps == p->final_sweeps &&
           q->barrier == p->barrier && q->density == p->density && q->normals == p->normals &&
           a->domain == b->domain && a->optimize == b->optimize && a->coarse == b->coarse &&
           a->sweeps == b->sweeps && a->orient == b->orient;
}

static void slot_clear(sgi_remesh_slot *s)
{
    if (s->sphere)
        sgi_remesher_free(&s->r);
    free(s->sphere);
    memset(s, 0, sizeof *s);
}

/* the size of job j's sphere positions */
static size_t sphere_bytes(const job *j)
{
    return sizeof(double) * 3 * (size_t)j->pm->nv;
}

void sgi_remesh_cache_free(sgi_remesh_cache *c)
{
    for (int i = 0; c && i < SGI_MAX_PARAMS + 1; i++)
        slot_clear(&c->slot[i]);
}

/* Job j's remesher: its slot's when that matches (the seconds then 0:
 * none spent), else made; 0, or -1 with j->c[0].err */
static int remesher_for(job *j, sgi_remesh_slot *slot, sgi_remesher *r, sgi_gim_stats *front,
                        int *cached)
{
    sgi_param_options p = settings(j);
    *cached = slot && same_remeshing(slot, j, &p);
    if (*cached) {
        *r = slot->r, *front = slot->front;
        front->param.seconds_simplify = front->param.seconds_embed = front->seconds_remesh = 0;
        memcpy(j->sphere, slot->sphere, sphere_bytes(j));
        return 0;
    }
    return sgi_mesh_to_remesher(j->pm, &j->go, j->rotations, j->sphere, r, front, j->c[0].err,
                                sizeof j->c[0].err);
}

/* the remesher made for job j, as sgi_remesher_init left it, into its
 * slot with a sphere of its own; freed instead when the copy cannot be had */
static void slot_keep(sgi_remesh_slot *slot, const job *j, const sgi_remesher *fresh,
                      const sgi_gim_stats *front)
{
    slot_clear(slot);
    slot->sphere = malloc(sphere_bytes(j));
    if (!slot->sphere) {
        sgi_remesher r = *fresh;
        sgi_remesher_free(&r);
        return;
    }
    memcpy(slot->sphere, j->sphere, sphere_bytes(j));
    slot->pm = j->pm, slot->size = j->go.size, slot->rotations = j->rotations;
    slot->octa = j->go.octa, slot->param = settings(j);
    slot->r = *fresh, slot->front = *front;
    slot->r.L.p = slot->sphere;
}

static void run_job(job *j)
{
    int n = j->go.size;
    sgi_gim_stats front;
    sgi_remesher r;
    j->kept = -1;
    j->c[0].param = settings(j);
    j->xyz = malloc(sizeof(float) * 3 * (size_t)n * (size_t)n);
    j->trial = malloc(sizeof(float) * 3 * (size_t)n * (size_t)n);
    j->sphere = malloc(sizeof(double) * 3 * (size_t)j->pm->nv);
    if (j->side) {
        j->face = malloc(sizeof(int) * (size_t)n * (size_t)n);
        j->face_trial = malloc(sizeof(int) * (size_t)n * (size_t)n);
        j->hole = malloc((size_t)n * (size_t)n);
    }
    j->count = 1;
    if (!j->xyz || !j->trial || !j->sphere || (j->side && (!j->face || !j->face_trial || !j->hole))) {
        snprintf(j->c[0].err, sizeof j->c[0].err, "out of memory");
        return;
    }
    sgi_remesh_slot *slot = j->side && j->side->cache ? &j->side->cache->slot[j->slot] : NULL;
    int cached;
    if (remesher_for(j, slot, &r, &front, &cached) < 0)
        return;
    const sgi_remesher fresh = r; /* before any image moves its locator's walk on */
    j->count = r.rotations;
    for (int i = 0; i < r.rotations; i++) {
        uint8_t *s = NULL;
        size_t len = 0;
        sgi_candidate *c = &j->c[i];
        if (code_rotation(j, &r, &front, i, c, &s, &len) < 0 ||
            (j->kept >= 0 && sgi_reprojection_psnr(&c->rp) <= sgi_reprojection_psnr(&j->c[j->kept].rp))) {
            free(s);
            continue;
        }
        float *t = j->xyz; /* the best so far */
        j->xyz = j->trial, j->trial = t;
        int *f = j->face;
        j->face = j->face_trial, j->face_trial = f;
        free(j->stream);
        j->stream = s, j->len = len, j->kept = i;
    }
    if (slot && !cached)
        slot_keep(slot, j, &fresh, &front);
    else if (!slot)
        sgi_remesher_free(&r);
}

/* a job, in its thread or this one: however it ends (a parametrization
 * that fails returns early), its figure is given, so that no other job
 * waits for it */
static void *run(void *arg)
{
    job *j = arg;
    run_job(j);
    if (j->decider && !j->posted)
        post(j->decider, j, -INFINITY);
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

sgi_param_options sgi_limb_params(const sgi_param_options *base, size_t bytes)
{
    sgi_param_options p = *base;
    p.barrier = SGI_LIMB_BARRIER;
    p.density = 0;
    p.normals = sgi_normals_for_budget(SGI_LIMB_NORMALS, bytes);
    return p;
}

/* how well the sphere fits the shape: the best stretch efficiency of the
 * jobs' images (129 x 129, turned; the sphere's own efficiency, which a
 * few triangles can ruin, where the sphere was not turned) */
static double best_fit(const job *jobs, int nb)
{
    double fit = 0;
    for (int i = 0; i < nb; i++)
        for (int k = 0; k < jobs[i].count; k++) {
            const sgi_candidate *c = &jobs[i].c[k];
            double e = c->gim.remesh.orient_after > 0 ? c->gim.remesh.orient_after
                                                      : c->gim.param.stretch_efficiency;
            if (c->ok && e > fit)
                fit = e;
        }
    return fit;
}

/* The mesh to parametrize and remesh: m itself, or past go->param_faces
 * faces (and with no side hook, whose faces are m's) m simplified into
 * out->simple, when that is a mesh the parametrization takes.  The image
 * samples the simplified surface; the reprojection passes then move its
 * samples onto m, and every stream is measured against m. */
static const sgi_trimesh *simplified(const sgi_trimesh *m, const sgi_gim_options *go,
                                     const sgi_side_data *side, sgi_mesh_stream *out)
{
    char why[256];
    if (side || go->param_faces <= 0 || m->nf <= go->param_faces)
        return m;
    double t0 = sgi_seconds();
    if (sgi_mesh_decimate(m, (int)(go->param_faces / 2 + 2), &out->simple, why, sizeof why) < 0 ||
        sgi_mesh_validate(&out->simple, why, sizeof why) < 0) {
        sgi_trimesh_free(&out->simple);
        return m; /* the whole mesh, slower */
    }
    out->seconds_simple = sgi_seconds() - t0;
    return &out->simple;
}

static void job_setup(job *j, const sgi_trimesh *m, const sgi_trimesh *pm,
                      const sgi_gim_options *go, const sgi_encode_params *cp,
                      const sgi_side_data *side, const sgi_param_options *param, int rotations,
                      int passes, int measure_all, int progress, int threads)
{
    j->m = m, j->pm = pm, j->go = *go, j->cp = cp, j->side = side, j->threads = threads;
    j->rotations = rotations, j->measure_all = measure_all, j->passes = passes;
    j->go.param = *param;
    if (progress) /* one progress bar */
        j->go.param.progress = go->param.progress, j->go.param.progress_ctx = go->param.progress_ctx;
    else
        j->go.param.progress = NULL;
}

int sgi_encode_mesh(const sgi_trimesh *m, const sgi_gim_options *go, const sgi_encode_params *cp,
                    const sgi_param_options *params, int nb, const sgi_param_options *limb,
                    int rotations, int passes, const sgi_side_data *side, sgi_mesh_stream *out,
                    char *err, size_t errlen)
{
    memset(out, 0, sizeof *out);
    if (nb < 1 || nb > SGI_MAX_PARAMS || rotations < 1 || rotations > SGI_ORIENT_MAX ||
        passes < 0 || passes > SGI_MAX_PASSES) {
        snprintf(err, errlen,
                 "%d parametrizations, %d rotations and %d passes: 1 to %d, 1 to %d and 0 to %d",
                 nb, rotations, passes, SGI_MAX_PARAMS, SGI_ORIENT_MAX, SGI_MAX_PASSES);
        return -1;
    }
    const sgi_trimesh *pm = simplified(m, go, side, out);
    job *jobs = calloc((size_t)nb + 1, sizeof *jobs); /* and the limb job */
    pthread_t th[SGI_MAX_PARAMS];
    int started[SGI_MAX_PARAMS] = {0};
    if (!jobs) {
        snprintf(err, errlen, "out of memory");
        return -1;
    }
    /* the surfaces every job's passes query, made ready once and shared
     * (read only); without them (out of memory) each pass makes its own */
    int measured = passes > 0 || nb > 1 || limb || rotations > 1;
    sgi_surface *whole = measured ? sgi_surface_new(m) : NULL;
    sgi_surface *own = measured && side && side->own ? sgi_surface_new(side->own) : NULL;
    for (int i = 0; i < nb; i++)
        job_setup(&jobs[i], m, pm, go, cp, side, &params[i], rotations, passes,
                  nb > 1 || limb != NULL, i == 0, nb > 1 ? 1 : 2);
    for (int i = 0; i <= nb; i++) /* the limb job's too */
        jobs[i].ready = whole, jobs[i].own_ready = own, jobs[i].slot = i;
    /* one coding each, then only those near the closest go on (one turn
     * of the sphere each: with more, a job's later turns could still win) */
    decider d = {.count = nb, .margin = go->drop_margin};
    pthread_mutex_init(&d.mu, NULL);
    pthread_cond_init(&d.cv, NULL);
    for (int i = 0; nb > 1 && rotations == 1 && passes > 0 && i < nb; i++)
        jobs[i].decider = &d, jobs[i].index = i;
    /* the first parametrization in this thread, the others beside it (in
     * turn if a thread cannot be had) */
    for (int i = 1; i < nb; i++)
        started[i] = pthread_create(&th[i], NULL, run, &jobs[i]) == 0;
    for (int i = 1; i < nb; i++)
        if (!started[i]) {
            pthread_mutex_lock(&d.mu);
            d.off = 1;
            pthread_cond_broadcast(&d.cv);
            pthread_mutex_unlock(&d.mu);
        }
    run(&jobs[0]);
    for (int i = 1; i < nb; i++) {
        if (started[i])
            pthread_join(th[i], NULL);
        else
            run(&jobs[i]);
    }
    pthread_mutex_destroy(&d.mu);
    pthread_cond_destroy(&d.cv);
    /* a shape the sphere fits badly: the limb parametrization too */
    out->fit = best_fit(jobs, nb);
    if (limb && nb < SGI_MAX_PARAMS && out->fit > 0 && out->fit < SGI_LIMBED_EFFICIENCY) {
        job_setup(&jobs[nb], m, pm, go, cp, side, limb, rotations, passes, 1, 1, 2); /* alone */
        run(&jobs[nb++]);
        out->limbed = 1;
    }
    /* every candidate in order; the closest of the jobs' best kept */
    job *k = NULL;
    out->kept = -1;
    for (int i = 0; i < nb; i++) {
        job *j = &jobs[i];
        int best = j->kept >= 0 && (out->kept < 0 || sgi_reprojection_psnr(&j->c[j->kept].rp) >
                                          sgi_reprojection_psnr(&out->cand[out->kept].rp));
        if (best)
            out->kept = out->count + j->kept, k = j;
        memcpy(out->cand + out->count, j->c, sizeof j->c[0] * (size_t)j->count);
        out->count += j->count;
    }
    for (int i = 0; i < nb; i++) {
        free(jobs[i].trial);
        free(jobs[i].face_trial);
        free(jobs[i].hole);
        if (&jobs[i] != k) {
            free(jobs[i].xyz);
            free(jobs[i].face);
            free(jobs[i].sphere);
            free(jobs[i].stream);
        }
    }
    int rc = 0;
    if (!k) {
        snprintf(err, errlen, "%s", out->cand[0].err);
        rc = -1;
    } else {
        out->xyz = k->xyz, out->face = k->face, out->sphere = k->sphere;
        out->stream = k->stream, out->len = k->len;
    }
    free(jobs);
    sgi_surface_free(whole);
    sgi_surface_free(own);
    return rc;
}

void sgi_mesh_stream_free(sgi_mesh_stream *s)
{
    free(s->xyz);
    free(s->face);
    free(s->sphere);
    free(s->stream);
    sgi_trimesh_free(&s->simple);
    memset(s, 0, sizeof *s);
}
