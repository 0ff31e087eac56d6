/* sgi-encode - compresses a geometry image into an .sgi stream. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <sys/resource.h>
#include "timer.h"

#include "cli.h"
#include "gim.h"
#include "gim_stretch.h"
#include "mesh_to_gim.h"
#include "sgi_encoder.h"

static void usage(FILE *f)
{
    fprintf(f,
            "usage: sgi-encode IN -o OUT.sgi [--bytes N] [options]\n"
            "Compresses a closed genus-0 mesh (OFF, OBJ, PLY, STL) or a spherical geometry\n"
            "image (PFM, 2^k+1 square) with 9/7 wavelets on the flat octahedron.\n"
            "  -o FILE             output stream (never one of the inputs)\n"
            "  --size N            geometry image samples per side, 2^k+1 from 65 to 1025\n"
            "                      (default 513; meshes only)\n"
            "  --domain D          flat (default) or octa: the octahedron the sphere is\n"
            "                      unfolded from (octa: regular octahedron, triangle filter)\n"
            "  --octa-map M        optimized (default: stretch-minimising) or fixed (the\n"
            "                      normalised octahedron point)\n"
            "  --orient on|off     turn the sphere under the grid to where the image samples\n"
            "                      the surface most evenly (default on)\n"
            "  --barrier W         weight of the parametrization's barrier against extreme\n"
            "                      compression (default 5e-6; 0: stretch alone)\n"
            "  --write-gim F.pfm   also write the geometry image\n"
            "  --write-sphere F    also write the spherical parametrization (.off .obj .ply)\n"
            "  --write-png F.png   also write the geometry image shaded, as a picture\n"
            "  --bytes N           file size budget in bytes (default 12000); the file is at\n"
            "                      most N bytes, within 1%% of N unless the shape needs less\n"
            "  --levels L          wavelet levels (default: down to 5x5, 7 for 513x513)\n"
            "  --normal-weight W   weight of the normal over the tangential components (default 3)\n"
            "  -v                  per-stage time, memory and packet sizes on stderr\n"
            "exit status: 0 ok, 1 failure, 2 usage error\n");
}

static long peak_rss_mb(void)
{
    struct rusage ru;
    getrusage(RUSAGE_SELF, &ru);
    return ru.ru_maxrss / 1024;
}

/* mesh -> geometry image, writing the spherical parametrization on request */
static int from_mesh(const char *in, const sgi_gim_options *go, gim *g, const char *write_sphere,
                     int verbose, char *err, size_t errlen)
{
    sgi_trimesh m;
    int dropped = 0;
    double t0 = sgi_seconds();
    if (sgi_mesh_load(in, &m, &dropped, err, errlen) < 0)
        return -1;
    if (dropped)
        fprintf(stderr, "sgi-encode: %s: note: %d vertices used by no face were dropped\n", in, dropped);
    double t1 = sgi_seconds();
    fprintf(stderr, "sgi-encode: %s: %d vertices, %d faces; simplifying to a tetrahedron\n", in,
            m.nv, m.nf);
    g->n = go->size;
    g->xyz = malloc(sizeof(float) * 3 * (size_t)go->size * (size_t)go->size);
    double *sphere = malloc(sizeof(double) * 3 * (size_t)m.nv);
    sgi_gim_stats st;
    int rc = -1;
    if (!g->xyz || !sphere)
        snprintf(err, errlen, "out of memory");
    else if (sgi_mesh_to_gim(&m, go, g->xyz, sphere, &st, err, errlen) == 0)
        rc = 0;
    if (rc == 0 && verbose) {
        fprintf(stderr, "sgi-encode: read %.2f s, simplify %.2f s, parametrize %.2f s (sphere "
                        "stretch efficiency %.3f), remesh %.2f s (grid-to-sphere efficiency %.3f",
                t1 - t0, st.param.seconds_simplify, st.param.seconds_embed,
                st.param.stretch_efficiency, st.seconds_remesh, st.remesh.octa_efficiency);
        if (go->octa.orient)
            fprintf(stderr, "; turning the sphere took the 129x129 image from %.3f to %.3f in %.2f s",
                    st.remesh.orient_before, st.remesh.orient_after, st.remesh.seconds_orient);
        fprintf(stderr, "); peak memory %ld MB\n", peak_rss_mb());
    }
    if (rc == 0 && write_sphere) {
        /* as sampled: turned the way the remesher turned it */
        gim_mesh sm = {m.nv, m.nf, malloc(sizeof(float) * 3 * (size_t)m.nv), m.f};
        const double *R = st.remesh.rotation;
        for (int i = 0; sm.v && i < m.nv; i++) {
            const double *p = sphere + 3 * i;
            for (int k = 0; k < 3; k++)
                sm.v[3 * i + k] = (float)(R[3 * k] * p[0] + R[3 * k + 1] * p[1] + R[3 * k + 2] * p[2]);
        }
        rc = sm.v ? gim_mesh_write(write_sphere, &sm, err, errlen) : -1;
        free(sm.v);
    }
    free(sphere);
    sgi_trimesh_free(&m);
    if (rc < 0)
        gim_free(g);
    return rc;
}

