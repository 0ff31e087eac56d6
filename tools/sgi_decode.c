/* sgi-decode - decodes an .sgi stream to a mesh or a geometry image. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "gim.h"
#include "sgi_decoder.h"

static void usage(FILE *f)
{
    fprintf(f, "usage: sgi-decode IN.sgi -o OUT.(ply|obj|off|pfm) [--level L] [--bytes K] [--checksum]\n"
               "Decodes a stream: a watertight genus-0 mesh (.ply .obj .off) or the geometry\n"
               "image itself (.pfm).\n"
               "  --level L   decode the coarser level L (0 = coarsest; default: finest)\n"
               "  --bytes K   use only the first K bytes of the stream (progressive decoding)\n"
               "  --checksum  print the CRC-32 of the decoded samples (int32 little-endian),\n"
               "              as a device reports it; -o is then optional\n"
               "exit status: 0 ok, 1 failure (corrupt or unreadable stream), 2 usage error\n");
}

static int print_checksum;

static int decode(const uint8_t *s, size_t len, unsigned level, gim *g, int *partial,
                  char *err, size_t errlen)
{
    sgi_info info;
    sgi_status st = sgi_read_header(s, len, &info);
    if (st == SGI_NEED_MORE)
        st = SGI_ERR_TRUNCATED;
    if (st != SGI_OK) {
        snprintf(err, errlen, "%s", sgi_status_str(st));
        return -1;
    }
    if (level != SGI_LEVEL_FINEST && level > info.levels) {
        snprintf(err, errlen, "level %u requested, the stream has levels 0..%u", level,
                 info.levels);
        return -1;
    }
    uint32_t n = sgi_level_grid(&info, level == SGI_LEVEL_FINEST ? info.levels : level);
    int32_t *buf = malloc(SGI_DECODER_BUFFER_SIZE(n));
    if (!buf) {
        snprintf(err, errlen, "out of memory");
        return -1;
    }
    sgi_decoder d;
    sgi_image img;
    st = sgi_decoder_init(&d, buf, SGI_DECODER_BUFFER_SIZE(n), level);
    /* feed in chunks, as a device would receive the stream */
    for (size_t off = 0; st >= 0 && off < len; off += 4096)
        st = sgi_decoder_feed(&d, s + off, len - off < 4096 ? len - off : 4096);
    if (st >= 0)
        st = sgi_decoder_finish(&d, &img);
    if (st < 0) {
        snprintf(err, errlen, "%s", sgi_status_str(st));
        free(buf);
        return -1;
    }
    *partial = st == SGI_PARTIAL;
    if (print_checksum)
        printf("grid %u level %u checksum %08x\n", img.grid, img.level,
               sgi_image_checksum(&img));
    int rc = gim_from_decoded(img.samples, (int)img.grid, info.offset_bits, info.scale_bits, g);
    free(buf);
    if (rc < 0)
        snprintf(err, errlen, "out of memory");
    return rc;
}

int main(int argc, char **argv)
{
    const char *in = NULL, *out = NULL;
    long level = SGI_LEVEL_FINEST, bytes = -1;
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        int more = i + 1 < argc;
        if (!strcmp(a, "-h") || !strcmp(a, "--help")) {
            usage(stdout);
            return CLI_OK;
        } else if (!strcmp(a, "-o") && more) {
            out = argv[++i];
        } else if (!strcmp(a, "--level") && more) {
            if ((level = cli_parse_count(argv[++i], SGI_MAX_LEVELS)) < 0) {
                fprintf(stderr, "sgi-decode: --level takes 0..%d\n", SGI_MAX_LEVELS);
                return CLI_USAGE;
            }
        } else if (!strcmp(a, "--checksum")) {
            print_checksum = 1;
        } else if (!strcmp(a, "--bytes") && more) {
            if ((bytes = cli_parse_count(argv[++i], 1L << 30)) < 0) {
                fprintf(stderr, "sgi-decode: --bytes takes a byte count\n");
                return CLI_USAGE;
            }
        } else if (a[0] != '-' && !in) {
            in = a;
        } else {
            fprintf(stderr, "sgi-decode: unexpected argument '%s'\n", a);
            usage(stderr);
            return CLI_USAGE;
        }
    }
    if (!in || (!out && !print_checksum)) {
        fprintf(stderr, "sgi-decode: need an input and -o OUTPUT\n");
        usage(stderr);
        return CLI_USAGE;
    }
    const char *ext = out ? cli_ext(out) : "";
    if (out && strcmp(ext, "ply") && strcmp(ext, "obj") && strcmp(ext, "off") && strcmp(ext, "pfm")) {
        fprintf(stderr, "sgi-decode: %s: output must be .ply, .obj, .off or .pfm\n", out);
        return CLI_USAGE;
    }
    if (cli_refuse_overwrite("sgi-decode", in, out))
        return CLI_USAGE;
    char err[512];
    if (out && cli_check_output(out, err, sizeof err) < 0) {
        fprintf(stderr, "sgi-decode: %s\n", err);
        return CLI_FAIL;
    }
    size_t len;
    uint8_t *s = cli_read_stream(in, &len, err, sizeof err);
    if (!s) {
        fprintf(stderr, "sgi-decode: %s\n", err);
        return CLI_FAIL;
    }
    if (bytes >= 0 && (size_t)bytes < len)
        len = (size_t)bytes;
    gim g;
    int partial = 0;
    int rc = decode(s, len, (unsigned)level, &g, &partial, err, sizeof err);
    free(s);
    if (rc < 0) {
        fprintf(stderr, "sgi-decode: %s: %s\n", in, err);
        return CLI_FAIL;
    }
    if (!out) {
        gim_free(&g);
        return CLI_OK;
    }
    rc = gim_write_output(out, &g, err, sizeof err);
    if (rc < 0) {
        fprintf(stderr, "sgi-decode: %s\n", err);
        gim_free(&g);
        return CLI_FAIL;
    }
    fprintf(stderr, "sgi-decode: %s: %dx%d geometry image from %zu bytes%s\n", out, g.n, g.n, len,
            partial ? " (stream cut short: lower-fidelity prefix, CRC not checked)" : "");
    gim_free(&g);
    return CLI_OK;
}
