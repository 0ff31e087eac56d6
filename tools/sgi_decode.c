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
               "Decodes a stream: a mesh (.ply .obj .off), watertight unless the shape has\n"
               "holes, all its parts in one file; or the geometry image itself (.pfm; a\n"
               "shape of one part).\n"
               "  --level L   decode the coarser level L (0 = coarsest; default: finest)\n"
               "  --bytes K   use only the first K bytes of the stream (progressive decoding)\n"
               "  --checksum  print the CRC-32 of the decoded samples (int32 little-endian),\n"
               "              as a device reports it; -o is then optional\n"
               "exit status: 0 ok, 1 failure (corrupt or unreadable stream), 2 usage error\n");
}

static int print_checksum;

/* One part from s[0 .. len) into g: *used the bytes it took; its checksum
 * printed on request (with its index in a file of several parts). */
static int decode_part(const uint8_t *s, size_t len, unsigned level, gim *g, size_t *used,
                       int *partial, sgi_info *hdr, char *err, size_t errlen)
{
    sgi_info info;
    sgi_status st = sgi_read_header(s, len, &info);
    *hdr = info;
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
    *used = 0;
    for (size_t take; st == SGI_NEED_MORE || (st == SGI_OK && *used == 0); *used += take) {
        size_t chunk = len - *used < 4096 ? len - *used : 4096;
        st = sgi_decoder_feed_part(&d, s + *used, chunk, &take);
        if (take == 0 && st == SGI_NEED_MORE)
            break; /* the bytes ran out */
    }
    if (st >= 0)
        st = sgi_decoder_finish(&d, &img);
    if (st < 0) {
        snprintf(err, errlen, "%s", sgi_status_str(st));
        free(buf);
        return -1;
    }
    *partial = st == SGI_PARTIAL;
    if (print_checksum && info.version == SGI_VERSION)
        printf("grid %u level %u checksum %08x\n", img.grid, img.level, sgi_image_checksum(&img));
    else if (print_checksum)
        printf("part %u of %u grid %u level %u checksum %08x\n", info.part + 1, info.parts,
               img.grid, img.level, sgi_image_checksum(&img));
    int rc = gim_from_decoded(img.samples, (int)img.grid, info.offset_bits, info.scale_bits, g);
    free(buf);
    if (rc < 0)
        snprintf(err, errlen, "out of memory");
    return rc;
}

/* Every part of s[0 .. len): *np images in *g (malloc'd) of the file's
 * *parts.  A stream cut short gives the parts it holds, the last of them
 * perhaps a prefix. */
static int decode(const uint8_t *s, size_t len, unsigned level, gim **g, int *np, unsigned *parts,
                  int *partial, char *err, size_t errlen)
{
    *g = NULL;
    *np = 0;
    *partial = 0;
    for (size_t off = 0;;) {
        gim *grown = realloc(*g, sizeof(gim) * ((size_t)*np + 1));
        if (!grown) {
            snprintf(err, errlen, "out of memory");
            return -1;
        }
        *g = grown;
        size_t used;
        sgi_info in;
        char why[256];
        /* a cut inside the header of a part after the first: the parts before it */
        if (*np && sgi_read_header(s + off, len - off, &in) == SGI_NEED_MORE) {
            *partial = 1;
            return 0;
        }
        if (decode_part(s + off, len - off, level, &(*g)[*np], &used, partial, &in, why,
                        sizeof why) < 0) {
            if (*np)
                snprintf(err, errlen, "part %d: %s", *np + 1, why);
            else
                snprintf(err, errlen, "%s", why);
            return -1;
        }
        int last = in.part + 1 == in.parts;
        *parts = in.parts;
        ++*np;
        off += used;
        if (last && off < len) {
            snprintf(err, errlen, "%s", sgi_status_str(SGI_ERR_TRAILING));
            return -1;
        }
        if (last || *partial || off == len) {
            *partial |= !last; /* parts missing */
            return 0;
        }
    }
}

static void free_parts(gim *g, int np)
{
    for (int i = 0; i < np; i++)
        gim_free(&g[i]);
    free(g);
}

/* the parts as one mesh, or the one image as .pfm */
static int write_output(const char *out, const gim *g, int np, char *err, size_t errlen)
{
    if (!strcmp(cli_ext(out), "pfm")) {
        if (np == 1)
            return gim_write_pfm(out, g, err, errlen);
        snprintf(err, errlen, "%s: a stream of %d parts decodes to a mesh (.ply .obj .off), not "
                 "one .pfm", out, np);
        return -1;
    }
    gim_mesh m;
    int rc = gim_parts_to_mesh(g, np, &m);
    if (rc < 0)
        snprintf(err, errlen, "out of memory");
    else
        rc = gim_mesh_write(out, &m, err, errlen);
    gim_mesh_free(&m);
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
    gim *g;
    int np, partial = 0;
    unsigned parts = 1;
    int rc = decode(s, len, (unsigned)level, &g, &np, &parts, &partial, err, sizeof err);
    free(s);
    if (rc < 0) {
        fprintf(stderr, "sgi-decode: %s: %s\n", in, err);
        free_parts(g, np);
        return CLI_FAIL;
    }
    if (!out) {
        free_parts(g, np);
        return CLI_OK;
    }
    rc = write_output(out, g, np, err, sizeof err);
    if (rc < 0) {
        fprintf(stderr, "sgi-decode: %s\n", err);
        free_parts(g, np);
        return CLI_FAIL;
    }
    if (parts == 1)
        fprintf(stderr, "sgi-decode: %s: %dx%d geometry image from %zu bytes%s\n", out, g->n,
                g->n, len, partial ? " (stream cut short: lower-fidelity prefix, CRC not checked)" : "");
    else
        fprintf(stderr, "sgi-decode: %s: %d of %u parts from %zu bytes%s\n", out, np, parts, len,
                partial ? " (stream cut short: the parts it holds, the last a prefix)" : "");
    free_parts(g, np);
    return CLI_OK;
}
