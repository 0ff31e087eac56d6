/* crc32.h - CRC-32 (IEEE 802.3, reflected, as zlib), incremental. */
#ifndef SGI_CRC32_H
#define SGI_CRC32_H

#include <stddef.h>
#include <stdint.h>

/* Start with crc = 0; feed pieces in order; the result is the CRC. */
uint32_t sgi_crc32(uint32_t crc, const uint8_t *data, size_t len);

#endif
