/* header.h - parsing and validating the .sgi header (docs/FORMAT.md). */
#ifndef SGI_HEADER_H
#define SGI_HEADER_H

#include <stddef.h>
#include <stdint.h>

#include "sgi_decoder.h"


static inline uint32_t sgi_get32(const uint8_t *p)
{
    return (uint32_t)p[0] | (uint32_t)p[1] << 8 | (uint32_t)p[2] << 16 | (uint32_t)p[3] << 24;
}

#endif
