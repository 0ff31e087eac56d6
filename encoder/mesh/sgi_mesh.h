/*
 * sgi_mesh.h - the mesh layer: reading, validating and simplifying
 * triangle meshes.  Implemented in C++ on OpenMesh (mesh_io.cc, pm.cc);
 * this C interface is all the rest of the encoder sees.
 */
#ifndef SGI_MESH_H
#define SGI_MESH_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
    int nv, nf;
    double *v; /* nv xyz */
    int *f;    /* nf vertex triples */
} sgi_trimesh;

/* Read OFF, OBJ, PLY (ASCII or binary) or STL (duplicate vertices welded),
 * triangulate, and check that the surface is one closed, connected,
 * manifold genus-0 triangle mesh with finite coordinates and no degenerate
 * face.  Returns 0, or -1 with every problem found described in err.
 * Unreferenced vertices are dropped; *dropped (if not NULL) says how many. */
int sgi_mesh_load(const char *path, sgi_trimesh *m, int *dropped, char *err, size_t errlen);

/* The same checks but those of the whole: the mesh may have several parts
 * and holes (sgi_mesh_parts checks each part). */
int sgi_mesh_load_open(const char *path, sgi_trimesh *m, int *dropped, char *err, size_t errlen);

/* ---- parts and holes -------------------------------------------------- */

/* One connected part of a mesh, its holes closed for the parametrization:
 * a closed genus-0 surface whose first nv_own vertices and nf_own faces are
 * the part's own (in the mesh's order); the rest are the patches, each
 * rings of vertices from its boundary loop inward to a last centre. */
typedef struct {
    sgi_trimesh mesh;
    int nv_own, nf_own;
    int holes;
    int *vertex_of;  /* nv_own: the part's vertex i is the mesh's vertex_of[i] */
    int *centre;     /* holes: a vertex in the middle of each patch */
} sgi_mesh_part;

/* p's own faces, without the patches: a view into p's mesh (not to free) */
static inline sgi_trimesh sgi_part_own(const sgi_mesh_part *p)
{
    sgi_trimesh own = {p->mesh.nv, p->nf_own, p->mesh.v, p->mesh.f};
    return own;
}

/* Split m (checked by sgi_mesh_load_open or sgi_mesh_validate's per-face
 * checks) into its connected parts, largest first, and close the holes of
 * each.  Every part must be genus 0 with boundary loops that do not touch
 * themselves or each other.  Returns the number of parts, *parts malloc'd,
 * or -1 with every problem found in err. */
int sgi_mesh_parts(const sgi_trimesh *m, sgi_mesh_part **parts, char *err, size_t errlen);
void sgi_mesh_parts_free(sgi_mesh_part *parts, int n);

/* Read and triangulate any mesh file without the genus-0 checks (for
 * measuring error against meshes of other tools); coordinates must still
 * be finite.  Returns 0, or -1 with err. */
int sgi_mesh_read_any(const char *path, sgi_trimesh *m, char *err, size_t errlen);

/* Check a mesh given as arrays (the same checks as sgi_mesh_load). */
int sgi_mesh_validate(const sgi_trimesh *m, char *err, size_t errlen);

void sgi_trimesh_free(sgi_trimesh *m);

/* adj[3f+i]: the face across edge (f[3f+i], f[3f+(i+1)%3]) of face f */
int sgi_trimesh_face_adjacency(const sgi_trimesh *m, int *adj);

/* Simplify to about `vertices` vertices by quadric-error half-edge
 * collapses (for comparisons with other codecs).  Returns 0 or -1. */
int sgi_mesh_decimate(const sgi_trimesh *m, int vertices, sgi_trimesh *out, char *err,
                      size_t errlen);

/* ---- progressive mesh ------------------------------------------------- */

typedef struct sgi_pm sgi_pm;

/* A vertex split, the inverse of the half-edge collapse v0 -> v1: v0 comes
 * back between vl and vr. Vertex ids are those of the full mesh. */
typedef struct {
    int v0, v1, vl, vr;
} sgi_vsplit;

/* Simplify by half-edge collapses (quadric priority; any legal collapse
 * where the priority refuses) down to a tetrahedron.  The returned
 * progressive mesh stands at its base: 4 vertices, 4 faces. */
sgi_pm *sgi_pm_build(const sgi_trimesh *m, char *err, size_t errlen);
void sgi_pm_free(sgi_pm *pm);

int sgi_pm_num_splits(const sgi_pm *pm);
sgi_vsplit sgi_pm_split(const sgi_pm *pm, int i); /* i-th, coarse to fine */
void sgi_pm_base(const sgi_pm *pm, int v[4], int faces[12]);

/* Apply the next vertex split; returns its index, or -1 when at full mesh. */
int sgi_pm_refine(sgi_pm *pm);

/* Neighbours of v in the current mesh, counter-clockwise seen from outside
 * (so that (v, ring[i], ring[i+1]) are faces); returns how many (at most
 * max), or -1 if v is not in the current mesh. */
int sgi_pm_ring(const sgi_pm *pm, int v, int *ring, int max);

/* Faces of the current mesh as vertex triples; returns the count. */
int sgi_pm_faces(const sgi_pm *pm, int *f, int max);

#ifdef __cplusplus
}
#endif

#endif
