/* test_firmware - the firmware core on the host board: A/B slots, every
 * command, power cuts at any point of a transfer, bad streams. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "board_host.h"
#include "sgi_decoder.h"
#include "fw_core.h"
#include "helpers.h"
#include "bitstream.h"
#include "mask_coder.h"

/* the flash file, in this process's own temporary directory */
static const char *flash_file(void)
{
    static char p[1024];
    if (!p[0])
        snprintf(p, sizeof p, "%s", th_tmp("flash.bin"));
    return p;
}
#define FLASH flash_file()
#define FLASH_SIZE (256 * 1024)
#define SECTOR 4096
#define RAM_BYTES (SGI_DECODER_BUFFER_SIZE(129))

static int32_t ram[RAM_BYTES / 4];
static fw_board board;
static fw_host_flash flash;
static fw_state fw;
static uint8_t resp[FW_RESP_HEADER + FW_MAX_PAYLOAD];

static void boot(int fresh)
{
    if (fresh)
        remove(FLASH);
    assert_int_equal(fw_host_board_open(&board, &flash, FLASH, FLASH_SIZE, SECTOR), 0);
    fw_init(&fw, &board, ram, RAM_BYTES);
}

static void power_off(void)
{
    fw_host_board_close(&flash);
}

/* send one command; returns the status, payload in resp + 6 */
static int cmd(uint8_t c, const void *payload, uint16_t n)
{
    uint8_t req[FW_REQ_HEADER + FW_MAX_PAYLOAD + 8];
    req[0] = c;
    req[1] = 7;
    req[2] = (uint8_t)n;
    req[3] = (uint8_t)(n >> 8);
    if (n)
        memcpy(req + 4, payload, n);
    size_t r = fw_handle(&fw, req, FW_REQ_HEADER + n, resp, sizeof resp);
    assert_true(r >= FW_RESP_HEADER);
    assert_int_equal(resp[0], c | 0x80);
    assert_int_equal(resp[1], 7);
    return resp[2];
}


static int begin(uint32_t len, uint32_t crc)
{
    uint8_t p[8];
    for (int i = 0; i < 4; i++)
        p[i] = (uint8_t)(len >> (8 * i)), p[4 + i] = (uint8_t)(crc >> (8 * i));
    return cmd(FW_CMD_BEGIN, p, 8);
}

/* write s from `from` to the end in 700-byte chunks */
static int write_from(const uint8_t *s, size_t len, size_t from)
{
    uint8_t q[4 + 700];
    for (size_t off = from; off < len; off += 700) {
        size_t n = len - off < 700 ? len - off : 700;
        for (int i = 0; i < 4; i++)
            q[i] = (uint8_t)(off >> (8 * i));
        memcpy(q + 4, s + off, n);
        int st = cmd(FW_CMD_WRITE, q, (uint16_t)(4 + n));
        if (st)
            return st;
    }
    return FW_OK;
}

/* write the first `upto` bytes of s; the first failing status */
static int write_stream(const uint8_t *s, size_t upto)
{
    return write_from(s, upto, 0);
}

static int flash_stream(const uint8_t *s, size_t len)
{
    int st = begin((uint32_t)len, sgi_crc32(0, s, len));
    if (!st)
        st = write_stream(s, len);
    if (!st)
        st = cmd(FW_CMD_ACTIVATE, NULL, 0);
    return st;
}

/* the CRC of the host decoder's samples, as the device computes it */
static uint32_t host_checksum(const uint8_t *s, size_t len, unsigned level)
{
    sgi_info info;
    sgi_read_header(s, len, &info);
    uint32_t n = sgi_level_grid(&info, level == 255 ? info.levels : level);
    int32_t *buf = malloc(SGI_DECODER_BUFFER_SIZE(n));
    sgi_decoder d;
    sgi_image img;
    assert_int_equal(sgi_decoder_init(&d, buf, SGI_DECODER_BUFFER_SIZE(n), level == 255 ? SGI_LEVEL_FINEST : level), 0);
    sgi_decoder_feed(&d, s, len);
    assert_int_equal(sgi_decoder_finish(&d, &img), SGI_OK);
    uint32_t c = 0;
    for (uint32_t i = 0; i < n * n * 3; i++) {
        uint8_t le[4] = {(uint8_t)buf[i], (uint8_t)(buf[i] >> 8), (uint8_t)(buf[i] >> 16), (uint8_t)(buf[i] >> 24)};
        c = sgi_crc32(c, le, 4);
    }
    free(buf);
    return c;
}

