/* sgi-encode - compresses a mesh (its parts genus 0, closed or with
 * holes), or a geometry image, into an .sgi stream. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <sys/resource.h>

#include "cli.h"
#include "gim.h"
#include "gim_stretch.h"
#include "mesh_encode.h"
#include "parts_encode.h"
#include "progress.h"
#include "sgi_encoder.h"
#include "timer.h"

static void usage(FILE *f)
{
    fprintf(f,
            "usage: sgi-encode IN -o OUT.sgi [--bytes N] [options]\n"
            "Compresses a mesh (OFF, OBJ, PLY, STL) whose parts are each genus 0, closed or\n"
            "with holes, or a spherical geometry image (PFM, 2^k+1 square), with 9/7\n"
            "wavelets on the flat octahedron or lifted Butterfly spherical wavelets on the\n"
            "regular one.  A shape of several parts or with holes is a file of parts, one\n"
            "geometry image each, the budget shared by area, then at equal\n"
            "rate-distortion slope when that measures closer, each hole closed for the\n"
            "parametrization and kept in a mask (the options apply to every part; --size\n"
            "is the largest grid a part gets, a small part gets less).\n"
            "  -o FILE             output stream (never one of the inputs)\n"
            "  --size N            geometry image samples per side, 2^k+1 from 65 to 1025\n"
            "                      (default 513; meshes only)\n"
            "  --wavelet W         cdf97 (default: 9/7 image wavelets), butterfly (lifted\n"
            "                      Butterfly spherical wavelets) or auto (code with both,\n"
            "                      keep the stream of least estimated error)\n"
            "  --domain D          flat or octa: the octahedron the sphere is unfolded from\n"
            "                      (octa: regular octahedron, triangle filter); default\n"
            "                      flat, octa with --wavelet butterfly\n"
            "  --octa-map M        optimized (default: stretch-minimising) or fixed (the\n"
            "                      normalised octahedron point)\n"
            "  --orient on|off     turn the sphere under the grid to where the image samples\n"
            "                      the surface most evenly (default on)\n"
            "  --barrier W         parametrize once, with this weight of the barrier against\n"
            "                      extreme compression (0: stretch alone); default: twice\n"
            "                      in parallel, --barrier 5e-6 --density 0.667 --normals\n"
            "                      0.1 and --barrier 2e-4 --density 0 --normals 0.08;\n"
            "                      code both, keep the stream whose decoded surface is\n"
            "                      closest to the mesh; when the sphere fits the shape\n"
            "                      badly (long limbs: 129x129 image stretch efficiency\n"
            "                      under 0.45) and from 3000 bytes up, a third after them,\n"
            "                      --barrier 1e-3 --density 0 --normals 0.25\n"
            "  --density E         sample the surface more densely where it curves: each\n"
            "                      vertex asks for (curvature / median curvature)^E times\n"
            "                      the even density, 1 to 8 times (0: even by area)\n"
            "  --normals S         stretch measured on the surface's points and normals,\n"
            "                      the normals S times the radius of a sphere of the\n"
            "                      mesh's area long: samples closer across the ways the\n"
            "                      surface turns (0 to 1; 0: the points alone); --density\n"
            "                      and --normals apply to every parametrization tried;\n"
            "                      without --normals, the defaults' grow under 3000 bytes,\n"
            "                      to 2.83 times at 1500 and under\n"
            "  --rotations K       code each parametrization under the K (1 to 3, default 1)\n"
            "                      best turns of its sphere and keep the closest stream;\n"
            "                      each turn past the first costs about 1 s at 513x513\n"
            "  --reproject P       code each stream again from its own decode, every sample\n"
            "                      moved onto the mesh and a quarter of the way past it\n"
            "                      (the coder falls short of what it is given); up to P\n"
            "                      passes while the stream measured against the mesh\n"
            "                      improves: two from the stream's decode and two\n"
            "                      starting from the decode of its first half, then the\n"
            "                      closer start alone (0 to 4; default 3 from a mesh, 0\n"
            "                      from an image, whose own surface it is then projected\n"
            "                      onto: the stream keeps its shape, not its samples'\n"
            "                      places)\n"
            "  --cuts on|off       the passes also serve the stream's cuts, what a viewer\n"
            "                      shows as it arrives: from 4800 bytes a third start's\n"
            "                      first passes project its 1/8, 1/4 and 1/2 prefixes\n"
            "                      (those of 1200 bytes or more) in turn, along the\n"
            "                      surface, its stream kept within 0.1 dB of the closest\n"
            "                      (default on; off: the file's own size alone)\n"
            "  --drop-margin D     of the parametrizations coded in parallel, one whose\n"
            "                      first coding measures more than D dB under the closest\n"
            "                      codes no reprojection pass, and the closest takes both\n"
            "                      cores (default 2; a large D: every one goes on)\n"
            "  --param-faces F     parametrize and remesh a mesh of more than F faces\n"
            "                      simplified to F (quadric edge collapses), then move the\n"
            "                      samples onto the whole mesh in the reprojection passes\n"
            "                      and measure against it (0: never; default %ld)\n"
            "  --write-gim F.pfm   also write the geometry image (from a mesh: as remeshed,\n"
            "                      before any reprojection pass)\n"
            "  --write-sphere F    also write the spherical parametrization (.off .obj .ply)\n"
            "  --write-png F.png   also write the geometry image shaded, as a picture\n"
            "  --bytes N           file size budget in bytes (default 12000); the file is at\n"
            "                      most N bytes, within 1%% of N unless the shape needs less\n"
            "  --levels L          wavelet levels (default: down to 5x5, 7 for 513x513)\n"
            "  --normal-weight W   weight of the normal over the tangential components (default 3)\n"
            "  --search on|off     also code with 2/3 and 4/3 of that weight and with the\n"
            "                      decoder's own frames (closed loop), keep the stream whose\n"
            "                      estimated surface error is least (default on: about 1 s)\n"
            "  --rd-threshold on|off\n"
            "                      code as zero the coefficients that would be significant\n"
            "                      alone in their quadtree nodes at a level's last bit plane,\n"
            "                      where their bits remove more error elsewhere (default on)\n"
            "  --layers Q          quality layers, 1 to 32 (default: at 800 bytes and each\n"
            "                      1.25 times the one before): any prefix of the file decodes\n"
            "                      to about the best file of its size\n"
            "  -v                  per-stage time, memory and packet sizes on stderr\n"
            "exit status: 0 ok, 1 failure, 2 usage error\n", (long)SGI_PARAM_FACES);
}

static long peak_rss_mb(void)
{
    struct rusage ru;
    getrusage(RUSAGE_SELF, &ru);
    return ru.ru_maxrss / 1024;
}

typedef struct {
    const char *in, *out, *write_gim, *write_sphere, *write_png;
    int verbose;
    int domain_set; /* --domain given */
    sgi_encode_params code;
    sgi_gim_options gim;
    sgi_param_options params[SGI_MAX_PARAMS]; /* the parametrizations to try */
    int nparams;
    sgi_param_options limb;  /* tried too when the sphere fits badly */
    int use_limb;
    int rotations;                     /* of the sphere, coded per parametrization */
    int passes;                        /* reprojection passes */
} options;

