/*
 * scan_walk.h - the walk of scan.h's bit-plane order, as an inline function
 * that each side instantiates with its own symbol source (the decoder with
 * its range decoder, the encoder with the coder that answers from the true
 * values).  Inlined, the source costs no call per symbol, and the cursor
 * and the tree's geometry live in registers while the walk runs; the
 * cursor is written back whenever the walk stops.
 */
#ifndef SGI_SCAN_WALK_H
#define SGI_SCAN_WALK_H

#include "scan.h"

#include "inline.h"
#include "sgi_grid.h"


/* A tree's geometry, as the walk needs it: a coefficient's buffer index is
 * base + u du + v dv */
typedef struct {
    int32_t *buf;
    uint32_t base, du, dv, w, h;
    unsigned root, cls;
} sgi_walk_tree;

SGI_ALWAYS_INLINE void sgi_walk_tree_load(const sgi_scan *sc, const sgi_tree *tr, sgi_walk_tree *g)
{
    g->buf = sc->buf;
    g->base = sgi_scan_index(sc, tr, 0, 0);
    g->du = tr->f * sc->stride * 3u;
    g->dv = tr->f * sc->stride * sc->n * 3u;
    g->w = tr->w;
    g->h = tr->h;
    g->root = tr->root;
    g->cls = tr->cls;
}

#define SGI_WALK_SIG(p) (((uint32_t)(p) & SGI_SM_MAG) != 0)

/* Whether (u, v) lies off the band's edges: all eight neighbours exist. */
SGI_ALWAYS_INLINE int sgi_walk_inside(const sgi_walk_tree *g, uint32_t u, uint32_t v)
{
    return u - 1u < g->w - 2u && v - 1u < g->h - 2u;
}

/* significant 4-neighbours in the band, and (in *diag) diagonal ones */
SGI_ALWAYS_INLINE unsigned sgi_walk_neighbours(const sgi_walk_tree *g, uint32_t u, uint32_t v,
                                             int inside, const int32_t *c, unsigned *diag)
{
    int32_t du = (int32_t)g->du, dv = (int32_t)g->dv;
    if (inside) { /* no edge to check */
        const int32_t *up = c - dv, *dn = c + dv;
        *diag = SGI_WALK_SIG(up[-du]) + SGI_WALK_SIG(up[du]) + SGI_WALK_SIG(dn[-du]) +
                SGI_WALK_SIG(dn[du]);
        return SGI_WALK_SIG(c[-du]) + SGI_WALK_SIG(c[du]) + SGI_WALK_SIG(*up) + SGI_WALK_SIG(*dn);
    }
    int l = u > 0, r = u + 1 < g->w;
    unsigned hv = 0, d = 0;
    if (l)
        hv += SGI_WALK_SIG(c[-du]);
    if (r)
        hv += SGI_WALK_SIG(c[du]);
    if (v > 0) {
        hv += SGI_WALK_SIG(c[-dv]);
        if (l)
            d += SGI_WALK_SIG(c[-dv - du]);
        if (r)
            d += SGI_WALK_SIG(c[-dv + du]);
    }
    if (v + 1 < g->h) {
        hv += SGI_WALK_SIG(c[dv]);
        if (l)
            d += SGI_WALK_SIG(c[dv - du]);
        if (r)
            d += SGI_WALK_SIG(c[dv + du]);
    }
    *diag = d;
    return hv;
}

/* whether any of the eight neighbours is significant (one OR of their
 * words inside the band, where that is all the refinement context asks) */
SGI_ALWAYS_INLINE unsigned sgi_walk_any_neighbour(const sgi_walk_tree *g, uint32_t u, uint32_t v,
                                                int inside, const int32_t *c)
{
    if (inside) {
        int32_t du = (int32_t)g->du, dv = (int32_t)g->dv;
        const int32_t *up = c - dv, *dn = c + dv;
        uint32_t any = (uint32_t)(up[-du] | up[0] | up[du] | c[-du] | c[du] | dn[-du] | dn[0] |
                                  dn[du]);
        return (any & SGI_SM_MAG) != 0;
    }
    unsigned d, hv = sgi_walk_neighbours(g, u, v, 0, c, &d);
    return hv + d > 0;
}