static int active(void)
{
    assert_int_equal(cmd(FW_CMD_INFO, NULL, 0), FW_OK);
    return resp[6 + 2] == 255 ? -1 : resp[6 + 2];
}

static uint32_t device_checksum(uint8_t level)
{
    assert_int_equal(cmd(FW_CMD_DECODE, &level, 1), FW_OK);
    return sgi_get32(resp + 6 + 28);
}

static uint8_t *stream_a, *stream_b;
static size_t len_a, len_b;

static int setup(void **state)
{
    (void)state;
    stream_a = th_encode_shape(GIM_BLOB, 129, 5000, 0, &len_a);
    stream_b = th_encode_shape(GIM_SUPERQUADRIC, 129, 9000, 0, &len_b);
    return 0;
}

static int teardown(void **state)
{
    (void)state;
    free(stream_a);
    free(stream_b);
    remove(FLASH);
    return 0;
}

static void flash_and_decode(void **state)
{
    (void)state;
    boot(1);
    assert_int_equal(active(), -1);
    /* two slots of half the flash each, less a sector of records */
    assert_int_equal(sgi_get32(resp + 6 + 8), FLASH_SIZE / 2 - SECTOR);
    uint8_t fit = 255;
    assert_int_equal(cmd(FW_CMD_DECODE, &fit, 1), FW_E_NO_ACTIVE);
    assert_int_equal(flash_stream(stream_a, len_a), FW_OK);
    assert_int_equal(active(), 0);
    assert_int_equal(device_checksum(255), host_checksum(stream_a, len_a, 255));
    assert_int_equal(resp[6] | resp[7] << 8, 129);
    /* read back the first samples of the decoded image */
    uint8_t rd[6] = {0, 0, 0, 0, 0, 1}; /* offset 0, 256 bytes */
    assert_int_equal(cmd(FW_CMD_READ, rd, 6), FW_OK);
    assert_int_equal(resp[4] | resp[5] << 8, 256);
    assert_memory_equal(resp + 6, ram, 256);
    /* a coarser level */
    assert_int_equal(device_checksum(3), host_checksum(stream_a, len_a, 3));
    power_off();
    /* after a restart the stream is still there */
    boot(0);
    assert_int_equal(active(), 0);
    assert_int_equal(device_checksum(255), host_checksum(stream_a, len_a, 255));
    power_off();
}

/* A power cut at any point of a new transfer, even inside the commit
 * record, leaves the old stream active and intact after a restart. */