/* the long stages, on stderr: the parametrization's vertices as they reach
 * the sphere, then the start of the remeshing */
typedef struct {
    progress bar;
    const sgi_gim_options *gim;
    int started;
} stage_progress;

static void on_progress(void *ctx, const char *stage, long done, long total)
{
    stage_progress *sp = ctx;
    if (!strcmp(stage, "parametrization")) {
        if (!sp->started) {
            progress_start(&sp->bar, "sgi-encode: parametrization", "vertices", 0);
            sp->started = 1;
        }
        progress_show(&sp->bar, (uint64_t)done, (uint64_t)total);
    } else { /* the parametrization is over: the next part's starts its own bar */
        sp->started = 0;
        fprintf(stderr, "sgi-encode: %s onto %ldx%ld (%s octahedron)\n", stage, total, total,
                sp->gim->octa.domain == SGI_DOMAIN_FLAT ? "flat" : "regular");
    }
}

/* the reprojection's starts, as -v names them */
static const char *const start_names[SGI_STARTS] = {"whole", "half", "cuts"};
static const char *const start_decodes[SGI_STARTS] = {"whole stream's", "half stream's", "cuts'"};

/* what -v says about the front end of the candidate kept */
static void print_front_end(const sgi_mesh_stream *ms, const sgi_gim_options *go, double read_s)
{
    const sgi_gim_stats *st = &ms->cand[ms->kept].gim;
    fprintf(stderr, "sgi-encode: read %.2f s, simplify %.2f s, parametrize %.2f s (sphere "
                    "stretch efficiency %.3f), remesh %.2f s (grid-to-sphere efficiency %.3f",
            read_s, st->param.seconds_simplify, st->param.seconds_embed,
            st->param.stretch_efficiency, st->seconds_remesh, st->remesh.octa_efficiency);
    if (go->octa.orient)
        fprintf(stderr, "; turning the sphere took the 129x129 image from %.3f to %.3f in %.2f s",
                st->remesh.orient_before, st->remesh.orient_after, st->remesh.seconds_orient);
    fprintf(stderr, "); peak memory %ld MB\n", peak_rss_mb());
    const sgi_candidate *k = &ms->cand[ms->kept];
    if (!k->rp.passes[SGI_START_WHOLE])
        return;
    fprintf(stderr, "sgi-encode: measured and reprojected in %.2f s (%d + %d", k->rp.seconds,
            k->rp.passes[SGI_START_WHOLE], k->rp.passes[SGI_START_HALF]);
    if (k->rp.passes[SGI_START_CUTS])
        fprintf(stderr, " + %d", k->rp.passes[SGI_START_CUTS]);
    fprintf(stderr, " passes coded, ");
    if (k->rp.passes_kept)
        fprintf(stderr, "pass %d from the %s decode kept)\n", k->rp.passes_kept,
                start_decodes[k->rp.start_kept]);
    else
        fprintf(stderr, "the image as remeshed kept)\n");
}

