/*
 * rate.h - rate allocation: how many bytes of each packet to keep.
 *
 * Post-compression rate-distortion optimisation (as in EBCOT): every packet
 * is coded once, its curve of error removed against bytes kept is known,
 * and the allocator truncates the packets so that the whole file fits the
 * byte budget with the least error.  No re-encoding.
 */
#ifndef SGI_RATE_H
#define SGI_RATE_H

#include <stddef.h>

#include "packet_coder.h"

/* Choose keep[p] <= pk[p].len so that header + sum(keep) <= budget.
 * Returns the file size, or 0 when even the empty header does not fit. */
size_t sgi_rate_allocate(const sgi_packet *pk, int npackets, size_t budget, size_t *keep);

#endif