static void power_cut_keeps_old_stream(void **state)
{
    (void)state;
    boot(1);
    assert_int_equal(flash_stream(stream_a, len_a), FW_OK);
    uint32_t want = host_checksum(stream_a, len_a, 255);
    power_off();
    long cuts[] = {0, 1, 1000, (long)len_b / 2, (long)len_b - 1, (long)len_b, (long)len_b + 10};
    for (size_t i = 0; i < sizeof cuts / sizeof *cuts; i++) {
        boot(0);
        flash.write_budget = cuts[i];
        flash_stream(stream_b, len_b); /* fails somewhere */
        power_off();
        boot(0);
        assert_int_equal(active(), 0);
        assert_int_equal(device_checksum(255), want);
        power_off();
    }
    /* Inside the commit record (the transfer writes its 16-byte begin
     * record, the stream, then the 20-byte commit record): a commit cut
     * anywhere leaves the old stream active, a whole one makes the new
     * stream active; either way exactly one is, and it decodes. */
    long commit = 16 + (long)len_b;
    for (long k = 0; k <= 20; k++) {
        boot(0);
        flash.write_budget = commit + k;
        int st = flash_stream(stream_b, len_b);
        power_off();
        boot(0);
        if (k < 20) {
            assert_int_not_equal(st, FW_OK);
            assert_int_equal(active(), 0);
            assert_int_equal(device_checksum(255), want);
        } else {
            assert_int_equal(active(), 1);
            assert_int_equal(device_checksum(255), host_checksum(stream_b, len_b, 255));
            /* back to the old stream for the cuts that follow */
            assert_int_equal(cmd(FW_CMD_ERASE, (const uint8_t[]){1}, 1), FW_OK);
            assert_int_equal(active(), 0);
        }
        power_off();
    }
    /* and the retry then succeeds */
    boot(0);
    assert_int_equal(flash_stream(stream_b, len_b), FW_OK);
    assert_int_equal(active(), 1);
    assert_int_equal(device_checksum(255), host_checksum(stream_b, len_b, 255));
    /* a third stream replaces the older slot, not the active one */
    assert_int_equal(flash_stream(stream_a, len_a), FW_OK);
    assert_int_equal(active(), 0);
    power_off();
}

static void resume_and_retry(void **state)
{
    (void)state;
    boot(1);
    assert_int_equal(begin((uint32_t)len_a, sgi_crc32(0, stream_a, len_a)), FW_OK);
    assert_int_equal(write_stream(stream_a, 2100), FW_OK);
    assert_int_equal(cmd(FW_CMD_INFO, NULL, 0), FW_OK);
    uint32_t got = sgi_get32(resp + 6 + 24);
    assert_int_equal(got, 2100);
    /* a chunk sent twice is harmless; a gap is refused */
    uint8_t p[4 + 100];
    memset(p, 0, 4);
    memcpy(p + 4, stream_a, 100);
    assert_int_equal(cmd(FW_CMD_WRITE, p, sizeof p), FW_OK);
    /* a gap inside the stream: 500 bytes past what arrived */
    assert_true(got + 500 + 100 < len_a);
    p[0] = (uint8_t)(got + 500), p[1] = (uint8_t)((got + 500) >> 8);
    assert_int_equal(cmd(FW_CMD_WRITE, p, sizeof p), FW_E_OFFSET);
    /* and past the end of the stream */
    p[0] = 0x10, p[1] = 0x27; /* offset 10000 */
    assert_int_equal(cmd(FW_CMD_WRITE, p, sizeof p), FW_E_OFFSET);
    assert_int_equal(cmd(FW_CMD_ACTIVATE, NULL, 0), FW_E_INCOMPLETE);
    /* resume from what the device has */
    assert_int_equal(write_from(stream_a, len_a, got), FW_OK);
    assert_int_equal(cmd(FW_CMD_ACTIVATE, NULL, 0), FW_OK);
    assert_int_equal(active(), 0);
    power_off();
}

/* A transfer cut by a power loss is found again after the restart, with
 * at most what surely reached the flash, and resumes from there. */
