/*
 * rate.h - rate allocation: how many bytes of each packet every quality
 * layer holds.
 *
 * Post-compression rate-distortion optimisation (as in EBCOT): every packet
 * is coded once, its curve of error removed against bytes kept is known,
 * and the allocator truncates the packets so that the file fits the byte
 * budget with the least error.  With layers it does so for every layer's
 * size in turn, each cut containing the one before, so that the file's
 * prefix up to any layer is itself about the best file of that size.
 */
#ifndef SGI_RATE_H
#define SGI_RATE_H

#include <stddef.h>

#include "bitstream.h"
#include "packet_coder.h"

/* Layer sizes for a file of `budget` bytes, the last at the budget: 0
 * layers asks for the ladder SGI_RATE_FIRST_LAYER * SGI_RATE_LAYER_RATIO^j
 * below the budget, nlayers for that many, geometric from
 * SGI_RATE_FIRST_LAYER.  Returns the layer count.  The ratio trades the
 * prefixes' quality against the cost of the layer tables in small files
 * (BENCHMARKS.md, "Prefixes", has what each ratio measured). */
#define SGI_RATE_FIRST_LAYER 800
#define SGI_RATE_LAYER_RATIO 1.25
int sgi_rate_layer_sizes(size_t budget, int nlayers, size_t *sizes);

/* Fill lo (npackets, then cut[j][p] for every layer) so that the file's
 * first j+1 layers take at most sizes[j] bytes.  Layers that would be empty
 * are dropped.  *slope (if not NULL) gets the error a byte removes at the
 * last layer's cut, where the levels' curves agree.  Returns the file size,
 * or 0 when even the smallest file (header and empty layer) exceeds the
 * first size. */
size_t sgi_rate_allocate(const sgi_packet *pk, int npackets, const size_t *sizes, int nlayers,
                         sgi_layout *lo, double *slope);

#endif