/* a parametrization's settings as the options that ask for it */
static void print_param(const sgi_param_options *p)
{
    fprintf(stderr, "--barrier %g --density %g --normals %g", p->barrier, p->density, p->normals);
}

/* each start's passes (" a -> b -> c, from the half -> d -> e, from the
 * cuts -> f -> g -> h (pass 2 from the half kept)") */
static void print_passes(const sgi_reprojection *r)
{
    for (int s = 0; s < SGI_STARTS; s++) {
        if (s && r->passes[s])
            fprintf(stderr, ", from the %s", start_names[s]);
        for (int k = s ? 1 : 0; k <= r->passes[s]; k++)
            fprintf(stderr, "%s%.2f", k ? " -> " : " ", r->pass_psnr[s][k]);
    }
    if (r->dropped)
        fprintf(stderr, " (no pass: too far under the closest first coding)");
    if (r->passes[SGI_START_WHOLE])
        fprintf(stderr, " (pass %d%s%s kept)", r->passes_kept,
                r->start_kept ? " from the " : "", r->start_kept ? start_names[r->start_kept] : "");
}

/* the candidates tried, and which was kept (stderr, always: it is the
 * encoder's main decision): each parametrization's PSNR under each rotation */
static void print_candidates(const sgi_mesh_stream *ms)
{
    if (ms->count < 2 && !ms->cand[0].rp.passes[SGI_START_WHOLE])
        return;
    fprintf(stderr, "sgi-encode:");
    for (int i = 0; i < ms->count; i++) {
        const sgi_candidate *c = &ms->cand[i];
        if (c->rotation == 0) {
            fprintf(stderr, "%s ", i ? " dB;" : "");
            print_param(&c->param);
            fprintf(stderr, ":");
        }
        if (c->ok) {
            fprintf(stderr, "%s", c->rotation ? " /" : "");
            print_passes(&c->rp);
        }
        else
            fprintf(stderr, "%s failed (%s)", c->rotation ? " /" : "", c->err);
    }
    const sgi_candidate *k = &ms->cand[ms->kept];
    fprintf(stderr, " dB (by rotation, then by reprojection pass, measured against the mesh); kept ");
    print_param(&k->param);
    fprintf(stderr, ", rotation %d\n", k->rotation + 1);
}

/* the spherical parametrization as sampled: turned the way the remesher
 * turned it */