static void resume_after_power_cut(void **state)
{
    (void)state;
    boot(1);
    assert_int_equal(flash_stream(stream_a, len_a), FW_OK);
    power_off();
    long cuts[] = {16 + 1500, 16 + (long)len_b - 1};
    for (size_t i = 0; i < sizeof cuts / sizeof *cuts; i++) {
        boot(0);
        flash.write_budget = cuts[i]; /* the begin record, then part of the data */
        uint32_t crc = sgi_crc32(0, stream_b, len_b);
        assert_int_equal(begin((uint32_t)len_b, crc), FW_OK);
        assert_int_not_equal(write_stream(stream_b, len_b), FW_OK);
        power_off();
        boot(0);
        assert_int_equal(cmd(FW_CMD_INFO, NULL, 0), FW_OK);
        uint32_t got = sgi_get32(resp + 6 + 24);
        assert_true(got > 0 && got < (uint32_t)(cuts[i] - 16));
        assert_int_equal(sgi_get32(resp + 6 + 28), len_b);
        assert_int_equal(sgi_get32(resp + 6 + 32), crc);
        assert_int_equal(resp[6 + 2], 0); /* the old stream is still the active one */
        assert_int_equal(write_from(stream_b, len_b, got), FW_OK);
        assert_int_equal(cmd(FW_CMD_ACTIVATE, NULL, 0), FW_OK);
        assert_int_equal(active(), 1);
        assert_int_equal(device_checksum(255), host_checksum(stream_b, len_b, 255));
        /* back to stream a in slot 0 for the next round */
        assert_int_equal(flash_stream(stream_a, len_a), FW_OK);
        assert_int_equal(active(), 0);
        power_off();
    }
    /* a transfer refused at activation does not come back after a restart */
    boot(0);
    assert_int_equal(begin((uint32_t)len_b, 0x12345678), FW_OK);
    assert_int_equal(write_stream(stream_b, len_b), FW_OK);
    assert_int_equal(cmd(FW_CMD_ACTIVATE, NULL, 0), FW_E_CRC);
    power_off();
    boot(0);
    assert_int_equal(cmd(FW_CMD_INFO, NULL, 0), FW_OK);
    assert_int_equal(sgi_get32(resp + 6 + 28), 0);
    assert_int_equal(cmd(FW_CMD_ACTIVATE, NULL, 0), FW_E_STATE);
    power_off();
}

/* the flash file of another size is refused, not overwritten */
static void foreign_flash_file_kept(void **state)
{
    (void)state;
    FILE *f = fopen(FLASH, "wb");
    assert_non_null(f);
    fputs("not a flash image", f);
    fclose(f);
    fw_board b;
    fw_host_flash fl;
    assert_int_equal(fw_host_board_open(&b, &fl, FLASH, FLASH_SIZE, SECTOR), -2);
    f = fopen(FLASH, "rb");
    char buf[32] = {0};
    assert_non_null(fgets(buf, sizeof buf, f));
    fclose(f);
    assert_string_equal(buf, "not a flash image");
    remove(FLASH);
}

static void bad_streams_refused(void **state)
{
    (void)state;
    boot(1);
    assert_int_equal(flash_stream(stream_a, len_a), FW_OK);
    /* announced CRC does not match the bytes */
    assert_int_equal(begin((uint32_t)len_b, 0x12345678), FW_OK);
    assert_int_equal(write_stream(stream_b, len_b), FW_OK);
    assert_int_equal(cmd(FW_CMD_ACTIVATE, NULL, 0), FW_E_CRC);
    /* too large for a slot */
    assert_int_equal(begin(fw_slot_capacity(&board) + 1, 0), FW_E_TOO_LARGE);
    assert_int_equal(begin(0, 0), FW_E_STREAM);
    /* a truncated stream, with its own (correct) CRC: not a whole sgi stream */
    assert_int_equal(flash_stream(stream_b, len_b / 2), FW_E_STREAM);
    /* a corrupt file, sent intact: its own CRC fails */
    uint8_t *flip = malloc(len_b);
    memcpy(flip, stream_b, len_b);
    flip[len_b - 10] ^= 1;
    assert_int_equal(flash_stream(flip, len_b), FW_E_STREAM_CRC);
    free(flip);
    /* not an sgi stream at all */
    uint8_t junk[3000];
    for (size_t i = 0; i < sizeof junk; i++)
        junk[i] = (uint8_t)(i * 7 + 3);
    assert_int_equal(flash_stream(junk, sizeof junk), FW_E_STREAM);
    /* malformed requests */
    assert_int_equal(cmd(0x42, NULL, 0), FW_E_COMMAND);
    assert_int_equal(cmd(FW_CMD_BEGIN, junk, 3), FW_E_LENGTH);
    assert_int_equal(cmd(FW_CMD_WRITE, junk, 10), FW_E_STATE);
    uint8_t rd[6] = {0xFF, 0xFF, 0xFF, 0x00, 0, 1};
    assert_int_equal(cmd(FW_CMD_READ, rd, 6), FW_E_STATE);
    /* the good stream survived all of it */
    assert_int_equal(active(), 0);
    assert_int_equal(device_checksum(255), host_checksum(stream_a, len_a, 255));
    assert_int_equal(cmd(FW_CMD_READ, rd, 6), FW_E_OFFSET);
    /* erase */
    uint8_t both = 255;
    assert_int_equal(cmd(FW_CMD_ERASE, &both, 1), FW_OK);
    assert_int_equal(active(), -1);
    power_off();
}

