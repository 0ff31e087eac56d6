/* scan.c - the quadtree bit-plane walk shared by encoder and decoder. */
#include "scan.h"

#include "sgi_format.h"
#include "sgi_grid.h"

#ifndef PRIOR_COUNT
#define PRIOR_COUNT 4
#endif

static unsigned ceil_log2(unsigned v)
{
    unsigned r = 0;
    while ((1u << r) < v)
        r++;
    return r;
}

static void tree_init(sgi_tree *tr, int band, unsigned comp, unsigned m)
{
    unsigned a = (m - 1) / 2;
    tr->band = (uint8_t)band;
    tr->comp = (uint8_t)comp;
    tr->cls = (uint8_t)(band != SGI_BAND_LL && comp == 2);
    tr->f = band == SGI_BAND_LL ? 1 : 2;
    tr->ox = (uint8_t)(band == SGI_BAND_HL || band == SGI_BAND_HH);
    tr->oy = (uint8_t)(band == SGI_BAND_LH || band == SGI_BAND_HH);
    tr->w = (uint16_t)(band == SGI_BAND_LL ? m : a + !tr->ox);
    tr->h = (uint16_t)(band == SGI_BAND_LL ? m : a + !tr->oy);
    tr->root = (uint8_t)ceil_log2(tr->w > tr->h ? tr->w : tr->h);
}

void sgi_scan_init(sgi_scan *sc, int32_t *buf, uint32_t n, uint32_t stride, uint32_t m,
                   int level, int nplanes, sgi_scan_cursor *cur)
{
    /* details: the normal component (2) first, it carries the shape */
    static const uint8_t order[3] = {2, 0, 1};
    sc->buf = buf;
    sc->n = n;
    sc->stride = stride;
    sc->m = m;
    sc->nplanes = (uint8_t)nplanes;
    sc->cur = cur;
    if (level == 0) {
        sc->ntrees = 3;
        for (unsigned c = 0; c < 3; c++)
            tree_init(&sc->tree[c], SGI_BAND_LL, c, m);
    } else {
        sc->ntrees = 9;
        for (unsigned t = 0; t < 9; t++)
            tree_init(&sc->tree[t], SGI_BAND_HL + (int)(t / 3), order[t % 3], m);
    }
}

void sgi_scan_start(sgi_scan *sc)
{
    /* contexts start from trained estimates (include/sgi_ctx_priors.inc), trusted
     * like a few symbols' worth of evidence */
    static const uint16_t prior[2][SGI_NCTX] = {
#include "sgi_ctx_priors.inc"
    };
    sgi_scan_cursor *c = sc->cur;
    for (unsigned i = 0; i < SGI_NCTX; i++) {
        c->ctx[i].p = prior[sc->ntrees > 3][i];
        c->ctx[i].n = PRIOR_COUNT;
    }
    c->plane = (int8_t)(sc->nplanes - 1);
    c->t = 0;
    c->s = sc->tree[0].root;
    c->morton = 0;
    c->pending_sign = 0;
    c->done = sc->nplanes == 0;
}

/* Move past the subtree at (morton, s) to the next node in pre-order. */
static void skip_subtree(sgi_scan *sc, const sgi_tree *tr)
{
    uint32_t i = sc->cur->morton + (1u << (2u * sc->cur->s));
    unsigned s = 0;
    while (s < tr->root && (i & ((1u << (2u * (s + 1))) - 1u)) == 0)
        s++;
    sc->cur->morton = i;
    sc->cur->s = (uint8_t)s;
}

/* Next tree, or next plane after the last tree. */
static void next_tree(sgi_scan *sc)
{
    if (++sc->cur->t == sc->ntrees) {
        sc->cur->t = 0;
        if (--sc->cur->plane < 0) {
            sc->cur->done = 1;
            return;
        }
    }
    sc->cur->morton = 0;
    sc->cur->s = sc->tree[sc->cur->t].root;
}

