/* sgi-render - a quick look at a mesh: flat-shaded, orthographic, PNG. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "gim.h"
#include "sgi_mesh.h"

static void usage(FILE *f)
{
    fprintf(f, "usage: sgi-render MESH OUT.png [--size N] [--view front|side|top]\n"
               "Renders a mesh (OFF, OBJ, PLY, STL) flat-shaded with a z-buffer, looking\n"
               "down -z (front), -x (side) or -y (top); default 512 pixels.\n"
               "exit status: 0 ok, 1 failure, 2 usage error\n");
}

int main(int argc, char **argv)
{
    const char *in = NULL, *out = NULL;
    long W = 512;
    gim_view view = GIM_VIEW_FRONT;
    for (int i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "-h") || !strcmp(argv[i], "--help")) {
            usage(stdout);
            return CLI_OK;
        } else if (!strcmp(argv[i], "--size") && i + 1 < argc) {
            if ((W = cli_parse_count(argv[++i], 8192)) < 16) {
                fprintf(stderr, "sgi-render: --size takes 16..8192\n");
                return CLI_USAGE;
            }
        } else if (!strcmp(argv[i], "--view") && i + 1 < argc) {
            int v = gim_view_from_name(argv[++i]);
            if (v < 0) {
                fprintf(stderr, "sgi-render: --view is front, side or top, not '%s'\n", argv[i]);
                return CLI_USAGE;
            }
            view = (gim_view)v;
        } else if (cli_two_paths(argv[i], &in, &out)) {
            continue;
        } else {
            usage(stderr);
            return CLI_USAGE;
        }
    }
    int bad = cli_need_in_out("sgi-render", in, out, usage);
    if (bad)
        return bad;
    sgi_trimesh m;
    char err[1024];
    if (sgi_mesh_read_any(in, &m, err, sizeof err) < 0) {
        fprintf(stderr, "sgi-render: %s\n", err);
        return CLI_FAIL;
    }
    unsigned char *img = malloc((size_t)W * W * 3);
    int rc = img ? gim_render(m.v, m.nv, m.f, m.nf, NULL, view, (int)W, img) : -1;
    sgi_trimesh_free(&m);
    if (rc < 0) {
        fprintf(stderr, "sgi-render: out of memory\n");
        free(img);
        return CLI_FAIL;
    }
    rc = gim_write_rgb_png(out, img, (int)W, (int)W, err, sizeof err);
    free(img);
    if (rc < 0) {
        fprintf(stderr, "sgi-render: %s\n", err);
        return CLI_FAIL;
    }
    return CLI_OK;
}
