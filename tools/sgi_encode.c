/* sgi-encode - compresses a geometry image into an .sgi stream. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "gim.h"
#include "sgi_encoder.h"

static void usage(FILE *f)
{
    fprintf(f,
            "usage: sgi-encode IN.pfm -o OUT.sgi [--bytes N] [--levels L] [--normal-weight W] [-v]\n"
            "Compresses a spherical geometry image (PFM, 2^k+1 square) with 9/7 wavelets.\n"
            "  -o FILE             output stream (never one of the inputs)\n"
            "  --bytes N           file size budget in bytes (default 12000); the file is at\n"
            "                      most N bytes, within 1%% of N unless the shape needs less\n"
            "  --levels L          wavelet levels (default: down to 5x5, 7 for 513x513)\n"
            "  --normal-weight W   weight of the normal over the tangential components (default 3)\n"
            "  -v                  per-stage timing and packet sizes on stderr\n"
            "exit status: 0 ok, 1 failure, 2 usage error\n");
}

int main(int argc, char **argv)
{
    const char *in = NULL, *out = NULL;
    sgi_encode_params p;
    sgi_encode_defaults(&p);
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
    if (cli_same_file(in, out) || !strcmp(in, out)) {
        fprintf(stderr, "sgi-encode: output %s is the input; refusing to overwrite it\n", out);
        return CLI_USAGE;
    }
    if (strcmp(cli_ext(in), "pfm") != 0) {
        fprintf(stderr, "sgi-encode: %s: expected a .pfm geometry image\n", in);
        return CLI_USAGE;
    }
    char err[512];
    gim g;
    if (gim_read_pfm(in, &g, err, sizeof err) < 0) {
        fprintf(stderr, "sgi-encode: %s\n", err);
        return CLI_FAIL;
    }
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
        fprintf(stderr, "sgi-encode: transform %.3f s, coding %.3f s, rate allocation %.3f s\n",
                st.seconds_transform, st.seconds_coding, st.seconds_rate);
        fprintf(stderr, "sgi-encode: header %zu bytes; packets kept/coded:", st.header_bytes);
        for (int l = 0; l <= st.levels; l++)
            fprintf(stderr, " %zu/%zu", st.packet_bytes[l], st.packet_coded[l]);
        fprintf(stderr, "\n");
    }
    printf("%s: %zu bytes\n", out, len);
    return CLI_OK;
}