static int write_sphere(const char *path, const sgi_trimesh *m, const sgi_mesh_stream *ms,
                        char *err, size_t errlen)
{
    if (ms->simple.nf > 0)
        m = &ms->simple; /* the mesh the sphere maps */
    gim_mesh sm = {m->nv, m->nf, malloc(sizeof(float) * 3 * (size_t)m->nv), m->f};
    const double *R = ms->cand[ms->kept].gim.remesh.rotation;
    for (int i = 0; sm.v && i < m->nv; i++) {
        const double *p = ms->sphere + 3 * i;
        for (int k = 0; k < 3; k++)
            sm.v[3 * i + k] = (float)(R[3 * k] * p[0] + R[3 * k + 1] * p[1] + R[3 * k + 2] * p[2]);
    }
    int rc = sm.v ? gim_mesh_write(path, &sm, err, errlen) : -1;
    if (!sm.v)
        snprintf(err, errlen, "out of memory");
    free(sm.v);
    return rc;
}

/* A closed shape of one part: its geometry image and stream (the
 * parametrization chosen by the coded result, mesh_encode.h), writing the
 * spherical parametrization on request */
static int from_closed(const options *o, const sgi_trimesh *m, double read_s, gim *g, uint8_t **s,
                       size_t *len, sgi_encode_stats *cst, char *err, size_t errlen)
{
    char first[64] = "";
    if (o->gim.param_faces > 0 && m->nf > o->gim.param_faces)
        snprintf(first, sizeof first, " to %ld faces, then", o->gim.param_faces);
    fprintf(stderr, "sgi-encode: %s: %d vertices, %d faces; simplifying%s to a tetrahedron%s\n",
            o->in, m->nv, m->nf, first, o->nparams > 1 ? " (two parametrizations in parallel)" : "");
    sgi_gim_options go = o->gim;
    stage_progress sp = {.gim = &o->gim};
    go.param.progress = on_progress;
    go.param.progress_ctx = &sp;
    sgi_mesh_stream ms;
    int rc = sgi_encode_mesh(m, &go, &o->code, o->params, o->nparams, o->use_limb ? &o->limb : NULL,
                             o->rotations, o->passes, NULL, &ms, err, errlen);
    if (ms.simple.nf > 0)
        fprintf(stderr, "sgi-encode: parametrized and remeshed simplified to %d faces (%.2f s), "
                "measured against all %d\n", ms.simple.nf, ms.seconds_simple, m->nf);
    if (rc == 0 && ms.limbed) {
        fprintf(stderr,
                "sgi-encode: the sphere fits this shape badly (stretch efficiency %.3f, under "
                "%g: long limbs?): a third parametrization tried, ",
                ms.fit, SGI_LIMBED_EFFICIENCY);
        print_param(&o->limb);
        fprintf(stderr, "\n");
    }
    if (rc == 0) {
        if (o->verbose)
            print_front_end(&ms, &go, read_s);
        print_candidates(&ms);
        if (o->write_sphere)
            rc = write_sphere(o->write_sphere, m, &ms, err, errlen);
    }
    if (rc == 0) {
        g->n = go.size;
        g->xyz = ms.xyz;
        *s = ms.stream;
        *len = ms.len;
        *cst = ms.cand[ms.kept].code;
        ms.xyz = NULL;
        ms.stream = NULL;
    }
    sgi_mesh_stream_free(&ms);
    return rc;
}

/* A shape of several parts or with holes: a file of version 4 parts
 * (parts_encode.h), each part's figures on stderr */