int main(int argc, char **argv)
{
    const char *in = NULL, *out = NULL, *write_gim = NULL, *write_sphere = NULL, *write_png = NULL;
    sgi_encode_params p;
    sgi_encode_defaults(&p);
    sgi_gim_options go;
    sgi_gim_defaults(&go);
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i], *v = i + 1 < argc ? argv[i + 1] : NULL;
        if (!strcmp(a, "-h") || !strcmp(a, "--help")) {
            usage(stdout);
            return CLI_OK;
        } else if (!strcmp(a, "-v")) {
            p.verbose = 1;
        } else if (!strcmp(a, "-o") && v) {
            out = argv[++i];
        } else if (!strcmp(a, "--bytes") && v) {
            long b = cli_parse_count(argv[++i], 1L << 30);
            if (b < 0) {
                fprintf(stderr, "sgi-encode: --bytes takes a byte count, not '%s'\n", v);
                return CLI_USAGE;
            }
            p.max_bytes = (size_t)b;
        } else if (!strcmp(a, "--size") && v) {
            go.size = (int)cli_parse_count(argv[++i], 4096);
        } else if (!strcmp(a, "--domain") && v) {
            i++;
            if (strcmp(v, "flat") && strcmp(v, "octa")) {
                fprintf(stderr, "sgi-encode: --domain is flat or octa, not '%s'\n", v);
                return CLI_USAGE;
            }
            go.octa.domain = strcmp(v, "flat") ? SGI_DOMAIN_OCTA : SGI_DOMAIN_FLAT;
        } else if (!strcmp(a, "--octa-map") && v) {
            i++;
            if (strcmp(v, "optimized") && strcmp(v, "fixed")) {
                fprintf(stderr, "sgi-encode: --octa-map is optimized or fixed, not '%s'\n", v);
                return CLI_USAGE;
            }
            go.octa.optimize = !strcmp(v, "optimized");
        } else if (!strcmp(a, "--orient") && v) {
            i++;
            if (strcmp(v, "on") && strcmp(v, "off")) {
                fprintf(stderr, "sgi-encode: --orient is on or off, not '%s'\n", v);
                return CLI_USAGE;
            }
            go.octa.orient = !strcmp(v, "on");
        } else if (!strcmp(a, "--barrier") && v) {
            char *end;
            go.param.barrier = strtod(argv[++i], &end);
            if (*end || !(go.param.barrier >= 0 && go.param.barrier < 1)) {
                fprintf(stderr, "sgi-encode: --barrier takes a weight from 0 to 1, not '%s'\n", v);
                return CLI_USAGE;
            }
        } else if (!strcmp(a, "--write-gim") && v) {
            write_gim = argv[++i];
        } else if (!strcmp(a, "--write-sphere") && v) {
            write_sphere = argv[++i];
        } else if (!strcmp(a, "--write-png") && v) {
            write_png = argv[++i];
        } else if (!strcmp(a, "--levels") && v) {
            p.levels = (int)cli_parse_count(argv[++i], 99);
        } else if (!strcmp(a, "--normal-weight") && v) {
            char *end;
            p.normal_weight = strtod(argv[++i], &end);
            if (*end) {
                fprintf(stderr, "sgi-encode: --normal-weight takes a number, not '%s'\n", v);
                return CLI_USAGE;
            }
        } else if (a[0] != '-' && !in) {
            in = a;
        } else {
            fprintf(stderr, "sgi-encode: unexpected argument '%s'\n", a);
            usage(stderr);
            return CLI_USAGE;
        }
    }
    if (!in || !out) {
        fprintf(stderr, "sgi-encode: need an input and -o OUTPUT\n");
        usage(stderr);
        return CLI_USAGE;
    }
    if (cli_refuse_overwrite("sgi-encode", in, out))
        return CLI_USAGE;
    const char *outs[] = {write_gim, write_sphere, write_png};
    for (int k = 0; k < 3; k++)
        if (cli_refuse_overwrite("sgi-encode", in, outs[k]))
            return CLI_USAGE;
    char err[1024];
    gim g;
    go.verbose = 1; /* progress lines for the long stages */
    if (strcmp(cli_ext(in), "pfm") == 0) {
        if (gim_read_pfm(in, &g, err, sizeof err) < 0) {
            fprintf(stderr, "sgi-encode: %s\n", err);
            return CLI_FAIL;
        }
    } else if (from_mesh(in, &go, &g, write_sphere, p.verbose, err, sizeof err) < 0) {
        fprintf(stderr, "sgi-encode: %s\n", err);
        return CLI_FAIL;
    }
    if ((write_gim && gim_write_pfm(write_gim, &g, err, sizeof err) < 0) ||
        (write_png && gim_write_png(write_png, &g, err, sizeof err) < 0)) {
        fprintf(stderr, "sgi-encode: %s\n", err);
        gim_free(&g);
        return CLI_FAIL;
    }
    if (p.verbose)
        fprintf(stderr, "sgi-encode: geometry image %dx%d, stretch efficiency %.3f\n", g.n, g.n,
                sgi_gim_stretch_efficiency(g.xyz, g.n));
    uint8_t *s = NULL;
    size_t len = 0;
    sgi_encode_stats st;
    int rc = sgi_encode_image(g.xyz, g.n, &p, &s, &len, &st, err, sizeof err);
    gim_free(&g);
    if (rc < 0) {
        fprintf(stderr, "sgi-encode: %s: %s\n", in, err);
        return CLI_FAIL;
    }
    if (cli_write_file(out, s, len, err, sizeof err) < 0) {
        fprintf(stderr, "sgi-encode: %s\n", err);
        free(s);
        return CLI_FAIL;
    }
    free(s);
    if (p.verbose) {
        fprintf(stderr, "sgi-encode: transform %.3f s, coding %.3f s, rate allocation %.3f s; "
                        "peak memory %ld MB\n",
                st.seconds_transform, st.seconds_coding, st.seconds_rate, peak_rss_mb());
        fprintf(stderr, "sgi-encode: header %zu bytes; packets kept/coded:", st.header_bytes);
        for (int l = 0; l <= st.levels; l++)
            fprintf(stderr, " %zu/%zu", st.packet_bytes[l], st.packet_coded[l]);
        fprintf(stderr, "\n");
    }
    printf("%s: %zu bytes\n", out, len);
    return CLI_OK;
}
