/*
 * fuzz_firmware - libFuzzer harness for the firmware core's command
 * handler: what a USB host can send is attacker-controlled.
 *
 * The input is a script of records {u8 op, u16 len, len bytes}:
 *   op 0  a raw request (any bytes) to fw_handle
 *   op 1  restart the device (RAM state lost, flash kept)
 *   op 2  the power fails after `len` more flash bytes are written
 *   op 3  WRITE the bytes at the offset the device has received so far
 *   op 4  BEGIN / WRITE / ACTIVATE the bytes as a stream, CRC correct
 * After every step: the response is well formed, the slot state is
 * consistent, and every flash access stayed inside the flash (the board
 * aborts otherwise).  ASan and UBSan catch the rest.
 */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "sgi_decoder.h"
#include "fw_core.h"

#define FLASH_SIZE (64u * 1024u)
#define SECTOR 4096u
#define RAM_BYTES ((uint32_t)SGI_DECODER_BUFFER_SIZE(33))

static uint8_t flash[FLASH_SIZE];
static int32_t ram[RAM_BYTES / 4];
static long budget = -1;
static fw_state fw;
static uint8_t resp[FW_RESP_HEADER + FW_MAX_PAYLOAD];

static void in_flash(uint32_t a, uint32_t n)
{
    if (a > FLASH_SIZE || n > FLASH_SIZE - a)
        abort(); /* the firmware asked for flash that does not exist */
}
static int f_read(void *c, uint32_t a, void *b, uint32_t n)
{
    (void)c;
    in_flash(a, n);
    memcpy(b, flash + a, n);
    return 0;
}
static int f_write(void *c, uint32_t a, const void *b, uint32_t n)
{
    (void)c;
    in_flash(a, n);
    for (uint32_t i = 0; i < n; i++) {
        if (budget == 0)
            return -1;
        if (budget > 0)
            budget--;
        flash[a + i] &= ((const uint8_t *)b)[i];
    }
    return 0;
}
static int f_erase(void *c, uint32_t a, uint32_t n)
{
    (void)c;
    in_flash(a, n);
    if ((a | n) & (SECTOR - 1))
        abort(); /* erase is by whole sectors */
    if (budget == 0)
        return -1;
    memset(flash + a, 0xFF, n);
    return 0;
}
static uint32_t cyc(void *c)
{
    (void)c;
    return 0;
}
static void lg(void *c, const char *m)
{
    (void)c;
    (void)m;
}
static const fw_board board = {0, FLASH_SIZE, SECTOR, f_read, f_write, f_erase, cyc, lg};

static void check_state(void)
{
    if (fw.active < -1 || fw.active > 1 || (fw.active >= 0 && fw.slot[fw.active].state != 2))
        abort();
    if (fw.target >= 0 && (fw.target == fw.active || fw.received > fw.want_length))
        abort();
}

static int request(const uint8_t *req, size_t n)
{
    size_t r = fw_handle(&fw, req, n, resp, sizeof resp);
    uint32_t len = (uint32_t)resp[4] | (uint32_t)resp[5] << 8;
    if (r < FW_RESP_HEADER || r > sizeof resp || r != FW_RESP_HEADER + len)
        abort();
    if (n > 0 && resp[0] != (req[0] | 0x80))
        abort();
    check_state();
    return resp[2];
}

static int command(uint8_t cmd, const uint8_t *payload, size_t n)
{
    static uint8_t req[FW_REQ_HEADER + FW_MAX_PAYLOAD + 8];
    if (n > FW_MAX_PAYLOAD + 8)
        return -1;
    req[0] = cmd;
    req[1] = 1;
    req[2] = (uint8_t)n;
    req[3] = (uint8_t)(n >> 8);
    if (n)
        memcpy(req + FW_REQ_HEADER, payload, n);
    return request(req, FW_REQ_HEADER + n);
}


static void write_at(uint32_t off, const uint8_t *d, size_t n)
{
    static uint8_t p[4 + FW_MAX_PAYLOAD];
    for (size_t done = 0; done < n; done += FW_MAX_PAYLOAD) {
        size_t c = n - done < FW_MAX_PAYLOAD ? n - done : FW_MAX_PAYLOAD;
        sgi_put32(p, off + (uint32_t)done);
        memcpy(p + 4, d + done, c);
        if (command(FW_CMD_WRITE, p, 4 + c) != FW_OK)
            return;
    }
}

static void flash_stream(const uint8_t *d, size_t n)
{
    uint8_t p[8];
    sgi_put32(p, (uint32_t)n);
    sgi_put32(p + 4, sgi_crc32(0, d, n));
    if (command(FW_CMD_BEGIN, p, 8) != FW_OK)
        return;
    write_at(0, d, n);
    command(FW_CMD_ACTIVATE, NULL, 0);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    memset(flash, 0xFF, sizeof flash);
    budget = -1;
    fw_init(&fw, &board, ram, RAM_BYTES);
    check_state();
    while (size >= 3) {
        uint8_t op = data[0] % 5;
        size_t n = (size_t)data[1] | (size_t)data[2] << 8;
        data += 3;
        size -= 3;
        if (n > size)
            n = size;
        switch (op) {
        case 0: request(data, n); break;
        case 1:
            budget = -1;
            fw_init(&fw, &board, ram, RAM_BYTES);
            check_state();
            break;
        case 2: budget = (long)n; n = 0; break;
        case 3: write_at(fw.target >= 0 ? fw.received : 0, data, n); break;
        default: flash_stream(data, n); break;
        }
        data += n;
        size -= n;
    }
    return 0;
}