static int from_parts(const options *o, const sgi_mesh_part *parts, int np, uint8_t **s,
                      size_t *len, char *err, size_t errlen)
{
    if (o->write_gim || o->write_png || o->write_sphere) {
        snprintf(err, errlen, "%s: --write-gim, --write-png and --write-sphere take a closed "
                 "shape of one part", o->in);
        return -1;
    }
    int holes = 0;
    for (int i = 0; i < np; i++)
        holes += parts[i].holes;
    fprintf(stderr, "sgi-encode: %s: %d part%s, %d hole%s (closed for the parametrization, "
            "kept in a mask)\n", o->in, np, np == 1 ? "" : "s", holes, holes == 1 ? "" : "s");
    /* each part's parametrization shows its progress, as a closed shape's does */
    sgi_gim_options go = o->gim;
    stage_progress sp = {.gim = &o->gim};
    go.param.progress = on_progress;
    go.param.progress_ctx = &sp;
    sgi_mesh_settings ms = {go, o->code, o->params, o->nparams,
                            o->use_limb ? &o->limb : NULL, o->rotations, o->passes};
    sgi_part_report *rep = calloc((size_t)np, sizeof *rep);
    if (!rep) {
        snprintf(err, errlen, "out of memory");
        return -1;
    }
    int rc = sgi_encode_parts(parts, np, &ms, s, len, rep, err, errlen);
    for (int i = 0; rc == 0 && i < np; i++) {
        const sgi_part_report *r = &rep[i];
        fprintf(stderr, "sgi-encode: part %d: %zu bytes of %zu", i + 1, r->bytes, r->share);
        if (r->holes)
            fprintf(stderr, ", its mask %zu bytes (%dx%d), %d boundary loop%s", r->mask_bytes,
                    r->mask_grid, r->mask_grid, r->loops, r->loops == 1 ? "" : "s");
        fprintf(stderr, "; %.2f dB against its own faces%s\n", r->psnr,
                r->holes ? ", its holes dropped" : "");
        if (r->holes && r->loops != r->holes)
            fprintf(stderr, "sgi-encode: part %d: note: its decode has %d boundary loops where "
                    "the mesh has %d (%s)\n", i + 1, r->loops, r->holes,
                    r->loops < r->holes ? "holes closer than a sample merge"
                                        : "the mask opens one apart from the holes");
    }
    free(rep);
    return rc;
}

/* mesh -> stream: a closed shape of one part as version 3, with its
 * geometry image in *g; anything else as version 4 parts (g->xyz NULL) */
static int from_mesh(const options *o, gim *g, uint8_t **s, size_t *len, sgi_encode_stats *cst,
                     char *err, size_t errlen)
{
    sgi_trimesh m;
    int dropped = 0;
    double t0 = sgi_seconds();
    if (sgi_mesh_load_open(o->in, &m, &dropped, err, errlen) < 0)
        return -1;
    if (dropped)
        fprintf(stderr, "sgi-encode: %s: note: %d vertices used by no face were dropped\n", o->in,
                dropped);
    sgi_mesh_part *parts = NULL;
    char why[900];
    int np = sgi_mesh_parts(&m, &parts, why, sizeof why), rc;
    if (np < 0) {
        snprintf(err, errlen, "%s: %s", o->in, why);
        rc = -1;
    } else if (np == 1 && !parts[0].holes) {
        sgi_mesh_parts_free(parts, np); /* the part is the mesh: no copy held through the encode */
        parts = NULL, np = 0;
        rc = from_closed(o, &m, sgi_seconds() - t0, g, s, len, cst, err, errlen);
    } else {
        g->n = 0;
        g->xyz = NULL;
        rc = from_parts(o, parts, np, s, len, err, errlen);
    }
    sgi_mesh_parts_free(parts, np);
    sgi_trimesh_free(&m);
    return rc;
}

/* one of the words a choice option takes: its index, or -1 after saying so */
static int choice(const char *opt, const char *v, const char *a, const char *b)
{
    if (!strcmp(v, a))
        return 0;
    if (!strcmp(v, b))
        return 1;
    fprintf(stderr, "sgi-encode: %s is %s or %s, not '%s'\n", opt, a, b, v);
    return -1;
}

/* a number option: 0, or -1 after saying so */
static int number(const char *opt, const char *v, double lo, double hi, double *out)
{
    char *end;
    double x = strtod(v, &end);
    if (*end || !*v || !(x >= lo && x <= hi)) {
        fprintf(stderr, "sgi-encode: %s takes a number from %g to %g, not '%s'\n", opt, lo, hi, v);
        return -1;
    }
    *out = x;
    return 0;
}

/* a count option, 1 to max: 0, or -1 after saying so */
static int count(const char *opt, const char *v, long max, int *out)
{
    long k = cli_parse_count(v, max);
    if (k < 1) {
        fprintf(stderr, "sgi-encode: %s takes a count from 1 to %ld, not '%s'\n", opt, max, v);
        return -1;
    }
    *out = (int)k;
    return 0;
}

/* The command line into o: CLI_OK to go on, CLI_USAGE (said why), or -1
 * for --help (printed). */
