/* sgi-compare - PSNR between two geometry images on their samples. */
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>

#include "cli.h"
#include "gim.h"

static void usage(FILE *f)
{
    fprintf(f, "usage: sgi-compare REFERENCE.pfm DECODED.pfm [--sgi STREAM.sgi]\n"
               "Prints the RMS sample error and PSNR = 20 log10(bbox diagonal / RMS).\n"
               "A coarser DECODED image is compared with the matching reference samples.\n"
               "  --sgi FILE   also report the stream's size\n"
               "exit status: 0 ok, 1 failure, 2 usage error\n");
}

int main(int argc, char **argv)
{
    const char *a = NULL, *b = NULL, *sgi = NULL;
    for (int i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "-h") || !strcmp(argv[i], "--help")) {
            usage(stdout);
            return CLI_OK;
        } else if (!strcmp(argv[i], "--sgi") && i + 1 < argc) {
            sgi = argv[++i];
        } else if (cli_two_paths(argv[i], &a, &b)) {
            continue;
        } else {
            usage(stderr);
            return CLI_USAGE;
        }
    }
    if (!a || !b) {
        usage(stderr);
        return CLI_USAGE;
    }
    gim ga, gb;
    char err[512];
    if (gim_read_pfm(a, &ga, err, sizeof err) < 0) {
        fprintf(stderr, "sgi-compare: %s\n", err);
        return CLI_FAIL;
    }
    if (gim_read_pfm(b, &gb, err, sizeof err) < 0) {
        fprintf(stderr, "sgi-compare: %s\n", err);
        gim_free(&ga);
        return CLI_FAIL;
    }
    if (gb.n > ga.n || (ga.n - 1) % (gb.n - 1)) {
        fprintf(stderr, "sgi-compare: %dx%d is no level of %dx%d\n", gb.n, gb.n, ga.n, ga.n);
        gim_free(&ga);
        gim_free(&gb);
        return CLI_FAIL;
    }
    int stride = (ga.n - 1) / (gb.n - 1);
    double rms = gim_rms_error(&ga, &gb, stride), diag = gim_bbox_diagonal(&ga);
    if (sgi) {
        struct stat st;
        if (stat(sgi, &st) == 0)
            printf("bytes %lld  ", (long long)st.st_size);
    }
    printf("grid %d  rms %.6g  psnr %.2f dB\n", gb.n, rms, rms > 0 ? 20 * log10(diag / rms) : INFINITY);
    gim_free(&ga);
    gim_free(&gb);
    return CLI_OK;
}
