/* reproject.c - a shape coded again from its own decode, moved onto the surface. */
#include "reproject.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "grid_twins.h"
#include "sgi_decoder.h"
#include "surface_distance.h"
#include "timer.h"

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

/* the symmetric surface distance from surface m to a decoded image, as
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

/* The same surface, sampled where the coded image put its samples: what
 * the coder dropped (the samples' tangential drift over the coarse levels
 * it kept) is no longer detail to code, and the error the coding left is
 * asked back a little more than in full, as the next coding will again
 * fall short of it. */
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

int sgi_reproject_passes(const sgi_trimesh *m, int n, const sgi_encode_params *cp, int passes,
                         sgi_reprojection *c, sgi_encode_stats *code, uint8_t **stream, size_t *len,
                         char *err, size_t errlen)
{
    int rc = -1;
    double t0 = sgi_seconds();
    gim g = {0, NULL};
    float *img = malloc(sizeof(float) * 3 * (size_t)n * (size_t)n);
    c->passes = c->passes_kept = 0;
    if (!img || decode_image(*stream, *len, n, &g) < 0 || (c->pass_psnr[0] = measure(m, &g)) < 0) {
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
    for (int k = 1; k <= passes; k++) {
        uint8_t *s = NULL;
        size_t l = 0;
        sgi_encode_stats st;
        double psnr = -1;
        if (sgi_reproject(m, &g, img) < 0 ||
            sgi_encode_image(img, n, &pass, &s, &l, &st, err, errlen) < 0)
            goto done;
        gim_free(&g);
        if (decode_image(s, l, n, &g) < 0 || (psnr = measure(m, &g)) < 0) {
            free(s);
            snprintf(err, errlen, "out of memory measuring the decoded stream");
            goto done;
        }
        c->pass_psnr[k] = psnr;
        c->passes = k;
        if (!(psnr > sgi_reprojection_psnr(c))) { /* no better: the best so far stays */
            free(s);
            break;
        }
        free(*stream);
        *stream = s, *len = l;
        *code = st, c->passes_kept = k;
    }
    rc = 0;
done:
    c->seconds = sgi_seconds() - t0;
    gim_free(&g);
    free(img);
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
        rc = sgi_reproject_passes(&m, n, cp, passes, c, code, stream, len, err, errlen);
    if (rc < 0) {
        free(*stream);
        *stream = NULL, *len = 0;
    }
    sgi_trimesh_free(&m);
    return rc;
}
