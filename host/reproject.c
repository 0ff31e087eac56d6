/* reproject.c - a shape coded again from its own decode, moved onto the surface. */
#include "reproject.h"

#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "grid_twins.h"
#include "surface_distance.h"
#include "timer.h"

double sgi_target_psnr(const sgi_target *t, const gim *g)
{
    size_t count = (size_t)g->n * (size_t)g->n;
    gim holed = {g->n, t->hole ? malloc(sizeof(float) * 3 * count) : g->xyz};
    sgi_trimesh dm = {0, 0, NULL, NULL};
    sgi_surface_error e;
    double psnr = -1;
    if (!holed.xyz)
        return -1;
    for (size_t i = 0; t->hole && i < count; i++)
        for (int c = 0; c < 3; c++)
            holed.xyz[3 * i + c] = t->hole[i] ? NAN : g->xyz[3 * i + c];
    const sgi_surface *ready = t->own ? t->own_ready : t->surface_ready;
    if (gim_to_trimesh(&holed, &dm) == 0 &&
        (ready ? sgi_surface_distance_from(ready, &dm, SGI_CHOICE_SAMPLES, SGI_CHOICE_SEED, &e)
               : sgi_surface_distance(t->own ? t->own : t->surface, &dm, SGI_CHOICE_SAMPLES,
                                      SGI_CHOICE_SEED, &e)) == 0)
        psnr = e.psnr;
    sgi_trimesh_free(&dm);
    if (t->hole)
        free(holed.xyz);
    return psnr;
}

/* The same surface, sampled where the coded image put its samples: what
 * the coder dropped (the samples' tangential drift over the coarse levels
 * it kept) is no longer detail to code, and the error the coding left is
 * asked back a little more than in full, as the next coding will again
 * fall short of it. */
int sgi_reproject(const sgi_target *t, const gim *g, float *xyz)
{
    int n = g->n;
    size_t count = (size_t)n * (size_t)n;
    double *p = calloc(3 * count, sizeof(double)); /* calloc: gcc 12 cannot tell the copy below fills it */
    if (!p)
        return -1;
    for (size_t i = 0; i < 3 * count; i++)
        p[i] = g->xyz[i];
    int rc = 0;
    if (t->surface_ready)
        sgi_surface_closest(t->surface_ready, p, (long)count, p);
    else
        rc = sgi_closest_points(t->surface, p, (long)count, p);
    for (size_t i = 0; rc == 0 && i < 3 * count; i++)
        xyz[i] = t->hole && t->hole[i / 3]
                     ? g->xyz[i]
                     : (float)(p[i] + SGI_REPROJECT_OVERSHOOT * (p[i] - g->xyz[i]));
    /* boundary twins exactly equal, as the remesher leaves them */
    if (rc == 0)
        sgi_grid_copy_twins(xyz, n, 3 * sizeof(float));
    free(p);
    return rc;
}

/* A stream, its decode and how close that is to the surface. */
typedef struct {
    uint8_t *s;
    size_t len;
    sgi_encode_stats code;
    gim dec;
    double psnr;
} coded;

static void coded_free(coded *c)
{
    free(c->s);
    gim_free(&c->dec);
    memset(c, 0, sizeof *c);
}

/* One pass: the image moved onto tg's surface from decode `from`, coded into *t,
 * decoded and measured; 0, or -1 with err (*t for coded_free). */
static int code_pass(const sgi_target *tg, const gim *from, int n, const sgi_encode_params *cp,
                     float *img, coded *t, char *err, size_t errlen)
{
    if (sgi_reproject(tg, from, img) < 0) {
        snprintf(err, errlen, "out of memory reprojecting the decoded stream");
        return -1;
    }
    if (sgi_encode_image(img, n, cp, &t->s, &t->len, &t->code, err, errlen) < 0)
        return -1;
    if (gim_decode(t->s, t->len, n, &t->dec) < 0 || (t->psnr = sgi_target_psnr(tg, &t->dec)) < 0) {
        snprintf(err, errlen, "out of memory measuring the decoded stream");
        return -1;
    }
    return 0;
}