static int parse_args(int argc, char **argv, options *o)
{
    memset(o, 0, sizeof *o);
    sgi_encode_defaults(&o->code);
    sgi_gim_defaults(&o->gim);
    double barrier = -1, density = -1, normals = -1; /* -1: not given */
    o->rotations = SGI_ROTATIONS;
    o->passes = -1; /* not given: SGI_PASSES from a mesh, none from an image */
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i], *v = i + 1 < argc ? argv[i + 1] : NULL;
        int c;
        double x;
        if (!strcmp(a, "-h") || !strcmp(a, "--help")) {
            usage(stdout);
            return -1;
        } else if (!strcmp(a, "-v")) {
            o->verbose = 1;
        } else if (!strcmp(a, "-o") && v) {
            o->out = argv[++i];
        } else if (!strcmp(a, "--bytes") && v) {
            long b = cli_parse_count(argv[++i], 1L << 30);
            if (b < 0) {
                fprintf(stderr, "sgi-encode: --bytes takes a byte count, not '%s'\n", v);
                return CLI_USAGE;
            }
            o->code.max_bytes = (size_t)b;
        } else if (!strcmp(a, "--size") && v) {
            long n = cli_parse_count(argv[++i], 1025);
            if (n < 65 || ((n - 1) & (n - 2))) {
                fprintf(stderr, "sgi-encode: --size takes 65, 129, 257, 513 or 1025, not '%s'\n", v);
                return CLI_USAGE;
            }
            o->gim.size = (int)n;
        } else if (!strcmp(a, "--domain") && v) {
            if ((c = choice(a, argv[++i], "flat", "octa")) < 0)
                return CLI_USAGE;
            o->gim.octa.domain = c ? SGI_DOMAIN_OCTA : SGI_DOMAIN_FLAT;
            o->domain_set = 1;
        } else if (!strcmp(a, "--wavelet") && v) {
            static const char *names[3] = {"auto", "cdf97", "butterfly"};
            v = argv[++i];
            for (c = 2; c >= 0 && strcmp(v, names[c]); c--)
                ;
            if (c < 0) {
                fprintf(stderr, "sgi-encode: --wavelet is cdf97, butterfly or auto, not '%s'\n", v);
                return CLI_USAGE;
            }
            o->code.wavelet = (unsigned)c; /* the names in SGI_WAVELET_* order, 0 both */
        } else if (!strcmp(a, "--octa-map") && v) {
            if ((c = choice(a, argv[++i], "optimized", "fixed")) < 0)
                return CLI_USAGE;
            o->gim.octa.optimize = !c;
        } else if (!strcmp(a, "--orient") && v) {
            if ((c = choice(a, argv[++i], "on", "off")) < 0)
                return CLI_USAGE;
            o->gim.octa.orient = !c;
        } else if (!strcmp(a, "--barrier") && v) {
            if (number(a, argv[++i], 0, 1, &barrier) < 0)
                return CLI_USAGE;
        } else if (!strcmp(a, "--density") && v) {
            if (number(a, argv[++i], 0, 2, &density) < 0)
                return CLI_USAGE;
        } else if (!strcmp(a, "--normals") && v) {
            if (number(a, argv[++i], 0, 1, &normals) < 0)
                return CLI_USAGE;
        } else if (!strcmp(a, "--reproject") && v) {
            long k = cli_parse_count(argv[++i], SGI_MAX_PASSES);
            if (k < 0) {
                fprintf(stderr, "sgi-encode: --reproject takes 0 to %d passes, not '%s'\n",
                        SGI_MAX_PASSES, v);
                return CLI_USAGE;
            }
            o->passes = (int)k;
        } else if (!strcmp(a, "--param-faces") && v) {
            long k = cli_parse_count(argv[++i], 1L << 30);
            if (k < 0) {
                fprintf(stderr, "sgi-encode: --param-faces takes a face count (0: never), not '%s'\n", v);
                return CLI_USAGE;
            }
            o->gim.param_faces = k;
        } else if (!strcmp(a, "--rotations") && v) {
            if (count(a, argv[++i], SGI_ORIENT_MAX, &o->rotations) < 0)
                return CLI_USAGE;
        } else if (!strcmp(a, "--write-gim") && v) {
            o->write_gim = argv[++i];
        } else if (!strcmp(a, "--write-sphere") && v) {
            o->write_sphere = argv[++i];
        } else if (!strcmp(a, "--write-png") && v) {
            o->write_png = argv[++i];
        } else if (!strcmp(a, "--levels") && v) {
            if (count(a, argv[++i], SGI_MAX_LEVELS, &o->code.levels) < 0)
                return CLI_USAGE;
        } else if (!strcmp(a, "--search") && v) {
            if ((c = choice(a, argv[++i], "on", "off")) < 0)
                return CLI_USAGE;
            o->code.search = !c;
        } else if (!strcmp(a, "--cuts") && v) {
            if ((c = choice(a, argv[++i], "on", "off")) < 0)
                return CLI_USAGE;
            o->gim.serve_cuts = !c;
        } else if (!strcmp(a, "--drop-margin") && v) {
            if (number(a, argv[++i], 0, 1e9, &x) < 0)
                return CLI_USAGE;
            o->gim.drop_margin = x;
        } else if (!strcmp(a, "--rd-threshold") && v) {
            if ((c = choice(a, argv[++i], "on", "off")) < 0)
                return CLI_USAGE;
            o->code.rd_threshold = !c;
        } else if (!strcmp(a, "--layers") && v) {
            if (count(a, argv[++i], SGI_MAX_LAYERS, &o->code.layers) < 0)
                return CLI_USAGE;
        } else if (!strcmp(a, "--normal-weight") && v) {
            if (number(a, argv[++i], -1e9, 1e9, &x) < 0)
                return CLI_USAGE;
            o->code.normal_weight = x;
        } else if (a[0] != '-' && !o->in) {
            o->in = a;
        } else {
            fprintf(stderr, "sgi-encode: unexpected argument '%s'\n", a);
            usage(stderr);
            return CLI_USAGE;
        }
    }
    /* the parametrizations to try: one with --barrier, else the defaults
     * (their normals scaled for the budget); --density and --normals apply
     * to each */
    o->nparams = sgi_default_params(&o->gim.param, o->code.max_bytes, o->params);
    o->limb = sgi_limb_params(&o->gim.param, o->code.max_bytes);
    o->use_limb = barrier < 0 && o->code.max_bytes >= SGI_LIMB_MIN_BYTES;
    if (barrier >= 0) { /* the first default, with this barrier */
        o->params[0].barrier = barrier;
        o->nparams = 1;
    }
    for (int k = 0; k <= o->nparams; k++) {
        sgi_param_options *p = k < o->nparams ? &o->params[k] : &o->limb;
        if (density >= 0)
            p->density = density;
        if (normals >= 0)
            p->normals = normals;
    }
    if (!o->domain_set && o->code.wavelet == SGI_WAVELET_BUTTERFLY)
        o->gim.octa.domain = SGI_DOMAIN_OCTA; /* the domain the spherical wavelets are for */
    if (!o->in || !o->out) {
        fprintf(stderr, "sgi-encode: need an input and -o OUTPUT\n");
        usage(stderr);
        return CLI_USAGE;
    }
    const char *outs[] = {o->out, o->write_gim, o->write_sphere, o->write_png};
    char err[512];
    for (int k = 0; k < 4; k++) {
        if (cli_refuse_overwrite("sgi-encode", o->in, outs[k]))
            return CLI_USAGE;
        /* a path that cannot be written is said before the work, not after */
        if (outs[k] && cli_check_output(outs[k], err, sizeof err) < 0) {
            fprintf(stderr, "sgi-encode: %s\n", err);
            return CLI_FAIL;
        }
    }
    return CLI_OK;
}

