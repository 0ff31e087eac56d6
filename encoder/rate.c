/* rate.c - Lagrangian truncation of the packets, then greedy filling, one
 * layer after another from the first. */
#include "rate.h"

#include <math.h>

#include "sgi_format.h"

int sgi_rate_layer_sizes(size_t budget, int nlayers, size_t *sizes)
{
    if (nlayers > 0) {
        /* as many as asked, geometric from the first size to the budget */
        if (nlayers > SGI_MAX_LAYERS)
            nlayers = SGI_MAX_LAYERS;
        double first = budget > SGI_RATE_FIRST_LAYER ? SGI_RATE_FIRST_LAYER : (double)budget;
        for (int j = 0; j < nlayers; j++) {
            double f = nlayers > 1 ? (double)(nlayers - 1 - j) / (nlayers - 1) : 0;
            sizes[j] = (size_t)((double)budget * pow(first / (double)budget, f));
        }
        sizes[nlayers - 1] = budget;
        return nlayers;
    }
    /* a fixed ladder of sizes below the budget, then the budget: files of
     * any budget share their first layers, and every budget above what the
     * image needs gives the same file */
    int n = 0;
    for (double s = SGI_RATE_FIRST_LAYER; s < (double)budget && n + 1 < SGI_MAX_LAYERS;
         s *= SGI_RATE_LAYER_RATIO)
        sizes[n++] = (size_t)s;
    sizes[n++] = budget; /* beyond the ladder's top (650 KB): one last layer */
    return n;
}

/* One layer's cut being chosen: each packet's cut lies in lower .. upper
 * (lower: the layers below; upper: allocate_layer's), and the prefix
 * it ends counts `fixed` bytes (the header, the tables below) before its
 * own table. */
typedef struct {
    const sgi_packet *pk;
    int np;
    const size_t *lower, *upper;
    size_t fixed;
} layer_job;

static size_t prefix_bytes(const layer_job *jb, const size_t *keep)
{
    size_t s = jb->fixed + sgi_layer_table_bytes(jb->np, jb->lower, keep);
    for (int p = 0; p < jb->np; p++)
        s += keep[p];
    return s;
}

/* the truncation of one packet that maximises gain - lambda * bytes */
static size_t best_cut(const sgi_packet *pk, size_t from, size_t to, double lambda)
{
    size_t best = from;
    double bv = pk->gain[from] - lambda * (double)from;
    for (size_t t = from + 1; t <= to; t++) {
        double v = pk->gain[t] - lambda * (double)t;
        if (v > bv) {
            bv = v;
            best = t;
        }
    }
    return best;
}

static void cuts(const layer_job *jb, double lambda, size_t *keep)
{
    for (int p = 0; p < jb->np; p++)
        keep[p] = best_cut(&jb->pk[p], jb->lower[p], jb->upper[p], lambda);
}