/* A node keeps its flag in its top-right child's first coefficient, else
 * its bottom-left one's (these are distinct for all nodes); a node with
 * neither inside the band has no flag and is always entered. */
static int node_flag_index(const sgi_scan *sc, const sgi_tree *tr, uint32_t u0, uint32_t v0,
                           unsigned s, uint32_t *idx)
{
    uint32_t h = 1u << (s - 1);
    if (u0 + h < tr->w) {
        *idx = sgi_scan_index(sc, tr, u0 + h, v0);
        return 1;
    }
    if (v0 + h < tr->h) {
        *idx = sgi_scan_index(sc, tr, u0, v0 + h);
        return 1;
    }
    return 0;
}

/* -1, 0 or +1: the sign of a neighbour known so far */
static int sign_of(const sgi_scan *sc, const sgi_tree *tr, int32_t u, int32_t v)
{
    if (u < 0 || v < 0 || u >= (int32_t)tr->w || v >= (int32_t)tr->h)
        return 0;
    uint32_t c = (uint32_t)sc->buf[sgi_scan_index(sc, tr, (uint32_t)u, (uint32_t)v)];
    if (!(c & SGI_SM_MAG))
        return 0;
    return (c & SGI_SM_SIGN) ? -1 : 1;
}

#define SIG(p) (((uint32_t)(p) & SGI_SM_MAG) != 0)

/* significant neighbours in the band: 4-neighbours returned, diagonals in
 * *diag; idx is the coefficient's own buffer index */
static unsigned neighbours(const sgi_scan *sc, const sgi_tree *tr, uint32_t u, uint32_t v,
                           uint32_t idx, unsigned *diag)
{
    const int32_t *c = sc->buf + idx;
    int32_t du = (int32_t)(tr->f * sc->stride * 3u), dv = (int32_t)(tr->f * sc->stride * sc->n * 3u);
    int l = u > 0, r = u + 1 < tr->w, up = v > 0, dn = v + 1 < tr->h;
    unsigned hv = 0, d = 0;
    if (l)
        hv += SIG(c[-du]);
    if (r)
        hv += SIG(c[du]);
    if (up) {
        hv += SIG(c[-dv]);
        if (l)
            d += SIG(c[-dv - du]);
        if (r)
            d += SIG(c[-dv + du]);
    }
    if (dn) {
        hv += SIG(c[dv]);
        if (l)
            d += SIG(c[dv - du]);
        if (r)
            d += SIG(c[dv + du]);
    }
    *diag = d;
    return hv;
}

static unsigned sig_context(const sgi_scan *sc, const sgi_tree *tr, uint32_t u, uint32_t v,
                            uint32_t idx)
{
    unsigned d, hv = neighbours(sc, tr, u, v, idx, &d);
    unsigned nb = (hv > 2 ? 2 : hv) * 3 + (d > 2 ? 2 : d);
    uint32_t base = idx - tr->comp;
    unsigned cross = 0;
    for (unsigned c = 0; c < 3; c++)
        if (c != tr->comp && ((uint32_t)sc->buf[base + c] & SGI_SM_MAG))
            cross = 1;
    return SGI_CTX_SIG + (nb * 2 + cross) * 2 + tr->cls;
}

static unsigned sign_context(const sgi_scan *sc, const sgi_tree *tr, uint32_t u, uint32_t v)
{
    int l = sign_of(sc, tr, (int32_t)u - 1, (int32_t)v);
    int up = sign_of(sc, tr, (int32_t)u, (int32_t)v - 1);
    return SGI_CTX_SIGN + (unsigned)((l + 1) * 3 + (up + 1)) * 2 + tr->cls;
}