/* flip one bit of the flash file at `at`, the device off */
static void damage(long at)
{
    FILE *f = fopen(FLASH, "r+b");
    assert_non_null(f);
    assert_int_equal(fseek(f, at, SEEK_SET), 0);
    int c = fgetc(f);
    assert_int_equal(fseek(f, at, SEEK_SET), 0);
    fputc(c ^ 0x10, f);
    fclose(f);
}

/* A stream damaged at rest in flash (a bit of its data, or of its commit
 * record) no longer counts: after a restart the other slot's stream is
 * the active one, and decodes; with both damaged, none is. */
static void damage_at_rest(void **state)
{
    (void)state;
    uint32_t want_a = host_checksum(stream_a, len_a, 255), want_b = host_checksum(stream_b, len_b, 255);
    const long data1 = FLASH_SIZE / 2 + SECTOR, record1 = FLASH_SIZE / 2;
    long hits[] = {data1, data1 + (long)len_b - 1, record1 + 4, record1 + 8, record1 + 19};
    for (size_t i = 0; i < sizeof hits / sizeof *hits; i++) {
        boot(1);
        assert_int_equal(flash_stream(stream_a, len_a), FW_OK);
        assert_int_equal(flash_stream(stream_b, len_b), FW_OK);
        assert_int_equal(active(), 1);
        power_off();
        boot(0); /* whole after a restart */
        assert_int_equal(active(), 1);
        assert_int_equal(device_checksum(255), want_b);
        power_off();
        damage(hits[i]);
        boot(0);
        if (active() != 0)
            fail_msg("damage at byte %ld: slot %d active, want 0", hits[i], active());
        assert_int_not_equal(resp[6 + 4], 2);          /* slot 1 is not valid (at most a */
        assert_int_equal(sgi_get32(resp + 6 + 16), 0); /* transfer to resume), with no length */
        assert_int_equal(device_checksum(255), want_a);
        power_off();
    }
    damage(SECTOR + (long)len_a / 2); /* slot 0's data too: nothing is left */
    boot(0);
    assert_int_equal(active(), -1);
    uint8_t fit = 255;
    assert_int_equal(cmd(FW_CMD_DECODE, &fit, 1), FW_E_NO_ACTIVE);
    /* a new stream goes in and decodes */
    assert_int_equal(flash_stream(stream_b, len_b), FW_OK);
    assert_int_equal(device_checksum(255), want_b);
    power_off();
}

/* Each command's bounds, at them and one past: the length of every
 * payload, WRITE's offsets against what arrived and the announced length,
 * READ's against the decoded image, ERASE's slots, BEGIN's capacity. */
/* A stream of two parts, the first with a hole mask: each part decodes on
 * the device as on the host, its holes out of the bounding box; a part past
 * the last is refused; two parts out of order are not a stream. */
