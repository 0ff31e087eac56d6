/* pfm.c - Portable Float Map (3 channels) reading and writing. */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "gim.h"

static int host_little_endian(void)
{
    uint16_t one = 1;
    return *(uint8_t *)&one == 1;
}

static void swap32(float *f, size_t n)
{
    for (size_t i = 0; i < n; i++) {
        uint8_t *b = (uint8_t *)&f[i], t;
        t = b[0], b[0] = b[3], b[3] = t;
        t = b[1], b[1] = b[2], b[2] = t;
    }
}

int gim_read_pfm(const char *path, gim *g, char *err, size_t errlen)
{
    g->n = 0;
    g->xyz = NULL;
    FILE *f = fopen(path, "rb");
    if (!f) {
        snprintf(err, errlen, "%s: %s", path, strerror(errno));
        return -1;
    }
    char magic[3] = {0};
    int w, h;
    double scale;
    if (fscanf(f, "%2s %d %d %lf", magic, &w, &h, &scale) != 4 || fgetc(f) == EOF) {
        snprintf(err, errlen, "%s: not a PFM file (bad header)", path);
        goto bad;
    }
    if (strcmp(magic, "PF") != 0) {
        snprintf(err, errlen, "%s: not a 3-channel PFM file (magic '%s', want 'PF')", path, magic);
        goto bad;
    }
    if (w != h || w < 5 || w > 1025 || scale == 0) {
        snprintf(err, errlen, "%s: %dx%d image with scale %g: a geometry image is square, 5..1025",
                 path, w, h, scale);
        goto bad;
    }
    size_t cells = (size_t)w * h * 3;
    g->xyz = malloc(cells * sizeof(float));
    if (!g->xyz) {
        snprintf(err, errlen, "%s: out of memory", path);
        goto bad;
    }
    /* PFM rows run bottom to top */
    for (int y = h - 1; y >= 0; y--)
        if (fread(g->xyz + (size_t)y * w * 3, sizeof(float), (size_t)w * 3, f) != (size_t)w * 3) {
            snprintf(err, errlen, "%s: truncated PFM data", path);
            goto bad;
        }
    if ((scale < 0) != host_little_endian())
        swap32(g->xyz, cells);
    fclose(f);
    g->n = w;
    return 0;
bad:
    fclose(f);
    free(g->xyz);
    g->xyz = NULL;
    return -1;
}

int gim_write_pfm(const char *path, const gim *g, char *err, size_t errlen)
{
    FILE *f = cli_create(path, err, errlen);
    if (!f)
        return -1;
    int ok = fprintf(f, "PF\n%d %d\n%s\n", g->n, g->n, host_little_endian() ? "-1.0" : "1.0") > 0;
    for (int y = g->n - 1; ok && y >= 0; y--)
        ok = fwrite(g->xyz + (size_t)y * g->n * 3, sizeof(float), (size_t)g->n * 3, f) ==
             (size_t)g->n * 3;
    return cli_close_written(f, ok, path, err, errlen);
}

void gim_free(gim *g)
{
    free(g->xyz);
    g->xyz = NULL;
    g->n = 0;
}
