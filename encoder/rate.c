/* rate.c - Lagrangian truncation of the packets, then greedy filling. */
#include "rate.h"

#include "bitstream.h"

#include <stdlib.h>

#include "sgi_format.h"

static size_t file_bytes(int np, const size_t *keep)
{
    size_t s = sgi_header_bytes(np, keep);
    for (int p = 0; p < np; p++)
        s += keep[p];
    return s;
}

/* the truncation of one packet that maximises gain - lambda * bytes */
static size_t best_cut(const sgi_packet *pk, double lambda)
{
    size_t best = 0;
    double bv = 0;
    for (size_t t = 1; t <= pk->len; t++) {
        double v = pk->gain[t] - lambda * (double)t;
        if (v > bv) {
            bv = v;
            best = t;
        }
    }
    return best;
}

static void cuts(const sgi_packet *pk, int np, double lambda, size_t *keep)
{
    for (int p = 0; p < np; p++)
        keep[p] = best_cut(&pk[p], lambda);
}

/* spend what the Lagrangian solution leaves, where it removes most error */
static void fill(const sgi_packet *pk, int np, size_t budget, size_t *keep)
{
    for (;;) {
        size_t used = file_bytes(np, keep);
        int bp = -1;
        size_t bt = 0;
        double bg = 0;
        if (used >= budget)
            return;
        for (int p = 0; p < np; p++) {
            size_t old = keep[p];
            /* growing a packet by k bytes grows the file by at least k */
            size_t last = old + (budget - used);
            if (last > pk[p].len)
                last = pk[p].len;
            for (size_t t = old + 1; t <= last; t++) {
                keep[p] = t;
                if (file_bytes(np, keep) > budget)
                    break;
                double g = pk[p].gain[t] - pk[p].gain[old];
                if (g > bg) {
                    bg = g;
                    bp = p;
                    bt = t;
                }
            }
            keep[p] = old;
        }
        if (bp < 0)
            return;
        keep[bp] = bt;
    }
}

size_t sgi_rate_allocate(const sgi_packet *pk, int np, size_t budget, size_t *keep)
{
    for (int p = 0; p < np; p++)
        keep[p] = pk[p].len;
    if (file_bytes(np, keep) <= budget)
        return file_bytes(np, keep);
    double lo = 0, hi = 1;
    cuts(pk, np, hi, keep);
    while (file_bytes(np, keep) > budget && hi < 1e300) {
        hi *= 16;
        cuts(pk, np, hi, keep);
    }
    for (int it = 0; it < 100; it++) {
        double mid = 0.5 * (lo + hi);
        cuts(pk, np, mid, keep);
        if (file_bytes(np, keep) > budget)
            lo = mid;
        else
            hi = mid;
    }
    cuts(pk, np, hi, keep);
    if (file_bytes(np, keep) > budget)
        return 0;
    fill(pk, np, budget, keep);
    return file_bytes(np, keep);
}