static void parts_decode(void **state)
{
    (void)state;
    uint8_t hole[129 * 129] = {0};
    for (int y = 40; y < 60; y++)
        for (int x = 30; x < 45; x++)
            hole[y * 129 + x] = 1;
    size_t mlen, l0, l1;
    uint8_t *mask = sgi_mask_encode(hole, 7, &mlen);
    uint8_t *p0 = sgi_write_part(stream_a, len_a, 0, 2, 7, mask, mlen, &l0);
    uint8_t *p1 = sgi_write_part(stream_b, len_b, 1, 2, 0, NULL, 0, &l1);
    uint8_t *file = malloc(l0 + l1);
    memcpy(file, p0, l0);
    memcpy(file + l0, p1, l1);
    boot(1);
    assert_int_equal(flash_stream(file, l0 + l1), FW_OK);
    uint8_t req[2] = {255, 0};
    assert_int_equal(cmd(FW_CMD_DECODE, req, 2), FW_OK);
    assert_int_equal(sgi_get32(resp + 6 + 28), host_checksum(p0, l0, 255));
    assert_int_equal(sgi_get16(resp + 6 + 56), 0);
    assert_int_equal(sgi_get16(resp + 6 + 58), 2);
    /* the box of the samples outside the hole, not SGI_HOLE's */
    assert_true((int32_t)sgi_get32(resp + 6 + 4) > -(1 << 21));
    req[1] = 1;
    assert_int_equal(cmd(FW_CMD_DECODE, req, 2), FW_OK);
    assert_int_equal(sgi_get32(resp + 6 + 28), host_checksum(p1, l1, 255));
    assert_int_equal(sgi_get16(resp + 6 + 56), 1);
    req[1] = 2;
    assert_int_equal(cmd(FW_CMD_DECODE, req, 2), FW_E_PART);
    /* the parts swapped: refused whole */
    memcpy(file, p1, l1);
    memcpy(file + l1, p0, l0);
    assert_int_equal(flash_stream(file, l0 + l1), FW_E_STREAM);
    /* the first part alone: parts missing */
    assert_int_equal(flash_stream(p0, l0), FW_E_STREAM);
    free(file);
    free(p0);
    free(p1);
    free(mask);
}