/* -1, 0 or +1: the sign known so far of the coefficient at c (without a
 * branch: the signs of the neighbours are as good as random) */
SGI_ALWAYS_INLINE int sgi_walk_sign(const int32_t *c)
{
    uint32_t x = (uint32_t)*c;
    int sig = SGI_WALK_SIG(x);
    return sig - 2 * (sig & (int)(x >> 31));
}

SGI_ALWAYS_INLINE unsigned sgi_walk_sig_context(const sgi_walk_tree *g, uint32_t u, uint32_t v,
                                              int inside, const int32_t *c, unsigned comp)
{
    unsigned d, hv = sgi_walk_neighbours(g, u, v, inside, c, &d);
    unsigned nb = (hv > 2 ? 2 : hv) * 3 + (d > 2 ? 2 : d);
    /* the other two components of the sample: this one has no magnitude
     * yet (it is asked its significance), so all three may be ORed */
    const int32_t *xyz = c - comp;
    unsigned cross = SGI_WALK_SIG(xyz[0] | xyz[1] | xyz[2]);
    return SGI_CTX_SIG + (nb * 2 + cross) * 2 + g->cls;
}

SGI_ALWAYS_INLINE unsigned sgi_walk_sign_context(const sgi_walk_tree *g, uint32_t u, uint32_t v,
                                               const int32_t *c)
{
    int l = u > 0 ? sgi_walk_sign(c - g->du) : 0;
    int up = v > 0 ? sgi_walk_sign(c - g->dv) : 0;
    return SGI_CTX_SIGN + (unsigned)((l + 1) * 3 + (up + 1)) * 2 + g->cls;
}

SGI_ALWAYS_INLINE unsigned sgi_walk_refine_context(const sgi_walk_tree *g, uint32_t u, uint32_t v,
                                                 int inside, const int32_t *c, uint32_t mag,
                                                 int plane)
{
    unsigned first = (mag >> (plane + 2)) == 0;
    return SGI_CTX_REF + (first * 2 + sgi_walk_any_neighbour(g, u, v, inside, c)) * 2 + g->cls;
}

/* Whether the 2x2 group of leaves holding (u, v) has a coefficient that was
 * significant before plane `plane` (its magnitude has a bit above it): an
 * old group.  A plane codes the old groups first (pass 0: the refinements
 * and the likeliest significances), then the rest through the quadtree
 * (pass 1).  No coefficient becomes old during a plane, so both passes,
 * and a walk resumed inside either, agree on it.  (A group with a flag is
 * old exactly when its flag was set at an earlier plane, which is how the
 * walk tells it where it arrives at the group's node.) */
SGI_ALWAYS_INLINE int sgi_walk_group_old(const sgi_walk_tree *g, uint32_t u, uint32_t v, int plane)
{
    uint32_t u0 = u & ~1u, v0 = v & ~1u;
    const int32_t *c = g->buf + g->base + u0 * g->du + v0 * g->dv;
    uint32_t any = (uint32_t)c[0];
    int r = u0 + 1 < g->w, d = v0 + 1 < g->h;
    if (r)
        any |= (uint32_t)c[g->du];
    if (d)
        any |= (uint32_t)c[g->dv];
    if (r && d)
        any |= (uint32_t)c[g->du + g->dv];
    return ((any & SGI_SM_MAG) >> (plane + 1)) != 0;
}

/* The walk's position: the node's Morton index, level and first leaf */
typedef struct {
    uint32_t morton, u, v;
    unsigned s;
} sgi_walk_pos;

/* A node keeps its flag in its top-right child's first coefficient, else
 * its bottom-left one's (distinct for all nodes); a node with neither
 * inside the band has no flag and is always entered. */
#define SGI_WALK_NO_FLAG 0xFFFFFFFFu
SGI_ALWAYS_INLINE uint32_t sgi_walk_flag_at(const sgi_walk_tree *g, uint32_t u, uint32_t v,
                                           unsigned s)
{
    uint32_t half = 1u << (s - 1);
    if (u + half < g->w)
        return g->base + (u + half) * g->du + v * g->dv;
    if (v + half < g->h)
        return g->base + u * g->du + (v + half) * g->dv;
    return SGI_WALK_NO_FLAG;
}

