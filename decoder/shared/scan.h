/*
 * scan.h - the embedded bit-plane order of one packet's coefficients.
 *
 * A packet holds one wavelet level: the low band of the coarsest level
 * (three trees: x, y, z) or the three detail bands of a finer level (nine
 * trees: HL, LH, HH, each with its normal, then its two tangential
 * components).  From the top bit plane down, each plane in two passes over
 * the trees, each tree walked as a quadtree in Morton order (as EBCOT's
 * fractional bit planes, so that a cut inside a plane keeps the bits worth
 * most): pass 0 codes the 2x2 groups of leaves that already hold a
 * significant coefficient (refinements, and significances likely to be
 * 1), pass 1 finds the rest through the quadtree, where a node not yet
 * known to hold a significant coefficient costs one "significant now?"
 * symbol and is skipped if not.  A symbol whose answer is implied (the
 * last of four siblings when the other three said no) is not coded
 * (docs/FORMAT.md, 4.2).
 *
 * During the scan the coefficient buffer holds sign-magnitude values: bit 31
 * the sign, bit 30 a quadtree node flag (each node owns one coefficient to
 * keep its flag in), bits 0..29 the magnitude known so far.  The scan asks a
 * caller-supplied symbol function for every bit, so the same code walks the
 * stream in the encoder (which answers from the true values and codes them)
 * and in the decoder (which answers from the range decoder).  The cursor
 * (sgi_scan_cursor) is all the state: the scan stops between any two
 * symbols and resumes.
 */
#ifndef SGI_SCAN_H
#define SGI_SCAN_H

#include <stdint.h>

#include "contexts.h"

#define SGI_SM_SIGN 0x80000000u
#define SGI_SM_FLAG 0x40000000u
#define SGI_SM_MAG 0x3FFFFFFFu

#define SGI_MAX_TREES 9

/* context layout */
#define SGI_CTX_NODE 0   /* 11 node levels x 2 classes */
#define SGI_CTX_SIG 22   /* 9 neighbourhoods x 2 cross x 2 classes */
#define SGI_CTX_SIGN 58  /* 9 neighbour signs x 2 classes */
#define SGI_CTX_REF 76   /* 2 first/later x 2 neighbours x 2 classes */
#define SGI_NCTX 84

enum { SGI_Q_NODE, SGI_Q_SIG, SGI_Q_SIGN, SGI_Q_REFINE };

typedef struct {
    uint8_t kind;    /* SGI_Q_* */
    uint8_t tree;    /* tree index within the packet */
    uint8_t s;       /* node level (0 = leaf) */
    int8_t plane;    /* bit plane */
    uint32_t morton; /* Morton index of the node's first leaf */
    uint32_t index;  /* buffer index of the leaf's component (leaves only) */
} sgi_question;

/* Answer one question: return the bit, or a negative value to stop. */
typedef int (*sgi_symbol_fn)(void *io, sgi_ctx *ctx, const sgi_question *q);

typedef struct {
    uint16_t w, h;     /* band size in coefficients */
    uint8_t ox, oy;    /* level-grid offset of coefficient (0, 0) */
    uint8_t f;         /* level-grid spacing of coefficients (1 or 2) */
    uint8_t comp;      /* component 0..2 (x, y, z; or X, Y, N in frames) */
    uint8_t root;      /* quadtree height: 2^root >= max(w, h) */
    uint8_t cls;       /* context class: 1 for normal components */
    uint8_t band;      /* SGI_BAND_* */
} sgi_tree;

/* Where a scan stands: all the state of a scan between two symbols, kept
 * apart from its geometry, so that a paused scan resumes from it alone (the
 * decoder keeps one per level while the layers interleave the levels). */
typedef struct {
    int8_t plane;
    uint8_t t;
    uint8_t pass; /* within the plane: 0 the old groups, 1 the rest (scan_walk.h) */
    uint8_t s;
    uint8_t pending_sign;
    uint8_t done;
    uint32_t morton;
    sgi_ctx ctx[SGI_NCTX];
} sgi_scan_cursor;

typedef struct {
    /* where the packet's level grid lies in the buffer */
    int32_t *buf;
    uint32_t n;      /* buffer grid size */
    uint32_t stride; /* level-grid step in buffer samples */
    uint32_t m;      /* level grid size */
    uint8_t ntrees;
    uint8_t nplanes;
    sgi_tree tree[SGI_MAX_TREES]; /* three a band, one per component, in band order */
    sgi_scan_cursor *cur; /* the caller's */
} sgi_scan;

/* Set up the geometry of the scan of level `level` (0 = low band) whose grid
 * is m x m at `stride` in an n x n buffer, coded with nplanes bit planes,
 * walking with the cursor cur (NULL for the geometry alone). */
void sgi_scan_init(sgi_scan *sc, int32_t *buf, uint32_t n, uint32_t stride, uint32_t m,
                   int level, int nplanes, sgi_scan_cursor *cur);

/* Put the cursor at the first symbol, the contexts at their priors. */
void sgi_scan_start(sgi_scan *sc);

/* The walk itself, sgi_scan_walk(sc, fn, io), is in scan_walk.h: inline, so
 * that each side's symbol source is inlined into it. */

/* Buffer index of coefficient (u, v) of a tree. */
static inline uint32_t sgi_scan_index(const sgi_scan *sc, const sgi_tree *tr, uint32_t u,
                                      uint32_t v)
{
    uint32_t x = tr->ox + tr->f * u, y = tr->oy + tr->f * v;
    return ((y * sc->stride) * sc->n + x * sc->stride) * 3u + tr->comp;
}

/* Morton index <-> coordinates (up to 16 bits each). */
static inline uint32_t sgi_morton_part(uint32_t x)
{
    x &= 0xFFFF;
    x = (x | (x << 8)) & 0x00FF00FFu;
    x = (x | (x << 4)) & 0x0F0F0F0Fu;
    x = (x | (x << 2)) & 0x33333333u;
    x = (x | (x << 1)) & 0x55555555u;
    return x;
}

static inline uint32_t sgi_morton_compact(uint32_t x)
{
    x &= 0x55555555u;
    x = (x | (x >> 1)) & 0x33333333u;
    x = (x | (x >> 2)) & 0x0F0F0F0Fu;
    x = (x | (x >> 4)) & 0x00FF00FFu;
    x = (x | (x >> 8)) & 0x0000FFFFu;
    return x;
}

#endif