/* what -v says after the coding */
static void print_coding(const sgi_encode_stats *st)
{
    for (int l = 0; l <= st->levels; l++)
        fprintf(stderr, "sgi-encode: level %d: %d planes, %zu bytes coded\n", l, st->nplanes[l],
                st->packet_coded[l]);
    fprintf(stderr, "sgi-encode: transform %.3f s, coding %.3f s, rate allocation %.3f s, "
                    "search %.3f s; peak memory %ld MB\n",
            st->seconds_transform, st->seconds_coding, st->seconds_rate, st->seconds_search,
            peak_rss_mb());
    fprintf(stderr, "sgi-encode: kept %s wavelets, normal weight %.3f, %s-loop frames",
            st->wavelet == SGI_WAVELET_BUTTERFLY ? "butterfly" : "cdf97", st->normal_weight,
            st->closed_loop ? "closed" : "open");
    if (st->estimated_psnr > 0)
        fprintf(stderr, ", estimated surface PSNR %.2f dB", st->estimated_psnr);
    fprintf(stderr, "\n");
    fprintf(stderr, "sgi-encode: header %zu bytes; packets kept/coded:", st->header_bytes);
    for (int l = 0; l <= st->levels; l++)
        fprintf(stderr, " %zu/%zu", st->packet_bytes[l], st->packet_coded[l]);
    fprintf(stderr, "\nsgi-encode: %d layers, ending at bytes", st->layers);
    for (int j = 0; j < st->layers; j++)
        fprintf(stderr, " %zu", st->layer_end[j]);
    fprintf(stderr, "\n");
}