/* Whether the node at p is the last of its parent's four and the other
 * three are not flagged.  In pass 1 the parent holds a coefficient
 * significant at this plane (it was flagged in this pass, or earlier with
 * a flagged child already), so then that node is flagged without a symbol.
 * The three lie up and left of it, inside the band, each with a flag. */
SGI_ALWAYS_INLINE int sgi_walk_node_is_known(const sgi_walk_tree *g, const sgi_walk_pos *p)
{
    if (p->s >= g->root || ((p->morton >> (2u * p->s)) & 3u) != 3u)
        return 0;
    uint32_t h = 1u << p->s, u = p->u, v = p->v;
    uint32_t any = (uint32_t)g->buf[sgi_walk_flag_at(g, u - h, v - h, p->s)] |
                   (uint32_t)g->buf[sgi_walk_flag_at(g, u, v - h, p->s)] |
                   (uint32_t)g->buf[sgi_walk_flag_at(g, u - h, v, p->s)];
    return !(any & SGI_SM_FLAG);
}

/* Past the subtree at p to the next node in pre-order: the Morton index
 * steps by 4^s, its base-4 digits carry upwards; the next node's level is
 * where the carry stops (capped at the root).  (u, v) follow digit by
 * digit, so that they need no Morton decoding. */
SGI_ALWAYS_INLINE void sgi_walk_skip(sgi_walk_pos *p, unsigned root)
{
    unsigned k = p->s;
    p->morton += 1u << (2u * k);
    for (; k < root; k++) {
        /* digit (u, v) + 1: u flips, v flips where u was 1, carry from 3 */
        uint32_t b = 1u << k, ub = p->u & b, vb = p->v & b;
        p->u ^= b;
        p->v ^= ub;
        if (!(ub & vb))
            break;
    }
    p->s = k;
}

/* Whether the leaf at (u, v), c, is the last of its 2x2 group and the
 * other three are insignificant.  Every group pass 1 codes was just found
 * to hold a coefficient significant at this plane (a group found at an
 * earlier plane is old, and pass 1 leaves it alone), so that leaf is
 * significant without a symbol. */
SGI_ALWAYS_INLINE int sgi_walk_last_is_known(const sgi_walk_tree *g, uint32_t u, uint32_t v,
                                            const int32_t *c)
{
    if (!(u & v & 1u))
        return 0;
    int32_t du = (int32_t)g->du, dv = (int32_t)g->dv;
    return (((uint32_t)c[-du] | (uint32_t)c[-dv] | (uint32_t)c[-du - dv]) & SGI_SM_MAG) == 0;
}

/* One leaf at (u, v): its refinement bit, or its significance and then its
 * sign; 0 when done with it, -1 when fn stopped (*pending then says
 * whether between significance and sign).  q->s and q->morton are the
 * caller's to set. */
SGI_SPEED_INLINE int sgi_walk_leaf(const sgi_scan *sc, const sgi_tree *tr, const sgi_walk_tree *g,
                                    uint32_t u, uint32_t v, int plane, unsigned pass, int *pending,
                                    sgi_ctx *ctx, sgi_symbol_fn fn, void *io, sgi_question *q)
{
    int inside = sgi_walk_inside(g, u, v);
    /* boundary copies lie on the band's edges */
    if (!inside && sgi_grid_is_copy((int)sc->m, tr->ox + tr->f * (int)u, tr->oy + tr->f * (int)v))
        return 0;
    uint32_t idx = g->base + u * g->du + v * g->dv;
    int32_t *c = g->buf + idx;
    uint32_t x = (uint32_t)*c, mag = x & SGI_SM_MAG;
    int bit;
    q->index = idx;
    if (mag) {
        q->kind = SGI_Q_REFINE;
        bit = fn(io, &ctx[sgi_walk_refine_context(g, u, v, inside, c, mag, plane)], q);
        if (bit < 0)
            return -1;
        *c = (int32_t)(x | ((uint32_t)bit << plane)); /* no branch: the bit is as good as random */
        return 0;
    }
    if (!*pending && !(pass && sgi_walk_last_is_known(g, u, v, c))) {
        q->kind = SGI_Q_SIG;
        bit = fn(io, &ctx[sgi_walk_sig_context(g, u, v, inside, c, tr->comp)], q);
        if (bit <= 0)
            return bit;
        *pending = 1; /* a stop before the sign resumes here */
    }
    q->kind = SGI_Q_SIGN;
    bit = fn(io, &ctx[sgi_walk_sign_context(g, u, v, c)], q);
    if (bit < 0)
        return -1;
    *c = (int32_t)((x & SGI_SM_FLAG) | (bit ? SGI_SM_SIGN : 0) | (1u << plane));
    *pending = 0;
    return 0;
}

