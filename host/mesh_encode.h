/*
 * mesh_encode.h - a closed genus-0 mesh to its stream, the parametrization
 * chosen by the coded result.
 *
 * How strongly the parametrization resists squeezing part of the shape
 * (its barrier weight, sphere_stretch.h) and what it measures the map's
 * stretch by (the points, weighted by a sampling density from the
 * curvature, or the points and their normals: density.h) decide how the
 * geometry image samples long extremities and creases, and which settings
 * code best depends on the mesh: the normals alone with a strong barrier
 * suit shapes with limbs and necks, and the density and the normals with
 * the weak barrier CAD shapes.  Where the sphere's rotation puts the
 * image's seams and cone points matters too: the best few rotations
 * (orient.h) sample the surface equally evenly and still code a shape
 * differently.  So the mesh is parametrized with
 * each settings of a short list, in parallel, each parametrization is
 * sampled under its best few rotations, each geometry image is coded to the
 * budget, each stream is decoded and measured against the mesh as
 * sgi-metric measures it (symmetric RMS surface distance, area-uniform
 * samples), and the closest is kept.
 *
 * Each candidate is then coded again from its own decode, reprojected onto
 * the mesh (reproject.h): the same bytes code the shape closer
 * (BENCHMARKS.md, "Reprojection").
 */
#ifndef SGI_MESH_ENCODE_H
#define SGI_MESH_ENCODE_H

#include <stddef.h>
#include <stdint.h>

#include "gim.h"
#include "mesh_to_gim.h"
#include "reproject.h"
#include "sgi_encoder.h"
#include "sgi_mesh.h"

#define SGI_MAX_PARAMS 4 /* parametrizations tried */
#define SGI_MAX_CANDIDATES (SGI_MAX_PARAMS * SGI_ORIENT_MAX)

/* the parametrization tried beside the default one (sgi_param_defaults)
 * when none is given: a barrier strong enough to keep limbs and necks from
 * being squeezed, and the normals alone, without the density (which the
 * shapes with limbs code worse with), lighter than the default's (the
 * value measured best on them) */
#define SGI_STRONG_BARRIER 2e-4
#define SGI_STRONG_NORMALS 0.08
/* For a shape the sphere fits badly, most of all one with long limbs (the
 * best stretch efficiency of the parametrizations' 129 x 129 images, as
 * turned, under SGI_LIMBED_EFFICIENCY), one more parametrization is tried after them: a
 * barrier five times the strong one's, so that the limbs keep more of the
 * sphere, and the normals weighed three times as much, so that samples
 * crowd across the limbs' turns.  Not under SGI_LIMB_MIN_BYTES, where the
 * defaults' grown normals measured closer on every limbed mesh tried
 * (BENCHMARKS.md, "Shapes with long limbs"). */
#define SGI_LIMBED_EFFICIENCY 0.45
#define SGI_LIMB_MIN_BYTES 3000
#define SGI_LIMB_BARRIER 1e-3
#define SGI_LIMB_NORMALS 0.25
#define SGI_ROTATIONS 1 /* rotations coded per parametrization, by default: more
                        * gain too little for their encode time */

/* The remeshings of one mesh kept between its codings: sgi_encode_parts
 * codes every part twice (its share by area, then at equal slope), and
 * each coding parametrized and remeshed the part again, for the same
 * images whenever its options were the same.  Slot i holds what job i's
 * sgi_mesh_to_remesher made, the remesher as sgi_remesher_init left it
 * and its sphere; a job whose mesh, grid and options match its slot
 * starts from them, so its images and streams are the same bits. */
typedef struct {
    double *sphere;            /* r's sphere positions, owned; NULL: an empty slot */
    const sgi_trimesh *pm;     /* the mesh remeshed */
    int size, rotations;
    sgi_octa_options octa;
    sgi_param_options param;   /* progress unset */
    sgi_remesher r;            /* its locator's sphere: `sphere` */
    sgi_gim_stats front;
} sgi_remesh_slot;

typedef struct {
    sgi_remesh_slot slot[SGI_MAX_PARAMS + 1]; /* the parallel jobs', then the limb job's */
} sgi_remesh_cache;

void sgi_remesh_cache_free(sgi_remesh_cache *c);

/* What a file holds beside a candidate's stream, at a cost of its budget
 * (a part's hole mask, parts_encode.h): asked of each candidate's image,
 * as remeshed (xyz, and face: the mesh face each sample lies in), before
 * it is coded, from the candidate's thread; its stream is coded to the
 * budget less what it answers (-1: failure).  It also sets hole[n * n],
 * the samples whose triangles a decoder drops, and the candidates are
 * measured on those left against `own` (NULL: the whole mesh), the faces
 * that count. */