static void command_bounds(void **state)
{
    (void)state;
    boot(1);
    uint8_t p[FW_MAX_PAYLOAD + 8] = {0};
    /* payload sizes: each fixed one exact */
    assert_int_equal(cmd(FW_CMD_INFO, p, 1), FW_E_LENGTH);
    assert_int_equal(cmd(FW_CMD_BEGIN, p, 7), FW_E_LENGTH);
    assert_int_equal(cmd(FW_CMD_BEGIN, p, 9), FW_E_LENGTH);
    assert_int_equal(cmd(FW_CMD_WRITE, p, 3), FW_E_LENGTH);
    assert_int_equal(cmd(FW_CMD_ACTIVATE, p, 1), FW_E_LENGTH);
    assert_int_equal(cmd(FW_CMD_DECODE, p, 0), FW_E_LENGTH);
    assert_int_equal(cmd(FW_CMD_DECODE, p, 3), FW_E_LENGTH);
    assert_int_equal(cmd(FW_CMD_READ, p, 5), FW_E_LENGTH);
    assert_int_equal(cmd(FW_CMD_READ, p, 7), FW_E_LENGTH);
    assert_int_equal(cmd(FW_CMD_ERASE, p, 0), FW_E_LENGTH);
    assert_int_equal(cmd(FW_CMD_ERASE, p, 2), FW_E_LENGTH);
    /* a message's own length field against its size */
    uint8_t req[8] = {FW_CMD_INFO, 7, 1, 0, 0}, r[FW_RESP_HEADER + FW_MAX_PAYLOAD];
    assert_int_equal(fw_handle(&fw, req, 4, r, sizeof r), FW_RESP_HEADER);
    assert_int_equal(r[2], FW_E_LENGTH);
    assert_int_equal(fw_handle(&fw, req, 3, r, sizeof r), FW_RESP_HEADER);
    assert_int_equal(r[2], FW_E_LENGTH);
    assert_int_equal(fw_handle(&fw, req, 4, r, sizeof r - 1), 0); /* no room for an answer */
    req[2] = 0; /* a byte more than the length field says */
    assert_int_equal(fw_handle(&fw, req, 5, r, sizeof r), FW_RESP_HEADER);
    assert_int_equal(r[2], FW_E_LENGTH);
    assert_int_equal(fw_handle(&fw, req, 4, r, sizeof r), FW_RESP_HEADER + FW_INFO_SIZE);
    assert_int_equal(r[2], FW_OK);
    /* ERASE: slots 0, 1 and 255 */
    for (int slot = 0; slot < 256; slot++) {
        uint8_t e = (uint8_t)slot;
        int want = slot == 0 || slot == 1 || slot == 255 ? FW_OK : FW_E_LENGTH;
        if (cmd(FW_CMD_ERASE, &e, 1) != want)
            fail_msg("ERASE %d: status %d, want %d", slot, resp[2], want);
    }
    /* BEGIN: a slot's capacity exactly, not a byte more */
    uint32_t cap = fw_slot_capacity(&board);
    assert_int_equal(begin(cap + 1, 0), FW_E_TOO_LARGE);
    assert_int_equal(begin(cap, 0), FW_OK);
    /* WRITE: in order from 0, again over what arrived, never past the
     * announced length */
    assert_int_equal(begin((uint32_t)len_a, sgi_crc32(0, stream_a, len_a)), FW_OK);
    uint8_t q[4 + 700];
    memcpy(q + 4, stream_a, 700);
    sgi_put32(q, 1);
    assert_int_equal(cmd(FW_CMD_WRITE, q, 4 + 10), FW_E_OFFSET); /* past what arrived (0) */
    sgi_put32(q, 0);
    assert_int_equal(cmd(FW_CMD_WRITE, q, 4 + 700), FW_OK);
    assert_int_equal(cmd(FW_CMD_INFO, NULL, 0), FW_OK);
    assert_int_equal(sgi_get32(resp + 6 + 24), 700);
    sgi_put32(q, 701);
    assert_int_equal(cmd(FW_CMD_WRITE, q, 4 + 10), FW_E_OFFSET);
    sgi_put32(q, 100); /* a retried chunk inside what arrived */
    memcpy(q + 4, stream_a + 100, 10);
    assert_int_equal(cmd(FW_CMD_WRITE, q, 4 + 10), FW_OK);
    assert_int_equal(cmd(FW_CMD_INFO, NULL, 0), FW_OK);
    assert_int_equal(sgi_get32(resp + 6 + 24), 700); /* not moved back */
    assert_int_equal(cmd(FW_CMD_ACTIVATE, NULL, 0), FW_E_INCOMPLETE);
    assert_int_equal(write_from(stream_a, len_a - 1, 700), FW_OK);
    assert_int_equal(cmd(FW_CMD_ACTIVATE, NULL, 0), FW_E_INCOMPLETE); /* one byte short */
    /* the last byte, then one past the end */
    sgi_put32(q, (uint32_t)len_a - 1);
    q[4] = stream_a[len_a - 1];
    q[5] = 0;
    assert_int_equal(cmd(FW_CMD_WRITE, q, 4 + 2), FW_E_OFFSET);
    assert_int_equal(cmd(FW_CMD_WRITE, q, 4 + 1), FW_OK);
    sgi_put32(q, (uint32_t)len_a);
    assert_int_equal(cmd(FW_CMD_WRITE, q, 4 + 1), FW_E_OFFSET);
    assert_int_equal(cmd(FW_CMD_ACTIVATE, NULL, 0), FW_OK);
    assert_int_equal(cmd(FW_CMD_ACTIVATE, NULL, 0), FW_E_STATE); /* the transfer is over */
    assert_int_equal(cmd(FW_CMD_WRITE, q, 4 + 1), FW_E_STATE);
    /* READ: nothing before a decode, then inside the image only */
    uint8_t rd[6] = {0, 0, 0, 0, 0, 1};
    assert_int_equal(cmd(FW_CMD_READ, rd, 6), FW_E_STATE);
    uint32_t bytes = 129 * 129 * 12;
    uint8_t fit = 255;
    assert_int_equal(cmd(FW_CMD_DECODE, &fit, 1), FW_OK);
    assert_int_equal(sgi_get32(resp + 6 + 36), bytes);
    struct {
        uint32_t off, len;
        int st;
    } reads[] = {{0, FW_MAX_PAYLOAD, FW_OK}, {0, FW_MAX_PAYLOAD + 1, FW_E_OFFSET}, {bytes - 4, 4, FW_OK},
                 {bytes - 4, 5, FW_E_OFFSET}, {bytes, 0, FW_OK},  {bytes + 1, 0, FW_E_OFFSET},
                 {0xFFFFFFFFu, 2, FW_E_OFFSET}, {bytes - 1, 1, FW_OK}};
    for (size_t i = 0; i < sizeof reads / sizeof *reads; i++) {
        sgi_put32(rd, reads[i].off);
        rd[4] = (uint8_t)reads[i].len, rd[5] = (uint8_t)(reads[i].len >> 8);
        int st = cmd(FW_CMD_READ, rd, 6);
        if (st != reads[i].st)
            fail_msg("READ %u + %u: status %d, want %d", reads[i].off, reads[i].len, st, reads[i].st);
        if (st == FW_OK) {
            assert_int_equal(resp[4] | resp[5] << 8, reads[i].len);
            assert_memory_equal(resp + 6, (uint8_t *)ram + reads[i].off, reads[i].len);
        }
    }
    /* DECODE: a level past the stream's is the decoder's refusal */
    uint8_t lv = 6; /* 129 x 129 has 5 levels */
    assert_int_equal(cmd(FW_CMD_DECODE, &lv, 1), FW_E_MEMORY);
    assert_int_equal((int8_t)resp[6 + 3], SGI_ERR_ARG);
    lv = 5;
    assert_int_equal(cmd(FW_CMD_DECODE, &lv, 1), FW_OK);
    /* a new stream activated forgets the decode of the old one */
    assert_int_equal(flash_stream(stream_b, len_b), FW_OK);
    assert_int_equal(cmd(FW_CMD_READ, rd, 6), FW_E_STATE);
    assert_int_equal(cmd(FW_CMD_DECODE, &fit, 1), FW_OK);
    /* ERASE forgets the decode */
    uint8_t e = 0;
    assert_int_equal(cmd(FW_CMD_ERASE, &e, 1), FW_OK);
    assert_int_equal(cmd(FW_CMD_READ, rd, 6), FW_E_STATE);
    power_off();
}

