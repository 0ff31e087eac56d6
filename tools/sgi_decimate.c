/* sgi-decimate - simplifies a mesh (OpenMesh quadric decimation) and
 * writes it as PLY/OBJ/OFF: the peer codecs' input in the benchmarks. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "gim.h"
#include "sgi_mesh.h"

static void usage(FILE *f)
{
    fprintf(f, "usage: sgi-decimate IN OUT.(ply|obj|off) [--vertices N]\n"
               "Simplifies IN to about N vertices (default: keep all) by quadric-error\n"
               "edge collapses and writes OUT.\n"
               "exit status: 0 ok, 1 failure, 2 usage error\n");
}

int main(int argc, char **argv)
{
    const char *in = NULL, *out = NULL;
    long target = -1;
    for (int i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "-h") || !strcmp(argv[i], "--help")) {
            usage(stdout);
            return CLI_OK;
        } else if (!strcmp(argv[i], "--vertices") && i + 1 < argc) {
            if ((target = cli_parse_count(argv[++i], 1L << 30)) < 4) {
                fprintf(stderr, "sgi-decimate: --vertices takes a count of at least 4\n");
                return CLI_USAGE;
            }
        } else if (cli_two_paths(argv[i], &in, &out)) {
            continue;
        } else {
            usage(stderr);
            return CLI_USAGE;
        }
    }
    int bad = cli_need_in_out("sgi-decimate", in, out, usage);
    if (bad)
        return bad;
    sgi_trimesh m, d;
    char err[1024];
    if (sgi_mesh_read_any(in, &m, err, sizeof err) < 0) {
        fprintf(stderr, "sgi-decimate: %s\n", err);
        return CLI_FAIL;
    }
    if (target > 0 && target < m.nv) {
        if (sgi_mesh_decimate(&m, (int)target, &d, err, sizeof err) < 0) {
            fprintf(stderr, "sgi-decimate: %s: %s\n", in, err);
            sgi_trimesh_free(&m);
            return CLI_FAIL;
        }
        sgi_trimesh_free(&m);
        m = d;
    }
    gim_mesh gm = {m.nv, m.nf, malloc(sizeof(float) * 3 * (size_t)m.nv), m.f};
    for (int i = 0; gm.v && i < 3 * m.nv; i++)
        gm.v[i] = (float)m.v[i];
    int rc = gm.v ? gim_mesh_write(out, &gm, err, sizeof err) : -1;
    free(gm.v);
    sgi_trimesh_free(&m);
    if (rc < 0) {
        fprintf(stderr, "sgi-decimate: %s\n", err);
        return CLI_FAIL;
    }
    return CLI_OK;
}