/* One start's passes after pass 0 (zero): each projects the decode of the
 * closest stream so far (zero or st->out), but the half start's first
 * projects the decode of the first half of zero's stream and is gone on
 * from whatever it measures.  st->passes counts those coded, st->kept the
 * one in *out (0: zero stays the closest), st->done says a pass came no
 * closer and the start is over. */
typedef struct {
    coded out;
    int passes, kept, done;
} start_state;

/* passes st->passes + 1 .. last from start s; 0, or -1 with err */
static int passes_from(const sgi_target *tg, int n, const sgi_encode_params *cp, int last, int s,
                       const coded *zero, start_state *st, double *psnr, float *img, char *err,
                       size_t errlen)
{
    while (!st->done && st->passes < last) {
        int k = ++st->passes;
        const coded *cur = st->kept ? &st->out : zero;
        coded t = {0};
        gim half = {0, NULL};
        int first_half = s == SGI_START_HALF && k == 1;
        if (first_half && gim_decode(zero->s, (size_t)(zero->len * SGI_REPROJECT_HALF), n, &half) < 0) {
            snprintf(err, errlen, "out of memory decoding half the stream");
            return -1;
        }
        int rc = code_pass(tg, first_half ? &half : &cur->dec, n, cp, img, &t, err, errlen);
        gim_free(&half);
        if (rc < 0) {
            coded_free(&t);
            return -1;
        }
        psnr[k] = t.psnr;
        if (!first_half && !(t.psnr > cur->psnr)) { /* no closer: the best so far stays */
            coded_free(&t);
            st->done = 1;
            break;
        }
        coded_free(&st->out);
        st->out = t, st->kept = k;
    }
    return 0;
}

/* one start's race, for a thread of its own */
typedef struct {
    const sgi_target *tg;
    int n, last, s, rc;
    const sgi_encode_params *cp;
    const coded *zero;
    start_state *st;
    double *psnr;
    float *img;
    char err[256];
} race;

static void *run_race(void *arg)
{
    race *r = arg;
    r->rc = passes_from(r->tg, r->n, r->cp, r->last, r->s, r->zero, r->st, r->psnr, r->img, r->err,
                        sizeof r->err);
    return NULL;
}

/* the starts' first passes, with `threads` 2 side by side: the half start
 * in a thread of its own (in turn if none can be had), with its own image; the two share
 * nothing they write, so the streams are those of one thread */
static int race_starts(const sgi_target *tg, int n, const sgi_encode_params *cp, int last,
                       int threads, const coded *zero, start_state *st, sgi_reprojection *c,
                       float *img, char *err, size_t errlen)
{
    race r[SGI_STARTS];
    pthread_t th;
    for (int s = 0; s < SGI_STARTS; s++) {
        r[s] = (race){tg, n, last, s, 0, cp, zero, &st[s], c->pass_psnr[s], img, ""};
        c->pass_psnr[s][0] = zero->psnr;
    }
    float *own = threads > 1 ? malloc(sizeof(float) * 3 * (size_t)n * (size_t)n) : NULL;
    int started = 0;
    if (own) {
        r[SGI_START_HALF].img = own;
        started = pthread_create(&th, NULL, run_race, &r[SGI_START_HALF]) == 0;
    }
    run_race(&r[SGI_START_WHOLE]);
    if (started)
        pthread_join(th, NULL);
    else
        run_race(&r[SGI_START_HALF]);
    free(own);
    for (int s = 0; s < SGI_STARTS; s++)
        if (r[s].rc < 0) {
            snprintf(err, errlen, "%s", r[s].err);
            return -1;
        }
    return 0;
}

/* the start whose kept stream is closer; the whole start's is never
 * farther than zero */
static int closer_start(const sgi_reprojection *c, const start_state *st)
{
    return c->pass_psnr[SGI_START_HALF][st[SGI_START_HALF].kept] >
                   c->pass_psnr[SGI_START_WHOLE][st[SGI_START_WHOLE].kept]
               ? SGI_START_HALF
               : SGI_START_WHOLE;
}