/* with little RAM the device decodes the finest level that fits */
static void small_ram(void **state)
{
    (void)state;
    boot(1);
    fw_init(&fw, &board, ram, (uint32_t)SGI_DECODER_BUFFER_SIZE(65));
    assert_int_equal(flash_stream(stream_a, len_a), FW_OK);
    assert_int_equal(cmd(FW_CMD_INFO, NULL, 0), FW_OK);
    assert_int_equal(resp[6 + 6] | resp[6 + 7] << 8, 65);
    uint8_t fit = 255, finest = 5; /* 129 x 129 with 5 levels */
    assert_int_equal(cmd(FW_CMD_DECODE, &fit, 1), FW_OK);
    assert_int_equal(resp[6] | resp[7] << 8, 65);
    assert_int_equal(cmd(FW_CMD_DECODE, &finest, 1), FW_E_MEMORY);
    assert_int_equal((int8_t)resp[6 + 3], SGI_ERR_BUFFER);
    power_off();
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(flash_and_decode),
        cmocka_unit_test(power_cut_keeps_old_stream),
        cmocka_unit_test(resume_and_retry),
        cmocka_unit_test(resume_after_power_cut),
        cmocka_unit_test(foreign_flash_file_kept),
        cmocka_unit_test(bad_streams_refused),
        cmocka_unit_test(small_ram),
        cmocka_unit_test(damage_at_rest),
        cmocka_unit_test(command_bounds),
        cmocka_unit_test(parts_decode),
    };
    return cmocka_run_group_tests_name("firmware core", tests, setup, teardown);
}
