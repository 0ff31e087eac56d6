/* sgi-metric - surface-to-surface error between two meshes, as Metro. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "gim.h"
#include "sgi_grid.h"
#include "sample_error.h"
#include "surface_distance.h"

static void usage(FILE *f)
{
    fprintf(f, "usage: sgi-metric A B [--samples N] [--seed S] [--json]\n"
               "                    [--error-map MAP.png] [--error-render VIEW.png [--view V]]\n"
               "Symmetric surface distance between meshes A (reference) and B, as Metro\n"
               "measures it: N points (default 1000000) sampled uniformly by area on each\n"
               "surface, exact distance to the other surface; RMS each way, symmetric RMS =\n"
               "the larger, Hausdorff, and PSNR = 20 log10(bbox diagonal of A / RMS).\n"
               "Normals: at the same samples, the RMS angle in degrees between the normal of\n"
               "the sample's triangle and of the nearest triangle of the other surface, the\n"
               "larger of the two ways (the ripples and creases a distance hardly sees).\n"
               "Meshes: OFF, OBJ, PLY, STL, or a geometry image (.pfm).\n"
               "  --error-map MAP.png     B a geometry image: each sample coloured by its\n"
               "                          distance to A, blue at 100 dB (1e-5 of A's diagonal)\n"
               "                          through green and yellow to red at 50 dB (3.2e-3)\n"
               "  --error-render VIEW.png B's mesh rendered with the same colours\n"
               "  --view V                front (default), side or top, for --error-render\n"
               "exit status: 0 ok, 1 failure, 2 usage error\n");
}

/* a JSON string: quotes, backslashes and control characters escaped */
static void json_string(const char *s)
{
    putchar('"');
    for (; *s; s++) {
        unsigned char c = (unsigned char)*s;
        if (c == '"' || c == '\\')
            printf("\\%c", c);
        else if (c < 0x20)
            printf("\\u%04x", c);
        else
            putchar(c);
    }
    putchar('"');
}

/* a mesh file, or a geometry image (.pfm) as its watertight mesh */
static int load(const char *path, sgi_trimesh *m, char *err, size_t errlen)
{
    if (strcmp(cli_ext(path), "pfm") != 0)
        return sgi_mesh_read_any(path, m, err, errlen);
    gim g;
    if (gim_read_pfm(path, &g, err, errlen) < 0)
        return -1;
    int rc = gim_to_trimesh(&g, m);
    gim_free(&g);
    if (rc < 0)
        snprintf(err, errlen, "out of memory");
    return rc;
}

#define MAP_TOP_DB 100.0  /* blue */
#define MAP_BOTTOM_DB 50.0 /* red */

/* colour of a distance d against diagonal diag */
static void error_colour(double d, double diag, unsigned char rgb[3])
{
    double db = d > 0 ? 20 * log10(diag / d) : MAP_TOP_DB;
    gim_ramp((MAP_TOP_DB - db) / (MAP_TOP_DB - MAP_BOTTOM_DB), rgb);
}

/* The error pictures of geometry image B against mesh A: every sample's
 * error as a colour, in the image (map) and on B's mesh (render). */
static int error_pictures(const sgi_trimesh *a, const char *pb, const char *map, const char *render,
                          gim_view view, double diag, char *err, size_t errlen)
{
    gim g;
    if (gim_read_pfm(pb, &g, err, errlen) < 0)
        return -1;
    long n = (long)g.n * g.n;
    double *d = malloc(sizeof(double) * (size_t)n);
    unsigned char *col = malloc((size_t)n * 3);
    int rc = -1;
    snprintf(err, errlen, "out of memory");
    if (!d || !col || sgi_sample_errors(a, &g, d) < 0)
        goto done;
    for (long i = 0; i < n; i++)
        error_colour(d[i], diag, col + 3 * i);
    if (map && gim_write_rgb_png(map, col, g.n, g.n, err, errlen) < 0)
        goto done;
    if (render) {
        /* the image's mesh welds boundary twins: its vertex k is the k-th
         * canonical sample in row order */
        gim_mesh gm;
        if (gim_to_mesh(&g, &gm) < 0)
            goto done;
        double *v = malloc(sizeof(double) * 3 * (size_t)gm.nv);
        unsigned char *vc = malloc((size_t)gm.nv * 3), *img = malloc((size_t)1024 * 1024 * 3);
        int ok = v && vc && img;
        for (int y = 0, k = 0; ok && y < g.n; y++)
            for (int x = 0; x < g.n; x++)
                if (!sgi_grid_is_copy(g.n, x, y)) {
                    memcpy(vc + 3 * k, col + 3 * ((long)y * g.n + x), 3);
                    for (int c = 0; c < 3; c++)
                        v[3 * k + c] = gm.v[3 * k + c];
                    k++;
                }
        ok = ok && gim_render(v, gm.nv, gm.f, gm.nf, vc, view, 1024, img) == 0;
        if (ok)
            ok = gim_write_rgb_png(render, img, 1024, 1024, err, errlen) == 0;
        free(v), free(vc), free(img);
        gim_mesh_free(&gm);
        if (!ok)
            goto done;
    }
    rc = 0;
done:
    free(d), free(col);
    gim_free(&g);
    return rc;
}

