/* fw_core.c - the command handler (the slots it keeps streams in are
 * fw_slots.c). */
#include "fw_core.h"

#include "fw_slots.h"
#include "sgi_decoder.h"

void fw_init(fw_state *fw, const fw_board *board, int32_t *ram, uint32_t ram_bytes)
{
    fw->board = board;
    fw->ram = ram;
    fw->ram_bytes = ram_bytes;
    fw->target = -1;
    fw->want_length = fw->want_crc = fw->received = 0;
    fw->decoded = 0;
    fw->image_bytes = 0;
    for (int i = 0; i < 2; i++)
        fw_slot_load(fw, i);
    fw_slots_pick_active(fw);
    fw_slot_recover(fw);
}

static uint16_t largest_grid(uint32_t ram)
{
    uint32_t n = 0;
    for (uint32_t k = SGI_MIN_GRID_LOG2; k <= SGI_MAX_GRID_LOG2; k++)
        if (SGI_DECODER_BUFFER_SIZE((1u << k) + 1) <= ram)
            n = (1u << k) + 1;
    return (uint16_t)n;
}

/* ---- commands ---------------------------------------------------------- */

static int cmd_info(fw_state *fw, uint8_t *out, uint32_t *len)
{
    sgi_put16(out, FW_VERSION);
    out[2] = (uint8_t)(fw->active < 0 ? 255 : fw->active);
    out[3] = fw->slot[0].state;
    out[4] = fw->slot[1].state;
    out[5] = 0;
    sgi_put16(out + 6, largest_grid(fw->ram_bytes));
    sgi_put32(out + 8, fw_slot_capacity(fw->board));
    sgi_put32(out + 12, fw->slot[0].length);
    sgi_put32(out + 16, fw->slot[1].length);
    sgi_put32(out + 20, fw->ram_bytes);
    sgi_put32(out + 24, fw->target >= 0 ? fw->received : 0);
    sgi_put32(out + 28, fw->target >= 0 ? fw->want_length : 0);
    sgi_put32(out + 32, fw->target >= 0 ? fw->want_crc : 0);
    *len = FW_INFO_SIZE;
    return FW_OK;
}

static int cmd_begin(fw_state *fw, const uint8_t *p, uint32_t n)
{
    if (n != 8)
        return FW_E_LENGTH;
    uint32_t length = sgi_get32(p), crc = sgi_get32(p + 4);
    if (length == 0)
        return FW_E_STREAM;
    if (length > fw_slot_capacity(fw->board))
        return FW_E_TOO_LARGE;
    const fw_board *b = fw->board;
    int t = fw_slot_inactive(fw);
    fw->slot[t].state = 1;
    fw->slot[t].length = 0;
    fw->target = -1;
    if (fw_slot_erase(fw, t, length) != 0)
        return FW_E_FLASH;
    if (fw_slot_write_begin(b, t, length, crc) != 0)
        return FW_E_FLASH;
    fw->target = t;
    fw->want_length = length;
    fw->want_crc = crc;
    fw->received = 0;
    return FW_OK;
}

static int cmd_write(fw_state *fw, const uint8_t *p, uint32_t n)
{
    if (n < 4)
        return FW_E_LENGTH;
    if (fw->target < 0)
        return FW_E_STATE;
    uint32_t off = sgi_get32(p), len = n - 4;
    /* in order, or again over what already arrived (a retried chunk) */
    if (off > fw->received || len > fw->want_length || off > fw->want_length - len)
        return FW_E_OFFSET;
    const fw_board *b = fw->board;
    if (b->flash_write(b->ctx, fw_slot_data(b, fw->target) + off, p + 4, len) != 0)
        return FW_E_FLASH;
    if (off + len > fw->received)
        fw->received = off + len;
    return FW_OK;
}

/* the stream in flash is an sgi stream of exactly its length, and its
 * own CRC holds */
/* The header of the part at addr + off of a stream of `length` bytes, and
 * that part's length.  FW_OK, or why not. */
static int part_at(const fw_board *b, uint32_t addr, uint32_t off, uint32_t length,
                   sgi_info *info, uint32_t *part_bytes)
{
    uint8_t hdr[SGI_HDR_MAX_SIZE];
    uint32_t n = length - off < sizeof hdr ? length - off : (uint32_t)sizeof hdr;
    if (b->flash_read(b->ctx, addr + off, hdr, n) != 0)
        return FW_E_FLASH;
    if (sgi_read_header(hdr, n, info) != SGI_OK)
        return FW_E_STREAM;
    uint64_t bytes = (uint64_t)info->header_bytes + info->mask_bytes + info->payload_bytes;
    if (bytes > length - off)
        return FW_E_STREAM;
    *part_bytes = (uint32_t)bytes;
    return FW_OK;
}

