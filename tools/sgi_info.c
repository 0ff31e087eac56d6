/* sgi-info - prints the header of an .sgi stream and checks its integrity. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "sgi_decoder.h"
#include "sgi_mesh.h"

static float f32(uint32_t u)
{
    float f;
    memcpy(&f, &u, sizeof f);
    return f;
}

static void usage(FILE *f)
{
    fprintf(f, "usage: sgi-info IN.sgi | MESH.(off|obj|ply|stl)\n"
               "Prints the header and packet table of a stream (of each part, for a shape of\n"
               "several parts or with holes) and checks its size and CRC.\n"
               "Of a mesh: its parts and holes, and whether sgi-encode takes it (each part\n"
               "genus 0, closed or with holes) or why not.\n"
               "exit status: 0 intact (a mesh: taken), 1 corrupt, truncated or unreadable (a\n"
               "mesh: refused), 2 usage error\n");
}

/* Print each layer's table; add its pieces to packet[].  0 on a bad table. */
static int walk_layers(const uint8_t *s, size_t len, const sgi_info *in, uint32_t *packet)
{
    size_t pos = in->header_bytes + in->mask_bytes;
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

/* One part's header and layout, the part at `off` of a file of `total`
 * bytes; *used its length.  1, 0 for a bad layout, -1 for no header. */
static int print_part(const char *path, const uint8_t *s, size_t len, size_t off, size_t total,
                      size_t *used, int *last)
{
    sgi_info in;
    sgi_status st = sgi_read_header(s, len, &in);
    if (st != SGI_OK) {
        fprintf(stderr, "sgi-info: %s: %s%s\n", path, off ? "after the parts before, " : "",
                sgi_status_str(st == SGI_NEED_MORE ? SGI_ERR_TRUNCATED : st));
        return -1;
    }
    uint32_t n = sgi_level_grid(&in, in.levels);
    if (off == 0)
        printf("file          %s (%zu bytes)\n", path, total);
    if (in.version == SGI_VERSION_PARTS)
        printf("part          %u of %u, bytes %zu..%zu\n", in.part + 1, in.parts, off,
               off + in.header_bytes + in.mask_bytes + in.payload_bytes);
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
    if (in.mask_log2) {
        uint32_t m = (1u << in.mask_log2) + 1u;
        printf("hole mask     %ux%u samples, %u bytes\n", m, m, in.mask_bytes);
    }
    uint32_t packet[SGI_MAX_LEVELS + 1] = {0};
    int layout_ok = walk_layers(s, len, &in, packet);
    for (unsigned l = 0; l <= in.levels; l++) {
        uint32_t g = sgi_level_grid(&in, l);
        printf("packet %u      level %u (%ux%u): %u bytes, %u bit planes\n", l, l, g, g,
               packet[l], in.nplanes[l]);
    }
    *used = (size_t)in.header_bytes + in.mask_bytes + in.payload_bytes;
    *last = in.part + 1 == in.parts;
    return layout_ok;
}

/* A mesh's parts and holes, and whether sgi takes it. */
static int mesh_info(const char *path)
{
    sgi_trimesh m;
    char err[1024];
    int dropped = 0;
    if (sgi_mesh_load_open(path, &m, &dropped, err, sizeof err) < 0) {
        printf("mesh          %s\nsgi           refuses it: %s\n", path, err);
        return CLI_FAIL;
    }
    printf("mesh          %s: %d vertices, %d faces\n", path, m.nv, m.nf);
    sgi_mesh_part *parts = NULL;
    int np = sgi_mesh_parts(&m, &parts, err, sizeof err), holes = 0;
    for (int i = 0; i < np; i++)
        holes += parts[i].holes;
    if (np > 0) {
        printf("parts         %d\nholes         %d boundary loop%s\n", np, holes, holes == 1 ? "" : "s");
        printf("sgi           takes it (%s)\n", np == 1 && !holes ? "version 3: one closed part"
                                                                 : "version 4: parts, holes masked");
    } else {
        printf("sgi           refuses it: %s\n", err);
    }
    sgi_mesh_parts_free(parts, np);
    sgi_trimesh_free(&m);
    return np > 0 ? CLI_OK : CLI_FAIL;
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
    const char *ext = cli_ext(argv[1]);
    if (!strcmp(ext, "off") || !strcmp(ext, "obj") || !strcmp(ext, "ply") || !strcmp(ext, "stl"))
        return mesh_info(argv[1]);
    char err[512];
    size_t len;
    uint8_t *s = cli_read_stream(argv[1], &len, err, sizeof err);
    if (!s) {
        fprintf(stderr, "sgi-info: %s\n", err);
        return CLI_FAIL;
    }
    int rc = CLI_OK;
    size_t off = 0;
    for (;;) {
        size_t used;
        int last, ok = print_part(argv[1], s + off, len - off, off, len, &used, &last);
        if (ok < 0) {
            free(s);
            return CLI_FAIL;
        }
        if (!ok)
            rc = CLI_FAIL;
        off += used;
        if (last || off >= len)
            break;
    }
    sgi_info in;
    if (cli_check_stream(s, len, &in, err, sizeof err) != 0) {
        printf("integrity     %s\n", err);
        rc = CLI_FAIL;
    } else if (in.parts == 1) {
        printf("crc32         %08x ok\n", in.crc);
    } else {
        printf("crc32         every part ok\n");
    }
    free(s);
    return rc;
}
