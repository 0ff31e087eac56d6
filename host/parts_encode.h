/*
 * parts_encode.h - a mesh of several parts, or with holes, to a file of
 * version 4 parts (docs/FORMAT.md, 6): each part, its holes closed
 * (sgi_mesh_parts), coded as a closed shape (mesh_encode.h), the samples of
 * its holes in a mask (hole_mask.h).
 *
 * The budget is shared out by area over a floor per part, every part kept
 * however small; a small part gets a small grid.  Each part's share is what
 * it is given plus what the parts before it left unused.
 */
#ifndef SGI_PARTS_ENCODE_H
#define SGI_PARTS_ENCODE_H

#include <stddef.h>
#include <stdint.h>

#include "mesh_encode.h"

/* the least a part's share may be: its header, a layer table and the
 * coarsest levels (bones' 26 closed parts at 3 KB measured 56.62 dB with
 * this floor, 55.50 with 96, where 12 of them sat); with holes, its mask
 * too (on 65 x 65, boeing's parts of 12 to 55 faces with a hole or two
 * asked 104 to 109 bytes) */
#define SGI_PART_MIN_BYTES 72
#define SGI_PART_HOLES_MIN_BYTES 112
/* a part of SGI_FEW_FACES faces or fewer is coded under 65 x 65
 * (sgi_part_grid), its header and coarsest levels in less: 13 of boeing's
 * quads coded at 80 bytes each with their holes, not at 60 (its floor
 * assumes the file's largest grid is 65 or more, as sgi-encode's is) */
#define SGI_FEW_FACES 16
#define SGI_SMALL_PART_MIN_BYTES 64
#define SGI_SMALL_PART_MASK_MIN_BYTES 16 /* more for its mask */
/* a part's share from which it gets the file's whole grid: a part of few
 * faces sampled by its faces alone stays near the remesh's own error on its
 * facets (nefertiti, 562 faces, one hole: 129 x 129 at 12 KB 75.41 dB, 513
 * x 513 81.74; patch-20 73.51 -> 84.45); from 1000 bytes the shapes of 1.5
 * KB moved both ways (mannequin-devil -0.43 dB, blobby_3cc's parts at 3 KB
 * +0.66) */
#define SGI_FULL_GRID_BYTES 2000

/* how each part is coded: sgi_encode_mesh's arguments */
typedef struct {
    sgi_gim_options gim;     /* its size: the largest grid a part gets */
    sgi_encode_params code;  /* its max_bytes: the whole file's */
    const sgi_param_options *params;
    int nparams;
    const sgi_param_options *limb; /* or NULL */
    int rotations, passes;
} sgi_mesh_settings;

typedef struct {
    int faces, holes;  /* the part's own faces, its holes */
    int grid;          /* samples per side of its image */
    size_t share;      /* its share of the budget */
    size_t bytes;      /* its part stream, mask and all */
    size_t mask_bytes; /* the mask's */
    int mask_grid;     /* its samples per side */
    int loops;         /* boundary loops of its grid once masked */
    double psnr;       /* its stream against its own faces, holes dropped, as the encoder measured it */
    double rms;        /* its decode, holes dropped, against its own faces (no patch), for a shape
                          of several parts; -1 unmeasured */
} sgi_part_report;

/* The grid of a part of `faces` faces and a share of `share` bytes, at
 * most `largest` samples a side: `largest` itself from a share of
 * SGI_FULL_GRID_BYTES up, whatever the faces; under it some 32 of the
 * image's triangles a face from 65 x 65 up, and for a part of
 * SGI_FEW_FACES faces or fewer (boeing's quads and boxes) 17 x 17 or 33 x
 * 33, with 128 a face; 129 at most for a share under 600 bytes, 257 under
 * SGI_FULL_GRID_BYTES. */
int sgi_part_grid(int faces, size_t share, int largest);

/* Encode the np parts into one file (*out, malloc'd, *len bytes) of at
 * most s->code.max_bytes; rep[np] says how.  Returns 0, or -1 with err. */
int sgi_encode_parts(const sgi_mesh_part *parts, int np, const sgi_mesh_settings *s,
                     uint8_t **out, size_t *len, sgi_part_report *rep, char *err, size_t errlen);

#endif
