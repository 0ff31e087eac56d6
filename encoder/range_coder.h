/*
 * range_coder.h - the range encoder (the decoder is decoder/range_coder.h;
 * the context model both share is decoder/shared/contexts.h).
 *
 * It counts its byte shifts, so the encoder knows exactly how many bytes a
 * decoder must have read to decode each symbol: the basis of truncating a
 * packet at any byte and of rate allocation without re-encoding.
 */
#ifndef SGI_ENC_RANGE_CODER_H
#define SGI_ENC_RANGE_CODER_H

#include <stddef.h>
#include <stdint.h>

#include "contexts.h"

typedef struct {
    uint64_t low;
    uint32_t range;
    uint8_t cache;
    uint64_t cache_size;
    uint64_t shifts; /* normalisation shifts so far */
    int dropped;     /* the always-zero first byte has been dropped */
    uint8_t *buf;
    size_t len, cap;
    int oom;
} sgi_rc_enc;

void sgi_rc_enc_init(sgi_rc_enc *rc);
void sgi_rc_enc_bit(sgi_rc_enc *rc, sgi_ctx *c, int bit);
/* Flush; the stream is then rc->buf[0 .. rc->len). */
void sgi_rc_enc_finish(sgi_rc_enc *rc);
void sgi_rc_enc_free(sgi_rc_enc *rc);

/* Bytes a decoder must hold to decode the next symbol. */
static inline uint64_t sgi_rc_enc_bytes_needed(const sgi_rc_enc *rc)
{
    return SGI_RC_INIT_BYTES + rc->shifts;
}

#endif
