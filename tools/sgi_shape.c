/* sgi-shape - writes an analytic test shape as a geometry image (PFM). */
#include <stdio.h>
#include <string.h>

#include "cli.h"
#include "gim.h"

static void usage(FILE *f)
{
    fprintf(f, "usage: sgi-shape SHAPE [-n SIZE] -o OUT.pfm\n"
               "Samples an analytic closed surface through the flat-octahedron map.\n"
               "  SHAPE     sphere, ellipsoid, blob, superquadric\n"
               "  -n SIZE   samples per side, 2^k+1 from 5 to 1025 (default 513)\n"
               "  -o FILE   output PFM geometry image\n"
               "exit status: 0 ok, 1 failure, 2 usage error\n");
}

int main(int argc, char **argv)
{
    const char *shape = NULL, *out = NULL;
    long n = 513;
    for (int i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "-h") || !strcmp(argv[i], "--help")) {
            usage(stdout);
            return CLI_OK;
        } else if (!strcmp(argv[i], "-n") && i + 1 < argc) {
            n = cli_parse_count(argv[++i], 1025);
        } else if (!strcmp(argv[i], "-o") && i + 1 < argc) {
            out = argv[++i];
        } else if (argv[i][0] != '-' && !shape) {
            shape = argv[i];
        } else {
            fprintf(stderr, "sgi-shape: unexpected argument '%s'\n", argv[i]);
            usage(stderr);
            return CLI_USAGE;
        }
    }
    if (!shape || !out) {
        usage(stderr);
        return CLI_USAGE;
    }
    int s = gim_shape_from_name(shape);
    if (s < 0) {
        fprintf(stderr, "sgi-shape: unknown shape '%s' (sphere, ellipsoid, blob, superquadric)\n",
                shape);
        return CLI_USAGE;
    }
    if (n < 5 || ((n - 1) & (n - 2))) {
        fprintf(stderr, "sgi-shape: -n must be 2^k+1 between 5 and 1025\n");
        return CLI_USAGE;
    }
    gim g;
    char err[512];
    if (gim_make_shape((gim_shape)s, (int)n, &g) < 0) {
        fprintf(stderr, "sgi-shape: out of memory\n");
        return CLI_FAIL;
    }
    int rc = gim_write_pfm(out, &g, err, sizeof err);
    gim_free(&g);
    if (rc < 0) {
        fprintf(stderr, "sgi-shape: %s\n", err);
        return CLI_FAIL;
    }
    return CLI_OK;
}