/* The four leaves of the group whose first leaf is (u0, v0), Morton index
 * m, all inside the band; 0 when done, -1 when fn stopped, with *p at the
 * leaf where the walk then stands. */
SGI_ALWAYS_INLINE int sgi_walk_group(const sgi_scan *sc, const sgi_tree *tr, const sgi_walk_tree *g,
                                     sgi_walk_pos *p, uint32_t m, uint32_t u0, uint32_t v0,
                                     int plane, unsigned pass, int *pending, sgi_ctx *ctx,
                                     sgi_symbol_fn fn, void *io, sgi_question *q)
{
    q->s = 0;
    for (unsigned j = 0; j < 4; j++) {
        q->morton = m + j;
        uint32_t u = u0 + (j & 1u), v = v0 + (j >> 1);
        if (sgi_walk_leaf(sc, tr, g, u, v, plane, pass, pending, ctx, fn, io, q) < 0) {
            p->morton = m + j;
            p->u = u;
            p->v = v;
            p->s = 0;
            return -1;
        }
    }
    return 0;
}

/* The four groups of the height-2 node at p, which lies inside the band,
 * in one loop instead of four turns of the walk's (the same symbols in the
 * same order as the walk's own steps would ask).  Returns 0 when done with
 * them, -1 when fn stopped, with p where the walk then stands (a group's
 * node, or a leaf). */
SGI_SPEED_INLINE int sgi_walk_four_groups(const sgi_scan *sc, const sgi_tree *tr,
                                          const sgi_walk_tree *g, sgi_walk_pos *p, int plane,
                                          unsigned pass, int *pending, sgi_ctx *ctx,
                                          sgi_symbol_fn fn, void *io, sgi_question *q)
{
    uint32_t u0 = p->u, v0 = p->v, flagged = 0;
    for (unsigned j = 0; j < 4; j++) {
        uint32_t cu = u0 + 2u * (j & 1u), cv = v0 + (j & 2u), m = p->morton + 4u * j;
        uint32_t fi = g->base + (cu + 1u) * g->du + cv * g->dv;
        uint32_t flag = (uint32_t)g->buf[fi];
        if (flag & SGI_SM_FLAG) { /* found at an earlier plane: old */
            flagged = 1;
            if (pass)
                continue;
        } else {
            if (!pass)
                continue;
            /* the last group when the other three said no: known */
            if (j < 3 || flagged) {
                q->kind = SGI_Q_NODE;
                q->s = 1;
                q->morton = m;
                q->index = fi;
                int bit = fn(io, &ctx[SGI_CTX_NODE + 2 + g->cls], q);
                if (bit < 0) {
                    p->morton = m;
                    p->u = cu;
                    p->v = cv;
                    p->s = 1;
                    return -1;
                }
                if (!bit)
                    continue;
            }
            flagged = 1;
            g->buf[fi] = (int32_t)(flag | SGI_SM_FLAG);
        }
        if (sgi_walk_group(sc, tr, g, p, m, cu, cv, plane, pass, pending, ctx, fn, io, q) < 0)
            return -1;
    }
    return 0;
}

/* Walk until the stream ends (returns 1) or fn stops (0), from the cursor,
 * which holds where the walk stands when it returns. */
