/* fw_client.c - requests, replies and their layouts (fw_protocol.h). */
#include "fw_client.h"

#include <string.h>

#include "sgi_format.h"

#define STALE_MAX 8 /* answers to earlier, timed-out requests we skip */



static int call_once(fw_client *c, uint8_t cmd, const void *payload, size_t n, uint8_t *out,
                     size_t cap, size_t *out_len, unsigned timeout_ms)
{
    uint8_t req[FW_REQ_HEADER + FW_MAX_PAYLOAD + 8], resp[2048];
    if (n > FW_MAX_PAYLOAD + 8)
        return FWC_E_PROTOCOL;
    uint8_t seq = ++c->seq;
    req[0] = cmd;
    req[1] = seq;
    req[2] = (uint8_t)n;
    req[3] = (uint8_t)(n >> 8);
    if (n)
        memcpy(req + FW_REQ_HEADER, payload, n);
    int r = c->send(c->io, req, FW_REQ_HEADER + n, timeout_ms ? timeout_ms : c->timeout_ms);
    if (r < 0)
        return r;
    for (int stale = 0; stale <= STALE_MAX; stale++) {
        r = c->recv(c->io, resp, sizeof resp, timeout_ms ? timeout_ms : c->timeout_ms);
        if (r < 0)
            return r;
        if (r < FW_RESP_HEADER)
            return FWC_E_PROTOCOL;
        if (resp[1] != seq)
            continue; /* the late answer to a request that timed out */
        size_t len = sgi_get16(resp + 4);
        if (resp[0] != (cmd | 0x80) || len != (size_t)r - FW_RESP_HEADER)
            return FWC_E_PROTOCOL;
        if (out) {
            if (len > cap)
                return FWC_E_PROTOCOL;
            memcpy(out, resp + FW_RESP_HEADER, len);
        }
        if (out_len)
            *out_len = len;
        return resp[2];
    }
    return FWC_E_PROTOCOL;
}

int fw_call(fw_client *c, uint8_t cmd, const void *payload, size_t n, uint8_t *out, size_t cap,
            size_t *out_len, unsigned timeout_ms)
{
    int st = call_once(c, cmd, payload, n, out, cap, out_len, timeout_ms);
    for (int attempt = 1; st < 0 && cmd != FW_CMD_ACTIVATE && attempt <= c->retries &&
                          c->retryable && c->retryable(st); attempt++) {
        if (c->on_retry)
            c->on_retry(c->user, cmd, st, attempt, c->retries);
        st = call_once(c, cmd, payload, n, out, cap, out_len, timeout_ms);
    }
    return st;
}

int fw_get_info(fw_client *c, fw_info *info)
{
    uint8_t p[FW_MAX_PAYLOAD];
    size_t n;
    int st = fw_call(c, FW_CMD_INFO, NULL, 0, p, sizeof p, &n, 0);
    if (st != FW_OK)
        return st;
    if (n < FW_INFO_SIZE)
        return FWC_E_PROTOCOL;
    info->version = sgi_get16(p);
    info->active = p[2];
    info->state[0] = p[3];
    info->state[1] = p[4];
    info->largest_grid = sgi_get16(p + 6);
    info->capacity = sgi_get32(p + 8);
    info->length[0] = sgi_get32(p + 12);
    info->length[1] = sgi_get32(p + 16);
    info->ram = sgi_get32(p + 20);
    info->received = sgi_get32(p + 24);
    info->transfer_length = sgi_get32(p + 28);
    info->transfer_crc = sgi_get32(p + 32);
    return FW_OK;
}

int fw_begin(fw_client *c, uint32_t length, uint32_t crc)
{
    uint8_t p[8];
    sgi_put32(p, length);
    sgi_put32(p + 4, crc);
    return fw_call(c, FW_CMD_BEGIN, p, 8, NULL, 0, NULL, 0);
}