int sgi_reproject_passes(const sgi_target *target, int n, const sgi_encode_params *cp, int passes,
                         int threads, sgi_reprojection *c, sgi_encode_stats *code, uint8_t **stream,
                         size_t *len, char *err, size_t errlen)
{
    int rc = -1;
    double t0 = sgi_seconds();
    coded zero = {*stream, *len, *code, {0, NULL}, 0};
    start_state st[SGI_STARTS];
    memset(st, 0, sizeof st);
    memset(c, 0, sizeof *c);
    /* the surfaces made ready once for every pass's queries */
    sgi_target ready = *target, *tg = &ready;
    sgi_surface *near = target->surface_ready ? NULL : sgi_surface_new(target->surface);
    sgi_surface *own = target->own && !target->own_ready ? sgi_surface_new(target->own) : NULL;
    if (near)
        ready.surface_ready = near;
    if (own)
        ready.own_ready = own;
    float *img = malloc(sizeof(float) * 3 * (size_t)n * (size_t)n);
    if (!ready.surface_ready || (ready.own && !ready.own_ready) || !img || gim_decode(*stream, *len, n, &zero.dec) < 0 || (zero.psnr = sgi_target_psnr(tg, &zero.dec)) < 0) {
        snprintf(err, errlen, "out of memory measuring the decoded stream");
        goto done;
    }
    /* the passes code with the normal weight the first coding's search
     * chose, open and closed loop (against the full search, from bunny00,
     * camel, armadillo and man at 1.5 / 3 / 12 KB: the same figure in 10 of
     * 12 files, the other two -0.04 and +0.08 dB; 1.1 s less) */
    sgi_encode_params pass = *cp;
    if (pass.search)
        pass.search = 2, pass.normal_weight = code->normal_weight;
    int first = passes < SGI_RACE_PASSES ? passes : SGI_RACE_PASSES;
    if (race_starts(tg, n, &pass, first, threads, &zero, st, c, img, err, errlen) < 0)
        goto done;
    /* the closer start goes on alone */
    c->start_kept = closer_start(c, st);
    if (passes_from(tg, n, &pass, passes, c->start_kept, &zero, &st[c->start_kept],
                    c->pass_psnr[c->start_kept], img, err, errlen) < 0)
        goto done;
    for (int s = 0; s < SGI_STARTS; s++)
        c->passes[s] = st[s].passes;
    c->passes_kept = st[c->start_kept].kept;
    if (c->passes_kept) {
        coded *k = &st[c->start_kept].out;
        free(*stream);
        *stream = k->s, *len = k->len, *code = k->code;
        k->s = NULL;
    }
    rc = 0;
done:
    c->seconds = sgi_seconds() - t0;
    gim_free(&zero.dec);
    for (int s = 0; s < SGI_STARTS; s++)
        coded_free(&st[s].out);
    free(img);
    sgi_surface_free(near);
    sgi_surface_free(own);
    return rc;
}

int sgi_encode_image_reprojected(const float *xyz, int n, int passes, const sgi_encode_params *cp,
                                 uint8_t **stream, size_t *len, sgi_reprojection *c,
                                 sgi_encode_stats *code, char *err, size_t errlen)
{
    memset(c, 0, sizeof *c);
    *stream = NULL, *len = 0;
    if (passes < 0 || passes > SGI_MAX_PASSES) {
        snprintf(err, errlen, "%d passes: 0 to %d", passes, SGI_MAX_PASSES);
        return -1;
    }
    if (sgi_encode_image(xyz, n, cp, stream, len, code, err, errlen) < 0)
        return -1;
    if (passes == 0)
        return 0;
    /* the image's own surface, as the decoder triangulates it */
    gim g = {n, (float *)xyz};
    sgi_trimesh m = {0, 0, NULL, NULL};
    int rc = -1;
    if (gim_to_trimesh(&g, &m) < 0)
        snprintf(err, errlen, "out of memory");
    else
        rc = sgi_reproject_passes(&(sgi_target){.surface = &m}, n, cp, passes, 2, c, code, stream,
                                  len, err, errlen);
    if (rc < 0) {
        free(*stream);
        *stream = NULL, *len = 0;
    }
    sgi_trimesh_free(&m);
    return rc;
}