/* spend what the Lagrangian solution leaves, where it removes most error */
static void fill(const layer_job *jb, size_t size, size_t *keep)
{
    for (;;) {
        size_t used = prefix_bytes(jb, keep);
        int bp = -1;
        size_t bt = 0;
        double bg = 0;
        if (used >= size)
            return;
        for (int p = 0; p < jb->np; p++) {
            const sgi_packet *pk = &jb->pk[p];
            size_t old = keep[p];
            /* growing a packet by k bytes grows the file by at least k */
            size_t last = old + (size - used);
            if (last > jb->upper[p])
                last = jb->upper[p];
            for (size_t t = old + 1; t <= last; t++) {
                keep[p] = t;
                if (prefix_bytes(jb, keep) > size)
                    break;
                double g = pk->gain[t] - pk->gain[old];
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

/* the best cut within the bounds whose prefix fits `size`; all at the
 * lower bounds when none does.  Returns the slope (error removed per byte)
 * of the Lagrangian cut: 0 when everything fits. */
static double allocate_layer(const layer_job *job, size_t size, size_t *keep)
{
    /* No packet can grow by more than the room the layer has, so its cut
     * is sought within that room (and a byte past it, which overruns) or
     * to its end: the cuts scan the room, not the whole packets, and a
     * slope at which a packet's best cut lay out of reach now takes the
     * best within reach (files within -0.04 / +0.03 dB, BENCHMARKS.md) */
    layer_job bounded = *job, *jb = &bounded;
    size_t upper[SGI_MAX_LEVELS + 1], base = prefix_bytes(jb, jb->lower);
    size_t room = size > base ? size - base : 0;
    for (int p = 0; p < jb->np; p++) {
        upper[p] = jb->pk[p].len;
        if (upper[p] - jb->lower[p] > room + 1)
            upper[p] = jb->lower[p] + room + 1;
    }
    jb->upper = upper;
    for (int p = 0; p < jb->np; p++)
        keep[p] = jb->upper[p];
    if (prefix_bytes(jb, keep) <= size)
        return 0;
    double lo = 0, hi = 1;
    cuts(jb, hi, keep);
    while (prefix_bytes(jb, keep) > size && hi < 1e300) {
        hi *= 16;
        cuts(jb, hi, keep);
    }
    for (int it = 0; it < 100; it++) {
        double mid = 0.5 * (lo + hi);
        cuts(jb, mid, keep);
        if (prefix_bytes(jb, keep) > size)
            lo = mid;
        else
            hi = mid;
    }
    cuts(jb, hi, keep);
    if (prefix_bytes(jb, keep) <= size)
        fill(jb, size, keep);
    return hi;
}

/* The layers from the first up: each the best cut for its size that holds
 * the layer below it, its own table and every table below counted exactly.
 * A file of any ladder size is then this stream's prefix to that size: its
 * layers are chosen from the same ones before it.  A layer that would add
 * nothing (its size taken by the layers below and a table) is left out.
 * Returns the file's bytes, or 0 when even the first layer cannot fit;
 * *slope gets the slope at the budget. */
static size_t allocate(const sgi_packet *pk, int np, const size_t *sizes, int nlayers,
                       size_t header, sgi_layout *lo, double *slope)
{
    lo->npackets = np;
    lo->nlayers = 0;
    for (int j = 0; j < nlayers; j++) {
        int q = lo->nlayers, last = j == nlayers - 1;
        size_t size = sizes[j];
        const size_t *below = sgi_layout_below(lo, q);
        layer_job jb = {pk, np, below, NULL, header + sgi_tables_bytes(lo, q)};
        double s = allocate_layer(&jb, size, lo->cut[q]);
        if (prefix_bytes(&jb, lo->cut[q]) > size) {
            if (q == 0)
                return 0;
            continue; /* no room for one more table: the file ends below */
        }
        int grew = 0;
        for (int p = 0; p < np; p++)
            grew |= lo->cut[q][p] > below[p];
        if (grew || q == 0)
            lo->nlayers = q + 1;
        if (grew || q == 0 || last)
            *slope = s;
    }
    return header + sgi_layers_bytes(lo, lo->nlayers);
}

size_t sgi_rate_allocate(const sgi_packet *pk, int np, const size_t *sizes, int nlayers,
                         sgi_layout *lo, double *slope)
{
    double unused;
    if (!slope)
        slope = &unused;
    /* the header holds the payload's length: size it for the most the
     * payload can be, then again for what it came to (which may free a
     * byte or two); so the file does not depend on how far the budget
     * exceeds what the image needs */
    size_t most = (size_t)nlayers * SGI_LAYER_MAX_TABLE, budget = sizes[nlayers - 1];
    for (int p = 0; p < np; p++)
        most += pk[p].len;
    size_t header = sgi_header_bytes(np, most < budget ? most : budget);
    size_t bytes = allocate(pk, np, sizes, nlayers, header, lo, slope);
    if (!bytes)
        return 0;
    size_t actual = sgi_header_bytes(np, sgi_layers_bytes(lo, lo->nlayers));
    if (actual < header) {
        sgi_layout again;
        double s2;
        size_t b2 = allocate(pk, np, sizes, nlayers, actual, &again, &s2);
        if (b2 && sgi_header_bytes(np, sgi_layers_bytes(&again, again.nlayers)) == actual) {
            *lo = again;
            bytes = b2;
            *slope = s2;
        }
    }
    return bytes;
}