int fw_write(fw_client *c, uint32_t offset, const uint8_t *data, size_t len)
{
    uint8_t p[4 + FW_MAX_PAYLOAD];
    if (len > FW_MAX_PAYLOAD)
        return FWC_E_PROTOCOL;
    sgi_put32(p, offset);
    memcpy(p + 4, data, len);
    return fw_call(c, FW_CMD_WRITE, p, 4 + len, NULL, 0, NULL, 0);
}

int fw_activate(fw_client *c)
{
    /* the device reads the whole slot back to check it: allow time */
    return fw_call(c, FW_CMD_ACTIVATE, NULL, 0, NULL, 0, NULL, c->timeout_ms * 5);
}

int fw_decode(fw_client *c, unsigned level, unsigned part, fw_decoded *r)
{
    uint8_t lv[2] = {(uint8_t)level, (uint8_t)part}, p[FW_MAX_PAYLOAD];
    size_t n;
    memset(r, 0, sizeof *r);
    /* part 0 in the request of one byte, as every firmware takes it */
    int st = fw_call(c, FW_CMD_DECODE, lv, part ? 2 : 1, p, sizeof p, &n, c->timeout_ms * 10);
    if (st == FW_E_DECODE || st == FW_E_MEMORY) {
        r->decoder_status = n >= 4 ? (int8_t)p[3] : 0;
        return st;
    }
    if (st != FW_OK)
        return st;
    if (n < FW_DECODE_SIZE)
        return FWC_E_PROTOCOL;
    r->grid = sgi_get16(p);
    r->level = p[2];
    for (int k = 0; k < 3; k++) {
        r->lo[k] = (int32_t)sgi_get32(p + 4 + 4 * k);
        r->hi[k] = (int32_t)sgi_get32(p + 16 + 4 * k);
        r->offset_bits[k] = sgi_get32(p + 40 + 4 * k);
    }
    r->checksum = sgi_get32(p + 28);
    r->cycles = sgi_get32(p + 32);
    r->image_bytes = sgi_get32(p + 36);
    r->scale_bits = sgi_get32(p + 52);
    r->part = sgi_get16(p + 56);
    r->parts = sgi_get16(p + 58);
    return FW_OK;
}

int fw_read(fw_client *c, uint32_t offset, uint8_t *out, size_t len)
{
    uint8_t p[6];
    size_t n;
    if (len > FW_MAX_PAYLOAD)
        return FWC_E_PROTOCOL;
    sgi_put32(p, offset);
    p[4] = (uint8_t)len;
    p[5] = (uint8_t)(len >> 8);
    int st = fw_call(c, FW_CMD_READ, p, 6, out, len, &n, 0);
    return st == FW_OK && n != len ? FWC_E_PROTOCOL : st;
}

int fw_erase(fw_client *c, unsigned slot)
{
    uint8_t s = (uint8_t)slot;
    return fw_call(c, FW_CMD_ERASE, &s, 1, NULL, 0, NULL, c->timeout_ms * 5);
}

const char *fw_status_str(int st)
{
    switch (st) {
    case FW_OK: return "ok";
    case FW_E_COMMAND: return "the device does not know this command (firmware too old?)";
    case FW_E_LENGTH: return "the device refused a malformed request";
    case FW_E_OFFSET: return "write or read outside the stream or image";
    case FW_E_STATE: return "no transfer in progress (or nothing decoded yet)";
    case FW_E_TOO_LARGE: return "the stream is larger than a slot";
    case FW_E_CRC: return "bad CRC: the data the device received differs from the stream";
    case FW_E_INCOMPLETE: return "the transfer is not complete";
    case FW_E_STREAM: return "the device found no valid sgi stream in what it received";
    case FW_E_NO_ACTIVE: return "no active stream on the device";
    case FW_E_DECODE: return "the device's decoder refused the stream";
    case FW_E_FLASH: return "the device's flash failed";
    case FW_E_MEMORY: return "the requested level needs more RAM than the device has";
    case FW_E_STREAM_CRC: return "the stream's own CRC-32 fails: the file was corrupt before it was sent";
    case FW_E_PART: return "the active stream has no such part";
    default: return "unknown device status";
    }
}