typedef struct {
    long (*bytes)(void *ctx, const float *xyz, const int *face, int n, uint8_t *hole);
    void *ctx;
    const sgi_trimesh *own;
    sgi_remesh_cache *cache; /* the mesh's remeshings from a coding before, or NULL */
} sgi_side_data;

typedef struct {
    sgi_param_options param; /* the parametrization's settings (progress unset) */
    long side_bytes;       /* the bytes beside its stream (sgi_side_data) */
    int rotation;          /* rank among its parametrization's rotations, 0 best */
    sgi_reprojection rp;   /* its stream against the mesh, pass after pass (the
                            * image as remeshed the first) */
    int ok;                /* parametrized, remeshed and coded */
    char err[256];         /* why not */
    sgi_gim_stats gim;
    sgi_encode_stats code;
} sgi_candidate;

typedef struct {
    int *face;             /* with a side hook: the mesh face of each of its samples */
    float *xyz;            /* the kept candidate's geometry image, go->size^2 xyz, as
                            * remeshed (before any reprojection pass) */
    double *sphere;        /* its spherical map, xyz per vertex of the mesh parametrized
                            * (simple when it has faces, else the mesh), unrotated */
    sgi_trimesh simple;    /* the mesh simplified for the parametrization
                            * (sgi_gim_options.param_faces), or empty */
    double seconds_simple; /* the simplification's time */
    uint8_t *stream;       /* its stream */
    size_t len;
    int kept, count;       /* index into cand[], candidates tried */
    double fit;            /* the best image stretch efficiency of the first np */
    int limbed;            /* the limb parametrization was tried (the last candidates) */
    sgi_candidate cand[SGI_MAX_CANDIDATES];
} sgi_mesh_stream;

/* Under a budget of SGI_NORMALS_FULL_BYTES the default normals' scales
 * grow as (SGI_NORMALS_FULL_BYTES / bytes)^SGI_NORMALS_POWER, to 2.83
 * times at SGI_NORMALS_LOW_BYTES and under:
 * that little of a stream codes the image's 33 and 65 levels, whose error
 * where the surface turns falls as the samples crowd across the turn
 * (BENCHMARKS.md, "The normals at low budgets"). */
#define SGI_NORMALS_FULL_BYTES 3000
#define SGI_NORMALS_LOW_BYTES 1500
#define SGI_NORMALS_POWER 1.5

/* normals scale s as the parametrization takes it for a file of `bytes`:
 * s itself from SGI_NORMALS_FULL_BYTES up, else grown, to three decimals */
double sgi_normals_for_budget(double s, size_t bytes);

/* The two parametrizations sgi_encode_mesh tries by default for a file of
 * `bytes`: base's settings, and base's with SGI_STRONG_BARRIER,
 * SGI_STRONG_NORMALS and no density, the normals of both scaled by
 * sgi_normals_for_budget.  Returns the count, 2. */
int sgi_default_params(const sgi_param_options *base, size_t bytes, sgi_param_options *out);

/* The parametrization tried for a shape the sphere fits badly: base's
 * with SGI_LIMB_BARRIER, SGI_LIMB_NORMALS scaled by sgi_normals_for_budget
 * and no density. */
sgi_param_options sgi_limb_params(const sgi_param_options *base, size_t bytes);

/* Encode m with go's image options and cp's coding options, parametrized
 * with each of the np (1..SGI_MAX_PARAMS) settings in params (go->param
 * unused but for its progress callback, which sees the first
 * parametrization only), each sampled under its `rotations`
 * (1..SGI_ORIENT_MAX) best rotations and coded again from its reprojected
 * decode up to `passes` (0..SGI_MAX_PASSES) times; with one candidate in
 * all and no passes nothing is measured.  When `limb` is not NULL and
 * the sphere fits none of them well (image stretch efficiency under
 * SGI_LIMBED_EFFICIENCY), *limb is tried after them (np < SGI_MAX_PARAMS).
 * side (or NULL) says what each candidate's file holds beside its stream.
 * Returns 0 (a failed candidate is reported in its cand[] entry and passed
 * over), or -1 with err when every candidate failed. */
int sgi_encode_mesh(const sgi_trimesh *m, const sgi_gim_options *go, const sgi_encode_params *cp,
                    const sgi_param_options *params, int np, const sgi_param_options *limb,
                    int rotations, int passes, const sgi_side_data *side, sgi_mesh_stream *out,
                    char *err, size_t errlen);
void sgi_mesh_stream_free(sgi_mesh_stream *s);

#endif
