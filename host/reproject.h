/*
 * reproject.h - a shape coded again from its own decode.
 *
 * A geometry image codes two things: where the surface is, and where on it
 * each sample sits.  The second is arbitrary, yet at a few kilobytes the
 * coder spends part of its bytes on it.  So a stream is decoded, every
 * decoded sample moved onto the surface (its nearest point, and a little
 * past it), and that image, the same surface sampled where the decoder
 * already puts its samples, is coded again: the tangential drift over the
 * levels the coder kept is no longer detail, and what is left lies along
 * the normals (as in normal meshes, Guskov et al. 2000).  Passes repeat
 * while the stream, measured against the surface as sgi-metric measures
 * it, comes closer.  The surface is the mesh when there is one
 * (mesh_encode.h), else the image's own triangles.
 */
#ifndef SGI_REPROJECT_H
#define SGI_REPROJECT_H

#include <stddef.h>
#include <stdint.h>

#include "gim.h"
#include "sgi_encoder.h"
#include "sgi_mesh.h"

#define SGI_PASSES 3     /* reprojection passes, by default from a mesh */
#define SGI_MAX_PASSES 4
/* A pass codes each decoded sample's nearest point of the surface moved on
 * by this share of the way from the sample to it: the coding falls short
 * of the detail it is given, so a pass asks a quarter more; half or the
 * whole way more measured worse (BENCHMARKS.md, "Reprojection") */
#define SGI_REPROJECT_OVERSHOOT 0.25
#define SGI_CHOICE_SAMPLES 100000 /* per direction: enough that seeds agree on the choice */
/* An n x n image's choices take 6.25 (n-1)^2 samples each way when that
 * is fewer (a small part's 65 x 65 image: 25,600; from 129 x 129 up, all
 * of them): its decode has 2 (n-1)^2 triangles, and 100,000 points on a
 * part of a dozen faces took a part of boeing most of its encode time. */
static inline long sgi_choice_samples(int n)
{
    long few = (long)(n - 1) * (n - 1) * 25 / 4;
    return few < SGI_CHOICE_SAMPLES ? few : SGI_CHOICE_SAMPLES;
}
/* the choice's own samples, apart from sgi-metric's default seed (1), so a
 * benchmark measuring the kept stream does not reuse the points that chose it */
#define SGI_CHOICE_SEED 1000

/* A second start: its first pass projects the decode of the stream's first
 * half, the passes after it the whole stream's decode.  That first pass
 * moves the samples where a coarser decode puts them; it often measures
 * worse by itself, and the next pass then often gains much more than a
 * second pass from the whole decode does.  Both starts are coded and the
 * closer kept; the half start only when the half holds the stream's header
 * and its coarsest level whole (a smaller cut decodes to about a point). */
#define SGI_REPROJECT_HALF 0.5
/* A stream large enough that an eighth, a quarter and a half of it are
 * streams a viewer shows (at least SGI_CUT_MIN_BYTES, two of them or
 * more) gets a third start that serves those cuts too: its first passes
 * project the cuts in turn, coarse to fine, and only along the surface.
 * Each moves the samples where a viewer's decode of that cut puts them,
 * at most SGI_CUT_STEP sample spacings (the grid's own), without
 * overshoot, so the coarse levels a cut keeps follow that cut's own
 * drift, where the other starts' passes make them serve the whole stream
 * alone.  It is kept when it measures within SGI_CUT_TOLERANCE dB of the
 * closest start (BENCHMARKS.md, "Prefixes of a stream from a mesh"). */
#define SGI_CUTS 3
#define SGI_CUT_MIN_BYTES 1200
#define SGI_CUT_STEP 0.5
#define SGI_CUT_TOLERANCE 0.1
enum { SGI_START_WHOLE, SGI_START_HALF, SGI_START_CUTS, SGI_STARTS };
/* the passes a start may code: the cuts start's cuts take the place of one */
#define SGI_MAX_START_PASSES (SGI_MAX_PASSES + SGI_CUTS - 1)
/* passes coded from each start (the cuts start's cuts after its first on
 * top); the closer start then goes on alone (a third pass from both of the
 * first two rarely changed which was closer) */
#define SGI_RACE_PASSES 2

