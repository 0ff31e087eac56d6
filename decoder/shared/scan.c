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
    c->pass = 0;
    c->s = sc->tree[0].root;
    c->morton = 0;
    c->pending_sign = 0;
    c->done = sc->nplanes == 0;
}