static unsigned refine_context(const sgi_scan *sc, const sgi_tree *tr, uint32_t u, uint32_t v,
                               uint32_t idx, uint32_t mag, int plane)
{
    unsigned d, hv = neighbours(sc, tr, u, v, idx, &d);
    unsigned first = (mag >> (plane + 2)) == 0;
    return SGI_CTX_REF + (first * 2 + (hv + d > 0)) * 2 + tr->cls;
}

/* The leaf step: refinement, significance, or the sign of a new one. */
static int leaf(sgi_scan *sc, const sgi_tree *tr, uint32_t u, uint32_t v, sgi_question *q,
                sgi_symbol_fn fn, void *io)
{
    uint32_t idx = sgi_scan_index(sc, tr, u, v);
    uint32_t c = (uint32_t)sc->buf[idx];
    uint32_t mag = c & SGI_SM_MAG;
    int b = sc->cur->plane, bit;
    q->index = idx;
    if (mag) {
        q->kind = SGI_Q_REFINE;
        bit = fn(io, &sc->cur->ctx[refine_context(sc, tr, u, v, idx, mag, b)], q);
        if (bit < 0)
            return bit;
        if (bit)
            sc->buf[idx] = (int32_t)(c | (1u << b));
    } else if (!sc->cur->pending_sign) {
        q->kind = SGI_Q_SIG;
        bit = fn(io, &sc->cur->ctx[sig_context(sc, tr, u, v, idx)], q);
        if (bit < 0)
            return bit;
        if (bit) {
            sc->cur->pending_sign = 1;
            return 1; /* same leaf again, for its sign */
        }
    } else {
        q->kind = SGI_Q_SIGN;
        bit = fn(io, &sc->cur->ctx[sign_context(sc, tr, u, v)], q);
        if (bit < 0)
            return bit;
        sc->buf[idx] = (int32_t)((c & SGI_SM_FLAG) | (bit ? SGI_SM_SIGN : 0) | (1u << b));
        sc->cur->pending_sign = 0;
    }
    skip_subtree(sc, tr);
    return 0;
}

int sgi_scan_run(sgi_scan *sc, sgi_symbol_fn fn, void *io)
{
    sgi_question q;
    while (!sc->cur->done) {
        const sgi_tree *tr = &sc->tree[sc->cur->t];
        if (sc->cur->morton >> (2u * tr->root)) {
            next_tree(sc);
            continue;
        }
        uint32_t u0 = sgi_morton_compact(sc->cur->morton);
        uint32_t v0 = sgi_morton_compact(sc->cur->morton >> 1);
        if (u0 >= tr->w || v0 >= tr->h) {
            skip_subtree(sc, tr);
            continue;
        }
        q.tree = sc->cur->t;
        q.s = sc->cur->s;
        q.plane = sc->cur->plane;
        q.morton = sc->cur->morton;
        if (sc->cur->s == 0) {
            uint32_t x = tr->ox + tr->f * u0, y = tr->oy + tr->f * v0;
            if (sgi_grid_is_copy((int)sc->m, (int)x, (int)y)) {
                skip_subtree(sc, tr);
                continue;
            }
            if (leaf(sc, tr, u0, v0, &q, fn, io) < 0)
                return 0;
            continue;
        }
        uint32_t fi;
        if (!node_flag_index(sc, tr, u0, v0, sc->cur->s, &fi) ||
            ((uint32_t)sc->buf[fi] & SGI_SM_FLAG)) {
            sc->cur->s--; /* known significant (or flagless): enter */
            continue;
        }
        q.kind = SGI_Q_NODE;
        q.index = fi;
        int bit = fn(io, &sc->cur->ctx[SGI_CTX_NODE + (sc->cur->s > 10 ? 10 : sc->cur->s) * 2 + tr->cls], &q);
        if (bit < 0)
            return 0;
        if (bit) {
            sc->buf[fi] = (int32_t)((uint32_t)sc->buf[fi] | SGI_SM_FLAG);
            sc->cur->s--;
        } else {
            skip_subtree(sc, tr);
        }
    }
    return 1;
}