SGI_ALWAYS_INLINE int sgi_scan_walk(sgi_scan *sc, sgi_symbol_fn fn, void *io)
{
    sgi_scan_cursor *cur = sc->cur;
    if (cur->done)
        return 1;
    sgi_ctx *ctx = cur->ctx;
    int plane = cur->plane, pending = cur->pending_sign;
    unsigned t = cur->t, pass = cur->pass;
    sgi_walk_pos p = {cur->morton, sgi_morton_compact(cur->morton),
                      sgi_morton_compact(cur->morton >> 1), cur->s};
    const sgi_tree *tr = &sc->tree[t];
    sgi_walk_tree g;
    sgi_walk_tree_load(sc, tr, &g);
    sgi_question q;
    for (;;) {
        if (p.morton >> (2u * g.root)) { /* the tree is done: the next, or the next plane */
            if (++t == sc->ntrees) { /* the plane's next pass, or the next plane */
                t = 0;
                pass ^= 1u;
                if (!pass && --plane < 0)
                    break;
            }
            tr = &sc->tree[t];
            sgi_walk_tree_load(sc, tr, &g);
            p.morton = p.u = p.v = 0;
            p.s = g.root;
            continue;
        }
        uint32_t u0 = p.u, v0 = p.v;
        if (u0 >= g.w || v0 >= g.h) {
            sgi_walk_skip(&p, g.root);
            continue;
        }
        q.tree = (uint8_t)t;
        q.s = (uint8_t)p.s;
        q.plane = (int8_t)plane;
        q.morton = p.morton;
        if (p.s == 0) { /* a leaf (the first of a group only where a walk resumes) */
            if (sgi_walk_group_old(&g, u0, v0, plane) == (int)pass) { /* the other pass's */
                sgi_walk_skip(&p, g.root);
                continue;
            }
            if (sgi_walk_leaf(sc, tr, &g, u0, v0, plane, pass, &pending, ctx, fn, io, &q) < 0)
                break;
            sgi_walk_skip(&p, g.root);
            continue;
        }
        uint32_t fi = sgi_walk_flag_at(&g, u0, v0, p.s);
        if (fi == SGI_WALK_NO_FLAG) { /* always entered */
            p.s--;
            continue;
        }
        uint32_t flag = (uint32_t)g.buf[fi];
        if (!(flag & SGI_SM_FLAG)) {
            if (!pass) { /* pass 0 only enters what earlier planes found */
                sgi_walk_skip(&p, g.root);
                continue;
            }
            if (!sgi_walk_node_is_known(&g, &p)) {
                q.kind = SGI_Q_NODE;
                q.index = fi;
                int bit = fn(io, &ctx[SGI_CTX_NODE + (p.s > 10 ? 10 : p.s) * 2 + g.cls], &q);
                if (bit < 0)
                    break;
                if (!bit) {
                    sgi_walk_skip(&p, g.root);
                    continue;
                }
            }
            g.buf[fi] = (int32_t)(flag | SGI_SM_FLAG);
        } else if (pass && p.s == 1) { /* a group found at an earlier plane: old */
            sgi_walk_skip(&p, g.root);
            continue;
        }
        if (p.s == 2 && u0 + 4 <= g.w && v0 + 4 <= g.h) {
            if (sgi_walk_four_groups(sc, tr, &g, &p, plane, pass, &pending, ctx, fn, io, &q) < 0)
                break;
            sgi_walk_skip(&p, g.root);
            continue;
        }
        if (p.s > 1 || v0 + 1 >= g.h || u0 + 1 >= g.w) {
            p.s--; /* enter */
            continue;
        }
        /* a node of four leaves, all in the band: them in turn, then past it
         * (in pass 0 it was flagged at an earlier plane: old; in pass 1 just
         * now: not old) */
        if (sgi_walk_group(sc, tr, &g, &p, p.morton, u0, v0, plane, pass, &pending, ctx, fn, io, &q) < 0)
            break;
        sgi_walk_skip(&p, g.root);
    }
    int stopped = plane >= 0;
    cur->plane = (int8_t)(stopped ? plane : -1);
    cur->t = (uint8_t)t;
    cur->pass = (uint8_t)pass;
    cur->s = (uint8_t)p.s;
    cur->morton = p.morton;
    cur->pending_sign = (uint8_t)pending;
    cur->done = (uint8_t)!stopped;
    return !stopped;
}

#endif
