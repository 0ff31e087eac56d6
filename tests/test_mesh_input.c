/* test_mesh_input - reading and validating meshes: every bad-input class
 * gets its own precise message; the formats read and weld as they should. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "helpers.h"
#include "sgi_mesh.h"

static const char *meshes(void)
{
    const char *d = getenv("SGI_MESHES");
    return d ? d : "meshes";
}

static char path[512];

static const char *write_file(const char *name, const char *text)
{
    snprintf(path, sizeof path, "%s", th_tmp(name));
    FILE *f = fopen(path, "wb");
    fputs(text, f);
    fclose(f);
    return path;
}

/* load and expect failure whose message contains `what` */
static void refused(const char *file, const char *what)
{
    sgi_trimesh m;
    char err[1024];
    int rc = sgi_mesh_load(file, &m, NULL, err, sizeof err);
    if (rc == 0 || !strstr(err, what))
        fail_msg("%s: rc %d, message '%s', wanted '%s'", file, rc, rc ? err : "", what);
}

static void accepted(const char *file, int nv, int nf)
{
    sgi_trimesh m;
    char err[1024];
    if (sgi_mesh_load(file, &m, NULL, err, sizeof err) != 0)
        fail_msg("%s: %s", file, err);
    assert_int_equal(m.nv, nv);
    assert_int_equal(m.nf, nf);
    sgi_trimesh_free(&m);
}

#define TETRA_V "0 0 0\n1 0 0\n0 1 0\n0 0 1\n"
#define TETRA_F "3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n"

/* a binary PLY tetrahedron, with vertex 1's z replaced by `z1` */
static const char *tetra_ply(const char *name, float z1)
{
    snprintf(path, sizeof path, "%s", th_tmp(name));
    FILE *f = fopen(path, "wb");
    fputs("ply\nformat binary_little_endian 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
          "property float z\nelement face 4\nproperty list uchar int vertex_indices\nend_header\n", f);
    float v[12] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1};
    v[5] = z1;
    int faces[4][3] = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
    fwrite(v, 4, 12, f);
    for (int i = 0; i < 4; i++) {
        unsigned char three = 3;
        fwrite(&three, 1, 1, f);
        fwrite(faces[i], 4, 3, f);
    }
    fclose(f);
    return path;
}

static void good_formats(void **state)
{
    (void)state;
    accepted(write_file("tetra.off", "OFF\n4 4 0\n" TETRA_V TETRA_F), 4, 4);
    /* quads are triangulated */
    accepted(write_file("cube.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\n"
                                    "f 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 2 3 7 6\nf 3 4 8 7\nf 4 1 5 8\n"),
             8, 12);
    /* STL lists each facet's corners: they are welded */
    accepted(write_file("tetra.stl",
                        "solid t\n"
                        "facet normal 0 0 -1\nouter loop\nvertex 0 0 0\nvertex 0 1 0\nvertex 1 0 0\nendloop\nendfacet\n"
                        "facet normal 0 -1 0\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 0 1\nendloop\nendfacet\n"
                        "facet normal -1 0 0\nouter loop\nvertex 0 0 0\nvertex 0 0 1\nvertex 0 1 0\nendloop\nendfacet\n"
                        "facet normal 1 1 1\nouter loop\nvertex 1 0 0\nvertex 0 1 0\nvertex 0 0 1\nendloop\nendfacet\n"
                        "endsolid t\n"),
             4, 4);
    /* comments anywhere, and the counts on the keyword's line */
    accepted(write_file("comments.off", "# a tetrahedron\nOFF\n# counts next\n4 4 0 # v f e\n0 0 0\n1 0 0 # x\n"
                                        "\n0 1 0\n0 0 1\n# the faces\n" TETRA_F "# end\n\n"),
             4, 4);
    accepted(write_file("oneline.off", "OFF 4 4 0\n" TETRA_V TETRA_F), 4, 4);
    accepted(write_file("oneline_c.off", "OFF 4 4 0 # counts\n" TETRA_V TETRA_F), 4, 4);
    /* binary PLY */
    accepted(tetra_ply("tetra.ply", 0), 4, 4);
    /* a vertex no face uses is dropped, and counted */
    sgi_trimesh m;
    char err[1024];
    int dropped = -1;
    assert_int_equal(sgi_mesh_load(write_file("isolated.off", "OFF\n5 4 0\n" TETRA_V "5 5 5\n" TETRA_F), &m,
                                   &dropped, err, sizeof err),
                     0);
    assert_int_equal(m.nv, 4);
    assert_int_equal(dropped, 1);
    sgi_trimesh_free(&m);
}