int main(int argc, char **argv)
{
    const char *pa = NULL, *pb = NULL, *map = NULL, *render = NULL;
    gim_view view = GIM_VIEW_FRONT;
    long samples = 1000000, seed = 1;
    int json = 0;
    for (int i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "-h") || !strcmp(argv[i], "--help")) {
            usage(stdout);
            return CLI_OK;
        } else if (!strcmp(argv[i], "--json")) {
            json = 1;
        } else if (!strcmp(argv[i], "--error-map") && i + 1 < argc) {
            map = argv[++i];
        } else if (!strcmp(argv[i], "--error-render") && i + 1 < argc) {
            render = argv[++i];
        } else if (!strcmp(argv[i], "--view") && i + 1 < argc) {
            int v = gim_view_from_name(argv[++i]);
            if (v < 0) {
                fprintf(stderr, "sgi-metric: --view is front, side or top, not '%s'\n", argv[i]);
                return CLI_USAGE;
            }
            view = (gim_view)v;
        } else if (!strcmp(argv[i], "--samples") && i + 1 < argc) {
            if ((samples = cli_parse_count(argv[++i], 1L << 30)) < 1) {
                fprintf(stderr, "sgi-metric: --samples takes a positive count\n");
                return CLI_USAGE;
            }
        } else if (!strcmp(argv[i], "--seed") && i + 1 < argc) {
            if ((seed = cli_parse_count(argv[++i], 1L << 30)) < 0) {
                fprintf(stderr, "sgi-metric: --seed takes a number\n");
                return CLI_USAGE;
            }
        } else if (cli_two_paths(argv[i], &pa, &pb)) {
            continue;
        } else {
            fprintf(stderr, "sgi-metric: unexpected argument '%s'\n", argv[i]);
            usage(stderr);
            return CLI_USAGE;
        }
    }
    if (!pa || !pb) {
        usage(stderr);
        return CLI_USAGE;
    }
    if ((map || render) && strcmp(cli_ext(pb), "pfm") != 0) {
        fprintf(stderr, "sgi-metric: --error-map and --error-render colour the samples of a "
                        "geometry image: B must be a .pfm\n");
        return CLI_USAGE;
    }
    const char *outs[] = {map, render};
    for (int k = 0; k < 2; k++)
        if (cli_refuse_overwrite("sgi-metric", pa, outs[k]) || cli_refuse_overwrite("sgi-metric", pb, outs[k]))
            return CLI_USAGE;
    sgi_trimesh a, b;
    char err[512];
    if (load(pa, &a, err, sizeof err) < 0) {
        fprintf(stderr, "sgi-metric: %s\n", err);
        return CLI_FAIL;
    }
    if (load(pb, &b, err, sizeof err) < 0) {
        fprintf(stderr, "sgi-metric: %s\n", err);
        sgi_trimesh_free(&a);
        return CLI_FAIL;
    }
    sgi_surface_error e;
    int rc = sgi_surface_distance(&a, &b, samples, (unsigned)seed, &e);
    if (rc == 0 && (map || render) &&
        error_pictures(&a, pb, map, render, view, e.diagonal, err, sizeof err) < 0) {
        fprintf(stderr, "sgi-metric: %s\n", err);
        sgi_trimesh_free(&a);
        sgi_trimesh_free(&b);
        return CLI_FAIL;
    }
    sgi_trimesh_free(&a);
    sgi_trimesh_free(&b);
    if (rc < 0) {
        fprintf(stderr, "sgi-metric: out of memory\n");
        return CLI_FAIL;
    }
    if (json) {
        printf("{\"a\": ");
        json_string(pa);
        printf(", \"b\": ");
        json_string(pb);
        printf(", \"samples\": %ld, \"rms_ab\": %.9g, \"rms_ba\": %.9g, \"rms\": %.9g, "
               "\"hausdorff_ab\": %.9g, \"hausdorff_ba\": %.9g, \"hausdorff\": %.9g, "
               "\"normal_ab\": %.6g, \"normal_ba\": %.6g, \"normal\": %.6g, "
               "\"diagonal\": %.9g, \"psnr\": %.4f}\n",
               e.samples, e.rms_ab, e.rms_ba, e.rms, e.max_ab, e.max_ba, e.hausdorff, e.normal_ab,
               e.normal_ba, e.normal, e.diagonal, e.psnr);
    } else
        printf("rms %.6g (A->B %.6g, B->A %.6g)  hausdorff %.6g  normals %.3f deg  diagonal %.6g  "
               "psnr %.2f dB\n",
               e.rms, e.rms_ab, e.rms_ba, e.hausdorff, e.normal, e.diagonal, e.psnr);
    return CLI_OK;
}
