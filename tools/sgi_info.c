/* sgi-info - prints the header of an .sgi stream and checks its integrity. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "sgi_decoder.h"

static float f32(uint32_t u)
{
    float f;
    memcpy(&f, &u, sizeof f);
    return f;
}

static void usage(FILE *f)
{
    fprintf(f, "usage: sgi-info IN.sgi\n"
               "Prints the header and packet table of a stream and checks its size and CRC.\n"
               "exit status: 0 intact, 1 corrupt, truncated or unreadable, 2 usage error\n");
}

/* Print each layer's table; add its pieces to packet[].  0 on a bad table. */
static int walk_layers(const uint8_t *s, size_t len, const sgi_info *in, uint32_t *packet)
{
    size_t pos = in->header_bytes;
    uint32_t left = in->payload_bytes;
    for (unsigned j = 0; j < in->layers; j++) {
        sgi_layer ly;
        sgi_status st = pos <= len ? sgi_read_layer(s + pos, len - pos, in, j, left, &ly)
                                   : SGI_NEED_MORE;
        if (st != SGI_OK) {
            printf("layer %-7u %s\n", j, st == SGI_NEED_MORE ? "missing: the file ends before it"
                                                             : sgi_status_str(st));
            return st == SGI_NEED_MORE;
        }
        printf("layer %-7u bytes %zu..%zu, levels %u..%u:", j, pos, pos + ly.bytes, ly.first,
               ly.last);
        for (unsigned l = ly.first; l <= ly.last; l++) {
            printf(" %u", ly.piece_bytes[l]);
            packet[l] += ly.piece_bytes[l];
        }
        printf("\n");
        pos += ly.bytes;
        left -= ly.bytes;
    }
    return 1;
}

int main(int argc, char **argv)
{
    if (argc == 2 && (!strcmp(argv[1], "-h") || !strcmp(argv[1], "--help"))) {
        usage(stdout);
        return CLI_OK;
    }
    if (argc != 2 || argv[1][0] == '-') {
        usage(stderr);
        return CLI_USAGE;
    }
    char err[512];
    size_t len;
    uint8_t *s = cli_read_stream(argv[1], &len, err, sizeof err);
    if (!s) {
        fprintf(stderr, "sgi-info: %s\n", err);
        return CLI_FAIL;
    }
    sgi_info in;
    sgi_status st = sgi_read_header(s, len, &in);
    if (st != SGI_OK) {
        fprintf(stderr, "sgi-info: %s: %s\n", argv[1],
                sgi_status_str(st == SGI_NEED_MORE ? SGI_ERR_TRUNCATED : st));
        free(s);
        return CLI_FAIL;
    }
    uint32_t n = sgi_level_grid(&in, in.levels);
    printf("file          %s (%zu bytes)\n", argv[1], len);
    printf("format        version %u, wavelet %s\n", in.version,
           in.wavelet == SGI_WAVELET_CDF97_FLAT  ? "cdf97-flat-octahedron"
           : in.wavelet == SGI_WAVELET_BUTTERFLY ? "butterfly-octahedron"
                                                 : "?");
    printf("grid          %ux%u, %u levels (coarsest %ux%u)\n", n, n, in.levels,
           sgi_level_grid(&in, 0), sgi_level_grid(&in, 0));
    printf("normal weight %.3f\n", in.normal_weight_q8 / 256.0);
    printf("quant shift   %d\n", in.quant_shift);
    printf("offset        %.9g %.9g %.9g\n", f32(in.offset_bits[0]), f32(in.offset_bits[1]),
           f32(in.offset_bits[2]));
    printf("scale         %.9g per unit\n", f32(in.scale_bits));
    printf("header        %u bytes, payload %u bytes, %u layers, reconstruction at %u/16\n",
           in.header_bytes, in.payload_bytes, in.layers, in.recon_q4);
    uint32_t packet[SGI_MAX_LEVELS + 1] = {0};
    int layout_ok = walk_layers(s, len, &in, packet);
    for (unsigned l = 0; l <= in.levels; l++) {
        uint32_t g = sgi_level_grid(&in, l);
        printf("packet %u      level %u (%ux%u): %u bytes, %u bit planes\n", l, l, g, g,
               packet[l], in.nplanes[l]);
    }
    int rc = layout_ok ? CLI_OK : CLI_FAIL;
    if (cli_check_stream(s, len, &in, err, sizeof err) != 0) {
        printf("integrity     %s\n", err);
        rc = CLI_FAIL;
    } else {
        printf("crc32         %08x ok\n", in.crc);
    }
    free(s);
    return rc;
}
