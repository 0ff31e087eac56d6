/* sgi-metric - surface-to-surface error between two meshes, as Metro. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "gim.h"
#include "surface_distance.h"

static void usage(FILE *f)
{
    fprintf(f, "usage: sgi-metric A B [--samples N] [--seed S] [--json]\n"
               "Symmetric surface distance between meshes A (reference) and B, as Metro\n"
               "measures it: N points (default 1000000) sampled uniformly by area on each\n"
               "surface, exact distance to the other surface; RMS each way, symmetric RMS =\n"
               "the larger, Hausdorff, and PSNR = 20 log10(bbox diagonal of A / RMS).\n"
               "Meshes: OFF, OBJ, PLY, STL, or a geometry image (.pfm).\n"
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
    gim_mesh gm;
    if (gim_read_pfm(path, &g, err, errlen) < 0)
        return -1;
    int rc = gim_to_mesh(&g, &gm);
    gim_free(&g);
    if (rc < 0) {
        snprintf(err, errlen, "out of memory");
        return -1;
    }
    m->nv = gm.nv;
    m->nf = gm.nf;
    m->v = malloc(sizeof(double) * 3 * (size_t)gm.nv);
    m->f = gm.f;
    gm.f = NULL;
    for (int i = 0; m->v && i < 3 * gm.nv; i++)
        m->v[i] = gm.v[i];
    gim_mesh_free(&gm);
    if (!m->v) {
        snprintf(err, errlen, "out of memory");
        return -1;
    }
    return 0;
}

int main(int argc, char **argv)
{
    const char *pa = NULL, *pb = NULL;
    long samples = 1000000, seed = 1;
    int json = 0;
    for (int i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "-h") || !strcmp(argv[i], "--help")) {
            usage(stdout);
            return CLI_OK;
        } else if (!strcmp(argv[i], "--json")) {
            json = 1;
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
               "\"diagonal\": %.9g, \"psnr\": %.4f}\n",
               e.samples, e.rms_ab, e.rms_ba, e.rms, e.max_ab, e.max_ba, e.hausdorff, e.diagonal,
               e.psnr);
    } else
        printf("rms %.6g (A->B %.6g, B->A %.6g)  hausdorff %.6g  diagonal %.6g  psnr %.2f dB\n", e.rms,
               e.rms_ab, e.rms_ba, e.hausdorff, e.diagonal, e.psnr);
    return CLI_OK;
}
