/*
 * gim.h - host-side geometry images: PFM files, analytic test shapes,
 * watertight mesh export, and error measures on the samples.
 */
#ifndef SGI_GIM_H
#define SGI_GIM_H

#include <stddef.h>
#include <stdint.h>

#include "sgi_mesh.h"

typedef struct {
    int n;      /* samples per side */
    float *xyz; /* n * n xyz triples, row-major, row 0 at the top */
} gim;

/* Read / write a 3-channel PFM (x, y, z in R, G, B).  Return 0, or -1 with
 * a message in err. */
int gim_read_pfm(const char *path, gim *g, char *err, size_t errlen);
int gim_write_pfm(const char *path, const gim *g, char *err, size_t errlen);
void gim_free(gim *g);

/* A shaded picture of the geometry image (normals from neighbour
 * differences, two antipodal lights), as PNG. */
int gim_write_png(const char *path, const gim *g, char *err, size_t errlen);

/* Any 8-bit RGB picture (w * h * 3 bytes, rows top to bottom) as PNG. */
int gim_write_rgb_png(const char *path, const unsigned char *rgb, int w, int h, char *err,
                      size_t errlen);

/* A mesh flat-shaded with a z-buffer into a W x W RGB picture, looking down
 * -z (front), -x (side) or -y (top); each face takes the mean of its
 * vertices' colours (vcolor: nv * 3 bytes, NULL for a plain grey-blue).
 * Returns 0, or -1 when out of memory. */
typedef enum { GIM_VIEW_FRONT, GIM_VIEW_SIDE, GIM_VIEW_TOP } gim_view;
/* "front", "side" or "top"; -1 for anything else */
int gim_view_from_name(const char *name);
int gim_render(const double *v, int nv, const int *f, int nf, const unsigned char *vcolor,
               gim_view view, int W, unsigned char *img);

/* A colour ramp: blue (t = 0) through cyan, green and yellow to red (1). */
void gim_ramp(double t, unsigned char rgb[3]);

/* Analytic shapes sampled through the octahedral map. */
typedef enum { GIM_SPHERE, GIM_ELLIPSOID, GIM_BLOB, GIM_SUPERQUADRIC, GIM_NSHAPES } gim_shape;
const char *gim_shape_name(gim_shape s);
int gim_shape_from_name(const char *name); /* -1 if unknown */
int gim_make_shape(gim_shape s, int n, gim *g);

/* Unit-sphere point of grid sample (x, y) of an n x n flat-octahedron image. */
void gim_octahedral_dir(int n, int x, int y, double d[3]);

/* Decoded samples (int32 coordinate units) to world floats; a sample in a
 * hole (SGI_HOLE) becomes NaN. */
int gim_from_decoded(const int32_t *v, int n, const uint32_t offset_bits[3], uint32_t scale_bits,
                     gim *g);

/* The n x n image of stream s[0 .. len) (one part, whole or a prefix),
 * decoded at its finest level into world coordinates (NaN in holes).  0,
 * or -1 when it does not decode or out of memory. */
int gim_decode(const uint8_t *s, size_t len, int n, gim *g);

/* Watertight triangle mesh: boundary twins welded, octahedron diagonals;
 * the triangles touching a sample in a hole (NaN) left out, and the
 * samples no triangle uses.  The triangles face outward: an image without
 * holes by its volume, one with holes (whose volume says nothing) as every
 * closed image is, the grid's triangles running against the mesh's own
 * orientation. */
typedef struct {
    int nv, nf;
    float *v; /* nv xyz */
    int *f;   /* nf vertex triples, outward oriented */
} gim_mesh;
int gim_to_mesh(const gim *g, gim_mesh *m);
void gim_mesh_free(gim_mesh *m);
/* The meshes of np images (the parts of one shape) as one mesh.  0, or -1
 * when out of memory. */
int gim_parts_to_mesh(const gim *g, int np, gim_mesh *m);
/* The same mesh in double precision.  0, or -1 when out of memory. */
int gim_to_trimesh(const gim *g, sgi_trimesh *t);
/* m in double precision: its faces copied, its vertices widened.  0, or
 * -1 when out of memory (t empty). */
int gim_mesh_to_trimesh(const gim_mesh *m, sgi_trimesh *t);
/* Write by extension: .ply (binary), .obj, .off.  -1 with err on failure. */
int gim_mesh_write(const char *path, const gim_mesh *m, char *err, size_t errlen);
/* The geometry image itself (.pfm) or its mesh (.ply .obj .off), by extension. */
int gim_write_output(const char *path, const gim *g, char *err, size_t errlen);

/* Errors on the samples: RMS distance, and PSNR against the bbox diagonal
 * of the reference. b is compared at every `stride`-th sample of a. */
double gim_bbox_diagonal(const gim *g);
double gim_rms_error(const gim *a, const gim *b, int stride);
double gim_psnr(const gim *ref, const gim *b, int stride);

#endif
