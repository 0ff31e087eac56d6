/* reproject.c - a shape coded again from its own decode, moved onto the surface. */
#include "reproject.h"

#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "grid_twins.h"
#include "sgi_grid.h"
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
        (ready ? sgi_surface_distance_from(ready, &dm, sgi_choice_samples(g->n), SGI_CHOICE_SEED, &e)
               : sgi_surface_distance(t->own ? t->own : t->surface, &dm, sgi_choice_samples(g->n),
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
static int reproject_by(const sgi_target *t, const gim *g, double overshoot, float *xyz)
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
                     : (float)(p[i] + overshoot * (p[i] - g->xyz[i]));
    /* boundary twins exactly equal, as the remesher leaves them */
    if (rc == 0)
        sgi_grid_copy_twins(xyz, n, 3 * sizeof(float));
    free(p);
    return rc;
}

int sgi_reproject(const sgi_target *t, const gim *g, float *xyz)
{
    return reproject_by(t, g, SGI_REPROJECT_OVERSHOOT, xyz);
}

/* the grid surface's normal at sample (i, j) of x (unnormalised, from
 * the central differences across it, read past the image's edge by the
 * spherical boundary rules as closed_loop.c reads them) and the sample
 * spacing there */
static double grid_normal(const float *x, int n, int i, int j, double nn[3])
{
    const float *p[4] = {x + sgi_grid_index(n, 1, n, i + 1, j), x + sgi_grid_index(n, 1, n, i - 1, j),
                         x + sgi_grid_index(n, 1, n, i, j + 1), x + sgi_grid_index(n, 1, n, i, j - 1)};
    double a[3], b[3], s = 0;
    for (int c = 0; c < 3; c++) {
        a[c] = p[0][c] - p[1][c];
        b[c] = p[2][c] - p[3][c];
        s += (a[c] * a[c] + b[c] * b[c]) / 4;
    }
    nn[0] = a[1] * b[2] - a[2] * b[1];
    nn[1] = a[2] * b[0] - a[0] * b[2];
    nn[2] = a[0] * b[1] - a[1] * b[0];
    return sqrt(s / 2);
}

/* cut := x moved toward cut along x's grid surface: the part of each
 * offset tangent there, at most `step` sample spacings.  Projected from
 * there, a sample lands on the sheet it came from, where the cut's own
 * (a coarse decode: a thin limb shrunk to a stub) would land on another. */
static void along_surface(const gim *x, gim *cut, double step)
{
    int n = x->n;
    for (int j = 0; j < n; j++)
        for (int i = 0; i < n; i++) {
            size_t k = 3 * ((size_t)j * n + i);
            double nn[3], d[3], t[3], tl = 0;
            double sp = grid_normal(x->xyz, n, i, j, nn);
            double l2 = nn[0] * nn[0] + nn[1] * nn[1] + nn[2] * nn[2];
            for (int c = 0; c < 3; c++)
                d[c] = cut->xyz[k + c] - x->xyz[k + c];
            double dn = l2 > 0 ? (d[0] * nn[0] + d[1] * nn[1] + d[2] * nn[2]) / l2 : 0;
            for (int c = 0; c < 3; c++) {
                t[c] = l2 > 0 ? d[c] - dn * nn[c] : 0;
                tl += t[c] * t[c];
            }
            tl = sqrt(tl);
            double f = tl > step * sp ? step * sp / tl : 1;
            for (int c = 0; c < 3; c++)
                cut->xyz[k + c] = (float)(x->xyz[k + c] + f * t[c]);
        }
}

/* the cuts of a stream of len bytes the cuts start serves (section in
 * reproject.h), smallest first; 0 when fewer than two are large enough */
static int cut_sizes(size_t len, size_t cut[SGI_CUTS])
{
    int nc = 0;
    for (int k = SGI_CUTS; k >= 1; k--)
        if ((len >> k) >= SGI_CUT_MIN_BYTES)
            cut[nc++] = len >> k;
    return nc >= 2 ? nc : 0;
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
static int code_pass(const sgi_target *tg, const gim *from, double overshoot, int n,
                     const sgi_encode_params *cp, float *img, coded *t, char *err, size_t errlen)
{
    if (reproject_by(tg, from, overshoot, img) < 0) {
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
 * closest stream so far (zero or st->out), but a start's first st->ncuts
 * project the cuts st->cut of the stream the pass before coded (the half
 * start: the first half of zero's; the cuts start: its ladder, along the
 * surface), and it is gone on from whatever those measure.  st->passes
 * counts those coded, st->kept the one in *out (0: zero stays the
 * closest), st->done says a pass came no closer and the start is over. */
typedef struct {
    coded out;
    int passes, kept, done;
    int ncuts; /* the whole start's 0, the half start's 1, the cuts start's 0 (it
                * codes nothing) or 2 .. SGI_CUTS */
    size_t cut[SGI_CUTS];
} start_state;

/* passes st->passes + 1 .. last from start s (the cuts start's cuts after
 * the first on top); 0, or -1 with err */
static int passes_from(const sgi_target *tg, int n, const sgi_encode_params *cp, int last, int s,
                       const coded *zero, start_state *st, double *psnr, float *img, char *err,
                       size_t errlen)
{
    if (s == SGI_START_CUTS)
        last = st->ncuts ? last + st->ncuts - 1 : 0;
    while (!st->done && st->passes < last) {
        int k = ++st->passes;
        const coded *cur = st->kept ? &st->out : zero;
        coded t = {0};
        gim from = {0, NULL};
        int cutting = k <= st->ncuts;
        double over = SGI_REPROJECT_OVERSHOOT;
        if (cutting) {
            if (gim_decode(cur->s, st->cut[k - 1], n, &from) < 0) {
                snprintf(err, errlen, "out of memory decoding a cut of the stream");
                return -1;
            }
            if (s == SGI_START_CUTS)
                along_surface(&cur->dec, &from, SGI_CUT_STEP), over = 0;
        }
        int rc = code_pass(tg, cutting ? &from : &cur->dec, over, n, cp, img, &t, err, errlen);
        gim_free(&from);
        if (rc < 0) {
            coded_free(&t);
            return -1;
        }
        psnr[k] = t.psnr;
        if (!cutting && !(t.psnr > cur->psnr)) { /* no closer: the best so far stays */
            coded_free(&t);
            st->done = 1;
            break;
        }
        coded_free(&st->out);
        st->out = t, st->kept = k;
    }
    return 0;
}

/* one start's race */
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

/* starts raced one after another, in a thread of their own */
typedef struct {
    race *r[SGI_STARTS];
    int n;
} lane;

static void *run_lane(void *arg)
{
    lane *l = arg;
    for (int i = 0; i < l->n; i++) {
        race *r = l->r[i];
        r->rc = passes_from(r->tg, r->n, r->cp, r->last, r->s, r->zero, r->st, r->psnr, r->img,
                            r->err, sizeof r->err);
    }
    return NULL;
}

/* The starts' first passes in two lanes, with `threads` 2 side by side:
 * the whole start in this one, the half start beside it, or (when there
 * are cuts) the half start after it and the cuts start beside the two,
 * its cuts taking about as long.  The second lane has its own image (in
 * turn if no thread can be had); the lanes share nothing they write, so
 * the streams are those of one thread. */
static int race_starts(const sgi_target *tg, int n, const sgi_encode_params *cp, int last,
                       int threads, const coded *zero, start_state *st, sgi_reprojection *c,
                       float *img, char *err, size_t errlen)
{
    race r[SGI_STARTS];
    for (int s = 0; s < SGI_STARTS; s++) {
        r[s] = (race){tg, n, last, s, 0, cp, zero, &st[s], c->pass_psnr[s], img, ""};
        c->pass_psnr[s][0] = zero->psnr;
    }
    lane here = {{&r[SGI_START_WHOLE]}, 1}, beside = {{&r[SGI_START_HALF]}, 1};
    if (st[SGI_START_CUTS].ncuts)
        here.r[here.n++] = &r[SGI_START_HALF], beside.r[0] = &r[SGI_START_CUTS];
    float *own = threads > 1 ? malloc(sizeof(float) * 3 * (size_t)n * (size_t)n) : NULL;
    pthread_t th;
    int started = 0;
    if (own) {
        beside.r[0]->img = own;
        started = pthread_create(&th, NULL, run_lane, &beside) == 0;
    }
    run_lane(&here);
    if (started)
        pthread_join(th, NULL);
    else
        run_lane(&beside);
    free(own);
    for (int s = 0; s < SGI_STARTS; s++)
        if (r[s].rc < 0) {
            snprintf(err, errlen, "%s", r[s].err);
            return -1;
        }
    return 0;
}

/* The half start only when the half holds the header and the coarsest
 * level whole: a smaller cut (a small part's stream of a hundred bytes)
 * decodes to about a point, the start measures tens of dB under the
 * others, and measuring a decode of coincident triangles tests each
 * against every sample (bones: 4.5 s a part of 46 faces). */
static int half_decodes(const sgi_encode_stats *code, size_t cut)
{
    return cut >= code->header_bytes + code->packet_bytes[0];
}

/* the start whose kept stream is closest (the whole start's is never
 * farther than zero), or the cuts start within SGI_CUT_TOLERANCE of it */
static int closer_start(const sgi_reprojection *c, const start_state *st)
{
    int best = SGI_START_WHOLE;
    for (int s = 1; s < SGI_STARTS; s++)
        if (st[s].passes && c->pass_psnr[s][st[s].kept] > c->pass_psnr[best][st[best].kept])
            best = s;
    int cu = SGI_START_CUTS;
    if (st[cu].passes && c->pass_psnr[cu][st[cu].kept] >= c->pass_psnr[best][st[best].kept] - SGI_CUT_TOLERANCE)
        best = cu;
    return best;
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
    st[SGI_START_HALF].ncuts = 1;
    st[SGI_START_HALF].cut[0] = (size_t)(*len * SGI_REPROJECT_HALF);
    st[SGI_START_HALF].done = !half_decodes(code, st[SGI_START_HALF].cut[0]);
    if (target->cuts)
        st[SGI_START_CUTS].ncuts = cut_sizes(*len, st[SGI_START_CUTS].cut);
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
    c->pass_psnr[SGI_START_WHOLE][0] = zero.psnr;
    if (tg->go_on && (threads = tg->go_on(tg->go_on_ctx, zero.psnr)) == 0) {
        c->dropped = 1;
        rc = 0;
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

int sgi_encode_image_reprojected(const float *xyz, int n, int passes, int cuts,
                                 const sgi_encode_params *cp, uint8_t **stream, size_t *len, sgi_reprojection *c,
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
        rc = sgi_reproject_passes(&(sgi_target){.surface = &m, .cuts = cuts}, n, cp, passes, 2, c, code, stream,
                                  len, err, errlen);
    if (rc < 0) {
        free(*stream);
        *stream = NULL, *len = 0;
    }
    sgi_trimesh_free(&m);
    return rc;
}
