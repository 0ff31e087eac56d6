/* mesh_encode.c - parametrizations tried in parallel, the best coded one kept. */
#include "mesh_encode.h"

#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "gim.h"
#include "sgi_decoder.h"
#include "surface_distance.h"

typedef struct {
    const sgi_trimesh *m;
    sgi_gim_options go;
    const sgi_encode_params *cp;
    int measure;
    float *xyz;
    double *sphere;
    uint8_t *stream;
    size_t len;
    sgi_candidate *c;
} job;

/* the symmetric surface distance from the mesh to the decoded stream, as
 * PSNR; -1 when out of memory */
static double measure(const sgi_trimesh *m, const uint8_t *s, size_t len, int n)
{
    int32_t *buf = malloc(SGI_DECODER_BUFFER_SIZE((uint32_t)n));
    if (!buf)
        return -1;
    sgi_decoder d;
    sgi_image im;
    gim g = {0, NULL};
    sgi_trimesh dm = {0, 0, NULL, NULL};
    sgi_surface_error e;
    double psnr = -1;
    if (sgi_decoder_init(&d, buf, SGI_DECODER_BUFFER_SIZE((uint32_t)n), SGI_LEVEL_FINEST) >= 0 &&
        sgi_decoder_feed(&d, s, len) >= 0 && sgi_decoder_finish(&d, &im) >= 0) {
        const sgi_info *in = sgi_decoder_info(&d);
        if (gim_from_decoded(im.samples, (int)im.grid, in->offset_bits, in->scale_bits, &g) == 0 &&
            gim_to_trimesh(&g, &dm) == 0 &&
            sgi_surface_distance(m, &dm, SGI_CHOICE_SAMPLES, 1, &e) == 0)
            psnr = e.psnr;
    }
    sgi_trimesh_free(&dm);
    gim_free(&g);
    free(buf);
    return psnr;
}

static void *run(void *arg)
{
    job *j = arg;
    sgi_candidate *c = j->c;
    int n = j->go.size;
    j->xyz = malloc(sizeof(float) * 3 * (size_t)n * (size_t)n);
    j->sphere = malloc(sizeof(double) * 3 * (size_t)j->m->nv);
    if (!j->xyz || !j->sphere) {
        snprintf(c->err, sizeof c->err, "out of memory");
        return NULL;
    }
    if (sgi_mesh_to_gim(j->m, &j->go, j->xyz, j->sphere, &c->gim, c->err, sizeof c->err) < 0 ||
        sgi_encode_image(j->xyz, n, j->cp, &j->stream, &j->len, &c->code, c->err, sizeof c->err) < 0)
        return NULL;
    if (j->measure && (c->psnr = measure(j->m, j->stream, j->len, n)) < 0) {
        snprintf(c->err, sizeof c->err, "out of memory measuring the decoded stream");
        return NULL;
    }
    c->ok = 1;
    return NULL;
}

int sgi_encode_mesh(const sgi_trimesh *m, const sgi_gim_options *go, const sgi_encode_params *cp,
                    const double *barriers, int nb, sgi_mesh_stream *out, char *err, size_t errlen)
{
    memset(out, 0, sizeof *out);
    if (nb < 1 || nb > SGI_MAX_CANDIDATES) {
        snprintf(err, errlen, "%d barrier weights: 1 to %d", nb, SGI_MAX_CANDIDATES);
        return -1;
    }
    job jobs[SGI_MAX_CANDIDATES];
    pthread_t th[SGI_MAX_CANDIDATES];
    int started[SGI_MAX_CANDIDATES] = {0};
    for (int i = 0; i < nb; i++) {
        jobs[i] = (job){m, *go, cp, nb > 1, NULL, NULL, NULL, 0, &out->cand[i]};
        jobs[i].go.param.barrier = barriers[i];
        out->cand[i].barrier = barriers[i];
        if (i > 0) /* one progress bar */
            jobs[i].go.param.progress = NULL;
    }
    /* the first candidate in this thread, the others beside it (in turn if
     * a thread cannot be had) */
    for (int i = 1; i < nb; i++)
        started[i] = pthread_create(&th[i], NULL, run, &jobs[i]) == 0;
    run(&jobs[0]);
    for (int i = 1; i < nb; i++) {
        if (started[i])
            pthread_join(th[i], NULL);
        else
            run(&jobs[i]);
    }
    out->count = nb;
    out->kept = -1;
    for (int i = 0; i < nb; i++)
        if (out->cand[i].ok && (out->kept < 0 || out->cand[i].psnr > out->cand[out->kept].psnr))
            out->kept = i;
    for (int i = 0; i < nb; i++)
        if (i != out->kept) {
            free(jobs[i].xyz);
            free(jobs[i].sphere);
            free(jobs[i].stream);
        }
    if (out->kept < 0) {
        snprintf(err, errlen, "%s", out->cand[0].err);
        return -1;
    }
    job *k = &jobs[out->kept];
    out->xyz = k->xyz;
    out->sphere = k->sphere;
    out->stream = k->stream;
    out->len = k->len;
    return 0;
}

void sgi_mesh_stream_free(sgi_mesh_stream *s)
{
    free(s->xyz);
    free(s->sphere);
    free(s->stream);
    memset(s, 0, sizeof *s);
}