static void bad_inputs(void **state)
{
    (void)state;
    refused(th_tmp("does_not_exist.off"), "No such file");
    refused(write_file("empty.off", ""), "empty file");
    refused(write_file("garbage.off", "this is not a mesh\n"), "not an OFF file");
    refused(write_file("mesh.xyz", "1 2 3\n"), "unknown mesh format");
    refused(write_file("novert.off", "OFF\n0 0 0\n"), "empty");
    refused(write_file("open.off", "OFF\n4 3 0\n" TETRA_V "3 0 2 1\n3 0 1 3\n3 0 3 2\n"),
            "1 boundary loop");
    refused(write_file("two.off", "OFF\n8 8 0\n" TETRA_V "5 0 0\n6 0 0\n5 1 0\n5 0 1\n" TETRA_F
                                  "3 4 6 5\n3 4 5 7\n3 4 7 6\n3 5 6 7\n"),
            "2 connected components");
    /* a fin: a third face on an edge of a closed tetrahedron */
    refused(write_file("fin.off", "OFF\n5 5 0\n" TETRA_V "1 1 1\n" TETRA_F "3 0 1 4\n"),
            "non-manifold");
    /* two tetrahedra sharing only a vertex */
    refused(write_file("bowtie.off", "OFF\n7 8 0\n" TETRA_V "-1 0 0\n0 -1 0\n0 0 -1\n" TETRA_F
                                     "3 0 4 5\n3 0 5 6\n3 0 6 4\n3 4 6 5\n"),
            "non-manifold");
    /* a closed surface with one face on a straight line */
    refused(write_file("flat.off", "OFF\n4 4 0\n0 0 0\n1 0 0\n2 0 0\n0 1 1\n"
                                   "3 0 1 2\n3 0 3 1\n3 1 3 2\n3 2 3 0\n"),
            "1 zero-area faces");
    /* every vertex in one point: no extent to measure an area against */
    refused(write_file("point.off", "OFF\n4 4 0\n1 1 1\n1 1 1\n1 1 1\n1 1 1\n" TETRA_F), "4 zero-area faces");
    refused(tetra_ply("nan.ply", 0.0f / 0.0f), "NaN");
    refused(tetra_ply("inf.ply", 1.0f / 0.0f), "infinite");
    /* text coordinates that are not finite numbers, named with their vertex */
    const char *bad_coords[] = {"inf", "-inf", "nan", "1e39", "x"};
    for (size_t i = 0; i < sizeof bad_coords / sizeof *bad_coords; i++) {
        char text[256], want[64];
        snprintf(text, sizeof text, "OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 %s 1\n" TETRA_F, bad_coords[i]);
        snprintf(want, sizeof want, "vertex 3 has the coordinate '%s'", bad_coords[i]);
        refused(write_file("coord.off", text), want);
    }
    refused(write_file("coord.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 inf\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n"),
            "vertex 3 has the coordinate 'inf'");
    /* a face index past the vertex list */
    refused(write_file("index.off", "OFF\n4 4 0\n" TETRA_V "3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 9\n"),
            "face 3 (line 10) refers to vertex '9'; the header declares 4 vertices");
    refused(write_file("repeat.off", "OFF\n4 4 0\n" TETRA_V "3 0 2 1\n3 0 1 3\n3 0 3 3\n3 1 2 3\n"),
            "repeated vertex");
    /* what a header declares, against what the file holds (issue 37):
     * refused before anything is allocated for it */
    refused(write_file("neg.off", "OFF\n-4 4 0\n" TETRA_V TETRA_F), "negative count (-4 vertices");
    refused(write_file("negf.off", "OFF\n4 -4 0\n" TETRA_V TETRA_F), "negative count (4 vertices, -4 faces)");
    refused(write_file("bigv.off", "OFF\n2000000000 4 0\n" TETRA_V TETRA_F), "which need 12000000032 bytes or more");
    refused(write_file("bigf.off", "OFF\n4 2000000000 0\n" TETRA_V TETRA_F), "which need 16000000024 bytes or more");
    refused(write_file("counts.off", "OFF\nfour 4 0\n" TETRA_V TETRA_F), "counts are not");
    refused(write_file("nocounts.off", "OFF\n# only a comment\n"), "ends before its counts");
    refused(write_file("extra.off", "OFF\n4 3 0\n" TETRA_V TETRA_F),
            "line 10 comes after the 4 vertices and 3 faces the OFF header declares");
    refused(write_file("short.off", "OFF\n4 4 0\n" TETRA_V "3 0 2 1\n3 0 1 3\n3 0 3 2\n"),
            "declares 4 vertices and 4 faces; the file holds 4 and 3");
    /* a face line reads as the missing vertex, and a face is then missing */
    refused(write_file("fewv.off", "OFF\n5 4 0\n" TETRA_V TETRA_F), "declares 5 vertices and 4 faces; the file holds 5 and 3");
    refused(write_file("corners.off", "OFF\n4 4 0\n" TETRA_V "2 0 2\n3 0 1 3\n3 0 3 2\n3 1 2 3\n"),
            "line 7 should be face 0");
    refused(write_file("negidx.off", "OFF\n4 4 0\n" TETRA_V "3 0 -2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n"),
            "face 0 (line 7) refers to vertex '-2'");
    refused(write_file("bigv.ply", "ply\nformat ascii 1.0\nelement vertex 2000000000\nproperty float x\n"
                                   "end_header\n0\n"),
            "does not declare a count from 0 to");
    refused(write_file("negv.ply", "ply\nformat ascii 1.0\nelement vertex -4\nproperty float x\nend_header\n0\n"),
            "'element vertex -4' does not declare a count");
    refused(write_file("bigf.ply", "ply\nformat binary_little_endian 1.0\nelement vertex 4\nproperty float x\n"
                                   "property float y\nproperty float z\nelement face 100000000\n"
                                   "property list uchar int vertex_indices\nend_header\n"),
            "declares 4 vertices and 100000000 faces, which need 100000048 bytes or more after it; the file has 0");
    refused(write_file("noend.ply", "ply\nformat ascii 1.0\nelement vertex 4\n"), "no end_header");
    /* a binary STL's triangle count, against its size */
    {
        unsigned char stl[84 + 50] = {0};
        stl[80] = 0x40, stl[83] = 0x7f; /* about 2.1e9 triangles */
        snprintf(path, sizeof path, "%s", th_tmp("big.stl"));
        FILE *f = fopen(path, "wb");
        fwrite(stl, 1, sizeof stl, f);
        fclose(f);
        refused(path, "a binary STL of 2130706496 triangles has 106535324884 bytes; the file has 134");
    }
    /* a device or a directory has no size to hold counts against */
    refused("/dev/zero", "not a regular file");
    refused(th_tmp(""), "not a regular file");
    /* the real meshes the issue names */
    char p[512];
    snprintf(p, sizeof p, "%s/elephant.off", meshes());
    refused(p, "genus 3");
    snprintf(p, sizeof p, "%s/head.off", meshes());
    refused(p, "boundary loops");
}

/* A mesh given as arrays gets the same checks: an index past either end
 * of the vertex list, each corner of a face in turn, is refused. */
static void arrays_checked(void **state)
{
    (void)state;
    double v[12] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1};
    int good[12] = {0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3}, f[12];
    sgi_trimesh m = {4, 4, v, f};
    char err[512];
    memcpy(f, good, sizeof f);
    assert_int_equal(sgi_mesh_validate(&m, err, sizeof err), 0);
    const int bad[] = {-1, 4, 1000000, -2147483647 - 1};
    for (int c = 0; c < 12; c++)
        for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
            memcpy(f, good, sizeof f);
            f[c] = bad[i];
            if (sgi_mesh_validate(&m, err, sizeof err) == 0 || !strstr(err, "refers to a vertex that does not exist"))
                fail_msg("corner %d = %d: '%s'", c, bad[i], err);
        }
    sgi_trimesh empty = {0, 0, v, f};
    assert_int_equal(sgi_mesh_validate(&empty, err, sizeof err), -1);
    assert_non_null(strstr(err, "empty"));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(good_formats),
        cmocka_unit_test(bad_inputs),
        cmocka_unit_test(arrays_checked),
    };
    return cmocka_run_group_tests_name("mesh input", tests, NULL, NULL);
}
