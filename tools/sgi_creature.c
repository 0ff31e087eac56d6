/* sgi-creature - writes a procedural test shape with long limbs (creature.h). */
#include <stdio.h>
#include <string.h>

#include "cli.h"
#include "creature.h"
#include "sgi_mesh.h"

#include <stdlib.h>

static void usage(FILE *f)
{
    fprintf(f, "usage: sgi-creature [--seed N] [--resolution R] -o OUT\n"
               "Writes a closed genus-0 test shape with long limbs: a bumpy body with 4 to\n"
               "8 tapered limbs, some bent, some forking (the shapes a sphere fits worst).\n"
               "  --seed N         which creature (default 1); the same seed, the same mesh\n"
               "  --resolution R   marching grid cells along the longest side, 32 to 400\n"
               "                   (default 160)\n"
               "  --vertices V     simplified to about V vertices by quadric edge collapses\n"
               "                   (default 12000; 0: the marching mesh as it is)\n"
               "  -o FILE          output mesh (.off, .obj or .ply)\n"
               "exit status: 0 ok, 1 failure, 2 usage error\n");
}

/* m simplified in place to about nv vertices; 0, or -1 with err */
static int simplify(gim_mesh *m, int nv, char *err, size_t errlen)
{
    sgi_trimesh t, d;
    if (gim_mesh_to_trimesh(m, &t) < 0) {
        snprintf(err, errlen, "out of memory");
        return -1;
    }
    int rc = sgi_mesh_decimate(&t, nv, &d, err, errlen);
    sgi_trimesh_free(&t);
    if (rc < 0)
        return -1;
    float *v = malloc(sizeof(float) * 3 * (size_t)d.nv);
    if (!v) {
        sgi_trimesh_free(&d);
        snprintf(err, errlen, "out of memory");
        return -1;
    }
    for (int i = 0; i < 3 * d.nv; i++)
        v[i] = (float)d.v[i];
    free(m->v);
    free(m->f);
    m->v = v;
    m->f = d.f;
    m->nv = d.nv;
    m->nf = d.nf;
    free(d.v);
    return 0;
}

int main(int argc, char **argv)
{
    const char *out = NULL;
    long seed = 1, res = 160, nv = 12000;
    for (int i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "-h") || !strcmp(argv[i], "--help")) {
            usage(stdout);
            return CLI_OK;
        } else if (!strcmp(argv[i], "--seed") && i + 1 < argc) {
            seed = cli_parse_count(argv[++i], 0xFFFFFFFFL);
        } else if (!strcmp(argv[i], "--resolution") && i + 1 < argc) {
            res = cli_parse_count(argv[++i], 400);
        } else if (!strcmp(argv[i], "--vertices") && i + 1 < argc) {
            nv = cli_parse_count(argv[++i], 10000000);
        } else if (!strcmp(argv[i], "-o") && i + 1 < argc) {
            out = argv[++i];
        } else {
            fprintf(stderr, "sgi-creature: unexpected argument '%s'\n", argv[i]);
            usage(stderr);
            return CLI_USAGE;
        }
    }
    if (!out) {
        usage(stderr);
        return CLI_USAGE;
    }
    if (seed < 0 || res < 32 || nv < 0 || (nv > 0 && nv < 8)) {
        fprintf(stderr, "sgi-creature: %s\n",
                seed < 0 ? "--seed must be 0 to 4294967295"
                : res < 32 ? "--resolution must be 32 to 400"
                           : "--vertices must be 0 or 8 to 10000000");
        return CLI_USAGE;
    }
    const char *ext = cli_ext(out);
    if (strcmp(ext, "off") && strcmp(ext, "obj") && strcmp(ext, "ply")) {
        fprintf(stderr, "sgi-creature: %s: unknown mesh format '.%s' (use .off, .obj or .ply)\n", out,
                ext);
        return CLI_USAGE;
    }
    char err[512];
    if (cli_check_output(out, err, sizeof err) < 0) {
        fprintf(stderr, "sgi-creature: %s\n", err);
        return CLI_FAIL;
    }
    creature_params p = {(unsigned)seed, (int)res};
    gim_mesh m;
    if (creature_make(&p, &m, err, sizeof err) < 0) {
        fprintf(stderr, "sgi-creature: %s\n", err);
        return CLI_FAIL;
    }
    int rc = nv > 0 && nv < m.nv ? simplify(&m, (int)nv, err, sizeof err) : 0;
    if (rc == 0)
        rc = gim_mesh_write(out, &m, err, sizeof err);
    if (rc < 0)
        fprintf(stderr, "sgi-creature: %s\n", err);
    else
        fprintf(stderr, "sgi-creature: %s: seed %ld, %d vertices, %d faces\n", out, seed, m.nv, m.nf);
    gim_mesh_free(&m);
    return rc < 0 ? CLI_FAIL : CLI_OK;
}
