/*
 * fw_client.h - the host side of firmware_demo's protocol
 * (fw_protocol.h) over any message link: requests with sequence numbers,
 * stale responses skipped, replies parsed into structs.
 */
#ifndef SGI_FW_CLIENT_H
#define SGI_FW_CLIENT_H

#include <stddef.h>
#include <stdint.h>

#include "fw_protocol.h"

/* link errors are negative (the link's own codes); this one is ours */
#define FWC_E_PROTOCOL (-1000) /* an answer that does not fit the protocol */

typedef struct {
    void *io;
    /* send one request / receive one response: 0 or bytes, or a negative link error */
    int (*send)(void *io, const uint8_t *msg, size_t len, unsigned timeout_ms);
    int (*recv)(void *io, uint8_t *buf, size_t cap, unsigned timeout_ms);
    unsigned timeout_ms;
    uint8_t seq;
    /* resending: a request that failed with a link error for which
     * retryable() is true goes again, up to `retries` times (all but
     * ACTIVATE are safe to repeat); on_retry (may be NULL) hears of it */
    int retries;
    int (*retryable)(int err);
    void (*on_retry)(void *user, uint8_t cmd, int err, int attempt, int retries);
    void *user;
} fw_client;

/* One request, resent as above.  Returns the device's status (FW_OK, FW_E_*) or a
 * negative link error; the reply payload goes to out (up to cap bytes,
 * its length in *out_len). */
int fw_call(fw_client *c, uint8_t cmd, const void *payload, size_t n, uint8_t *out, size_t cap,
            size_t *out_len, unsigned timeout_ms);

typedef struct {
    unsigned version, active; /* active: 255 none */
    unsigned state[2];        /* 0 empty, 1 being written, 2 valid */
    unsigned largest_grid;
    uint32_t capacity, length[2], ram;
    uint32_t received, transfer_length, transfer_crc; /* the transfer in progress */
} fw_info;

typedef struct {
    unsigned grid, level;
    int32_t lo[3], hi[3];
    uint32_t checksum, cycles, image_bytes;
    uint32_t offset_bits[3], scale_bits;
    unsigned part, parts; /* the part decoded, of the stream's */
    int decoder_status; /* the decoder's sgi_status when refused */
} fw_decoded;

int fw_get_info(fw_client *c, fw_info *info);
int fw_begin(fw_client *c, uint32_t length, uint32_t crc);
int fw_write(fw_client *c, uint32_t offset, const uint8_t *data, size_t len);
int fw_activate(fw_client *c);
/* level 255: the finest that fits; part: of a stream of several (0 the first) */
int fw_decode(fw_client *c, unsigned level, unsigned part, fw_decoded *r);
int fw_read(fw_client *c, uint32_t offset, uint8_t *out, size_t len);
int fw_erase(fw_client *c, unsigned slot); /* 0, 1, 255 = both */

/* What a device status means, for messages. */
const char *fw_status_str(int status);

#endif