/* image -> stream, coded again from its decode reprojected onto the
 * image's own surface when passes are asked for (reproject.h) */
static int from_image(const options *o, const gim *g, uint8_t **s, size_t *len, sgi_encode_stats *st,
                      char *err, size_t errlen)
{
    sgi_reprojection r;
    if (sgi_encode_image_reprojected(g->xyz, g->n, o->passes, o->gim.serve_cuts, &o->code, s, len, &r, st, err, errlen) < 0)
        return -1;
    if (o->passes) {
        fprintf(stderr, "sgi-encode: measured against the image's own surface, by reprojection pass:");
        print_passes(&r);
        fprintf(stderr, " dB, in %.2f s\n", r.seconds);
    }
    return 0;
}

int main(int argc, char **argv)
{
    options o;
    cli_keep_heap();
    int rc = parse_args(argc, argv, &o);
    if (rc != CLI_OK)
        return rc < 0 ? CLI_OK : rc;
    char err[1024];
    gim g;
    uint8_t *s = NULL;
    /* the side outputs and the stream appear together, or none of them */
    cli_defer_outputs();
    size_t len = 0;
    sgi_encode_stats st = {0};
    int mesh = strcmp(cli_ext(o.in), "pfm") != 0;
    if (o.passes < 0)
        o.passes = mesh ? SGI_PASSES : 0;
    if (!mesh && gim_read_pfm(o.in, &g, err, sizeof err) < 0) {
        fprintf(stderr, "sgi-encode: %s\n", err);
        return CLI_FAIL;
    }
    if (mesh && from_mesh(&o, &g, &s, &len, &st, err, sizeof err) < 0) {
        fprintf(stderr, "sgi-encode: %s\n", err);
        return CLI_FAIL;
    }
    if ((o.write_gim && gim_write_pfm(o.write_gim, &g, err, sizeof err) < 0) ||
        (o.write_png && gim_write_png(o.write_png, &g, err, sizeof err) < 0)) {
        fprintf(stderr, "sgi-encode: %s\n", err);
        gim_free(&g);
        free(s);
        return CLI_FAIL;
    }
    if (o.verbose && g.xyz) {
        double area, shape, eff = sgi_gim_stretch_parts(g.xyz, g.n, &area, &shape);
        fprintf(stderr,
                "sgi-encode: geometry image %dx%d, stretch efficiency %.3f (%.3f from how evenly "
                "the surface is shared out, %.3f from the triangles' anisotropy)\n",
                g.n, g.n, eff, area, shape);
    }
    rc = mesh ? 0 : from_image(&o, &g, &s, &len, &st, err, sizeof err);
    gim_free(&g);
    if (rc < 0) {
        fprintf(stderr, "sgi-encode: %s: %s\n", o.in, err);
        return CLI_FAIL;
    }
    if (cli_write_file(o.out, s, len, err, sizeof err) < 0 || cli_commit_outputs(err, sizeof err) < 0) {
        fprintf(stderr, "sgi-encode: %s\n", err);
        free(s);
        return CLI_FAIL;
    }
    free(s);
    if (o.verbose && st.bytes)
        print_coding(&st);
    printf("%s: %zu bytes\n", o.out, len);
    return CLI_OK;
}