/* A whole stream: its parts, in order, end where it ends.  A stream of one
 * part is checked against its own CRC here; each part of several is
 * checked against its own by the decoder (the transfer's CRC covers all). */
static int check_stream(const fw_board *b, uint32_t addr, uint32_t length, uint32_t own_crc)
{
    sgi_info info, first;
    uint32_t off = 0, bytes;
    for (uint32_t i = 0;; i++) {
        int st = part_at(b, addr, off, length, &info, &bytes);
        if (st != FW_OK)
            return st;
        if (i == 0)
            first = info;
        if (info.part != i || info.parts != first.parts)
            return FW_E_STREAM;
        off += bytes;
        if (info.part + 1u == info.parts)
            break;
        if (off == length)
            return FW_E_STREAM; /* parts missing */
    }
    if (off != length)
        return FW_E_STREAM;
    return first.parts > 1 || first.crc == own_crc ? FW_OK : FW_E_STREAM_CRC;
}

static int cmd_activate(fw_state *fw)
{
    if (fw->target < 0)
        return FW_E_STATE;
    if (fw->received != fw->want_length)
        return FW_E_INCOMPLETE;
    const fw_board *b = fw->board;
    int t = fw->target;
    uint32_t data = fw_slot_data(b, t), crc, own;
    if (fw_flash_crc(b, data, fw->want_length, &crc, &own) != 0)
        return FW_E_FLASH;
    int st = crc != fw->want_crc ? FW_E_CRC : check_stream(b, data, fw->want_length, own);
    if (st != FW_OK) {
        /* bad data: the transfer is over, for good (its begin record is
         * cleared so that a restart does not bring it back; should that
         * fail, a restart offers the transfer again and it fails the same
         * checks again, so the reason stays the answer) */
        fw->target = -1;
        fw->slot[t].state = 0;
        fw_slot_forget_begin(b, t);
        return st;
    }
    if (fw_slot_commit(fw, t, fw->want_length, crc) != 0)
        return FW_E_FLASH;
    fw->target = -1;
    fw->decoded = 0;
    fw_slots_pick_active(fw);
    return FW_OK;
}

/* Where part `part` of the active stream starts, and its length. */
static int find_part(fw_state *fw, unsigned part, uint32_t *at, uint32_t *bytes, sgi_info *info)
{
    const fw_board *b = fw->board;
    uint32_t addr = fw_slot_data(b, fw->active), length = fw->slot[fw->active].length, off = 0;
    for (unsigned i = 0;; i++) {
        int st = part_at(b, addr, off, length, info, bytes);
        if (st != FW_OK)
            return st;
        if (i == part) {
            *at = addr + off;
            return FW_OK;
        }
        if (info->part + 1u >= info->parts)
            return FW_E_PART;
        off += *bytes;
    }
}

/* the bounding box of the samples, those in holes left out */
static void bounds(const sgi_image *img, int32_t lo[3], int32_t hi[3])
{
    uint32_t count = img->grid * img->grid * 3u;
    for (int k = 0; k < 3; k++) {
        lo[k] = INT32_MAX;
        hi[k] = INT32_MIN;
    }
    for (uint32_t i = 0; i < count; i++) {
        int32_t v = img->samples[i];
        if (v == SGI_HOLE)
            continue;
        if (v < lo[i % 3])
            lo[i % 3] = v;
        if (v > hi[i % 3])
            hi[i % 3] = v;
    }
}