typedef struct {
    int passes[SGI_STARTS]; /* passes coded from each start */
    int start_kept;        /* SGI_START_WHOLE, SGI_START_HALF or SGI_START_CUTS */
    int passes_kept;       /* the pass of that start whose stream was kept (0: the image as given) */
    double pass_psnr[SGI_STARTS][SGI_MAX_START_PASSES + 1]; /* each pass's stream against the
                                                         surface; [s][0]: the image as given */
    double seconds;        /* measuring and the passes */
    int dropped;           /* 1: the target's go_on wanted no pass (the image as given kept) */
} sgi_reprojection;

/* the kept stream against the surface (dB); 0 if not measured */
static inline double sgi_reprojection_psnr(const sgi_reprojection *r)
{
    return r->pass_psnr[r->start_kept][r->passes_kept];
}

/* What the passes work against: they move the decoded samples onto
 * `surface`, and measure a decode against `own` (NULL: the surface itself)
 * with the triangles that touch a `hole` sample (n x n flags, NULL: none)
 * dropped, as a decoder drops them: a part whose holes were closed for its
 * parametrization is measured on its own faces, not on the patches. */
typedef struct sgi_surface sgi_surface;
typedef struct {
    const sgi_trimesh *surface, *own;
    const uint8_t *hole;
    /* the two made ready for queries (surface_distance.h), or NULL: made
     * for each query (sgi_reproject_passes makes them once for its passes) */
    const sgi_surface *surface_ready, *own_ready;
    int cuts; /* 1: a third start serves the stream's cuts (above), 0: none */
    /* asked once the image as given is measured (psnr), or NULL: the
     * threads the passes may use from then on (sgi_reproject_passes'
     * `threads`), or 0 to code none (r->dropped) */
    int (*go_on)(void *ctx, double psnr);
    void *go_on_ctx;
} sgi_target;

/* Each sample of decoded image g (as world coordinates) moved to its
 * nearest point of t's surface and on past it by SGI_REPROJECT_OVERSHOOT
 * of the way from the sample, into xyz (g->n^2 xyz; boundary twins equal):
 * the image a pass codes.  A sample in a hole stays where g has it: what
 * a decoder drops is no detail to spend bytes on.  0, or -1 when out of
 * memory. */
int sgi_reproject(const sgi_target *t, const gim *g, float *xyz);

/* Decoded image g (no NaN) with t's holes dropped, against t's own
 * surface: the symmetric surface distance as PSNR, sgi_choice_samples(g->n)
 * each way; -1 when out of memory. */
double sgi_target_psnr(const sgi_target *t, const gim *g);

/* The n x n image's stream *stream (coded with cp; *code its coding)
 * measured against target t, then coded again from its decode
 * reprojected onto t's surface, pass after pass (up to SGI_RACE_PASSES
 * from each start, then up to `passes` from the closer one; none with 0),
 * the closest kept in *stream, *len and *code; r reports the passes.  The
 * caller's image is left as it is: a reprojected image suits only the
 * budget whose decode made it, and samples the mesh worse than the
 * remesh.  With `threads` 2 the two starts' first passes run side by side (the same streams, for a core that would
 * otherwise idle, and the memory of a second start's decodes).  0, or -1
 * with err (the kept stream stays). */
int sgi_reproject_passes(const sgi_target *t, int n, const sgi_encode_params *cp, int passes,
                         int threads, sgi_reprojection *r, sgi_encode_stats *code, uint8_t **stream, size_t *len,
                         char *err, size_t errlen);

/* A geometry image's stream: the n x n image (xyz triples, boundary twins
 * equal) coded with cp, then, up to `passes` (0..SGI_MAX_PASSES) times,
 * coded again from its decode reprojected onto the image's own surface
 * (its triangles, as the decoder forms them), the stream measured closest
 * to that surface kept, its cuts served too with `cuts` 1 (sgi_target).
 * The stream then codes the image's shape, not
 * where on it each sample lies.  Returns 0 with *stream (malloc'd), *len,
 * *code and r, or -1 with err. */
int sgi_encode_image_reprojected(const float *xyz, int n, int passes, int cuts,
                                 const sgi_encode_params *cp, uint8_t **stream, size_t *len, sgi_reprojection *r,
                                 sgi_encode_stats *code, char *err, size_t errlen);

#endif