static int cmd_decode(fw_state *fw, const uint8_t *p, uint32_t n, uint8_t *out, uint32_t *len)
{
    if (n != 1 && n != 2)
        return FW_E_LENGTH;
    if (fw->active < 0)
        return FW_E_NO_ACTIVE;
    const fw_board *b = fw->board;
    unsigned level = p[0] == 255 ? SGI_LEVEL_FIT : p[0], part = n == 2 ? p[1] : 0;
    uint32_t addr, length;
    sgi_info info;
    int found = find_part(fw, part, &addr, &length, &info);
    if (found != FW_OK)
        return found;
    uint32_t t0 = b->cycles(b->ctx);
    fw->decoded = 0;
    sgi_status st = sgi_decoder_init(&fw->dec, fw->ram, fw->ram_bytes, level);
    uint8_t buf[256];
    for (uint32_t off = 0; st >= 0 && off < length; off += sizeof buf) {
        uint32_t c = length - off < sizeof buf ? length - off : (uint32_t)sizeof buf;
        if (b->flash_read(b->ctx, addr + off, buf, c) != 0)
            return FW_E_FLASH;
        st = sgi_decoder_feed(&fw->dec, buf, c);
    }
    sgi_image img;
    if (st >= 0)
        st = sgi_decoder_finish(&fw->dec, &img);
    uint32_t cycles = b->cycles(b->ctx) - t0;
    /* a refusal answers the decoder's own status in byte 3 */
    out[0] = out[1] = out[2] = 0;
    out[3] = (uint8_t)(int8_t)st;
    *len = 4;
    if (st < 0)
        return st == SGI_ERR_BUFFER || st == SGI_ERR_ARG ? FW_E_MEMORY : FW_E_DECODE;
    uint32_t count = img.grid * img.grid * 3u;
    int32_t lo[3], hi[3];
    bounds(&img, lo, hi);
    sgi_put16(out, img.grid);
    out[2] = img.level;
    for (int k = 0; k < 3; k++) {
        sgi_put32(out + 4 + 4 * k, (uint32_t)lo[k]);
        sgi_put32(out + 16 + 4 * k, (uint32_t)hi[k]);
    }
    sgi_put32(out + 28, sgi_image_checksum(&img));
    sgi_put32(out + 32, cycles);
    sgi_put32(out + 36, count * 4u);
    for (int k = 0; k < 3; k++)
        sgi_put32(out + 40 + 4 * k, img.info->offset_bits[k]);
    sgi_put32(out + 52, img.info->scale_bits);
    sgi_put16(out + 56, img.info->part);
    sgi_put16(out + 58, img.info->parts);
    *len = FW_DECODE_SIZE;
    fw->decoded = 1;
    fw->image_bytes = count * 4u;
    return FW_OK;
}

static int cmd_read(fw_state *fw, const uint8_t *p, uint32_t n, uint8_t *out, uint32_t *len)
{
    if (n != 6)
        return FW_E_LENGTH;
    if (!fw->decoded)
        return FW_E_STATE;
    uint32_t off = sgi_get32(p), want = (uint32_t)p[4] | (uint32_t)p[5] << 8;
    if (want > FW_MAX_PAYLOAD || off > fw->image_bytes || want > fw->image_bytes - off)
        return FW_E_OFFSET;
    for (uint32_t i = 0; i < want; i++) {
        uint32_t w = (uint32_t)fw->ram[(off + i) / 4];
        out[i] = (uint8_t)(w >> (8 * ((off + i) % 4)));
    }
    *len = want;
    return FW_OK;
}

static int cmd_erase(fw_state *fw, const uint8_t *p, uint32_t n)
{
    if (n != 1 || (p[0] > 1 && p[0] != 255))
        return FW_E_LENGTH;
    for (int i = 0; i < 2; i++) {
        if (p[0] != 255 && p[0] != i)
            continue;
        if (fw_slot_erase(fw, i, fw_slot_capacity(fw->board)) != 0)
            return FW_E_FLASH;
        fw->slot[i].state = 0;
        fw->slot[i].length = 0;
        if (fw->target == i)
            fw->target = -1;
    }
    fw->decoded = 0;
    fw_slots_pick_active(fw);
    return FW_OK;
}

size_t fw_handle(fw_state *fw, const uint8_t *req, size_t len, uint8_t *resp, size_t cap)
{
    uint32_t out_len = 0;
    int st;
    uint8_t *out = resp + FW_RESP_HEADER;
    if (cap < FW_RESP_HEADER + FW_MAX_PAYLOAD)
        return 0;
    if (len < FW_REQ_HEADER) {
        st = FW_E_LENGTH;
    } else {
        uint32_t n = (uint32_t)req[2] | (uint32_t)req[3] << 8;
        const uint8_t *p = req + FW_REQ_HEADER;
        if (n != len - FW_REQ_HEADER || n > FW_MAX_PAYLOAD + 8) {
            st = FW_E_LENGTH;
        } else {
            switch (req[0]) {
            case FW_CMD_INFO: st = n ? FW_E_LENGTH : cmd_info(fw, out, &out_len); break;
            case FW_CMD_BEGIN: st = cmd_begin(fw, p, n); break;
            case FW_CMD_WRITE: st = cmd_write(fw, p, n); break;
            case FW_CMD_ACTIVATE: st = n ? FW_E_LENGTH : cmd_activate(fw); break;
            case FW_CMD_DECODE: st = cmd_decode(fw, p, n, out, &out_len); break;
            case FW_CMD_READ: st = cmd_read(fw, p, n, out, &out_len); break;
            case FW_CMD_ERASE: st = cmd_erase(fw, p, n); break;
            default: st = FW_E_COMMAND; break;
            }
        }
    }
    resp[0] = (uint8_t)((len ? req[0] : 0) | 0x80);
    resp[1] = len > 1 ? req[1] : 0;
    resp[2] = (uint8_t)st;
    resp[3] = 0;
    sgi_put16(resp + 4, out_len);
    return FW_RESP_HEADER + out_len;
}
