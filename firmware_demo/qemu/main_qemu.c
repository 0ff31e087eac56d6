/*
 * main_qemu.c - the firmware on an emulated Cortex-M4 (QEMU mps2-an386).
 *
 * The transport is semihosting: the command line names a bitstream on the
 * host; the firmware receives it in chunks through the same commands a USB
 * host would send (BEGIN, WRITE, ACTIVATE), decodes the active slot in its
 * fixed RAM and prints grid, level, bounding box, the checksum of the
 * reconstruction and the cycle count.
 * Command line: FILE.sgi [LEVEL] ... (several files are flashed in turn).
 *
 * Serve mode, `--serve FLASH [POWERCUT]`: the device behind the USB
 * emulator (sgi-usb-emu --qemu).  The flash lives in the host file FLASH,
 * and every request arrives framed on UART0 (fw_protocol.h) and is
 * answered there, by the same fw_core as everywhere.
 */
#include <stdint.h>

#include "board_qemu.h"
#include "sgi_decoder.h"
#include "fmt.h"
#include "fw_core.h"
#include "semihost.h"
#include "uart.h"

#ifndef RAM_SIZE
#define RAM_SIZE (256u * 1024u)
#endif
/* the decoder buffer: all RAM but what the state, stack and the rest need */
#define RESERVE (24u * 1024u)
#define RAM_BYTES (RAM_SIZE - RESERVE)

static int32_t ram[RAM_BYTES / 4];
static fw_state fw;
static uint8_t req[FW_REQ_HEADER + FW_MAX_PAYLOAD + 8], resp[FW_RESP_HEADER + FW_MAX_PAYLOAD];



static int command(uint8_t c, uint16_t n)
{
    req[0] = c;
    req[1] = 0;
    req[2] = (uint8_t)n;
    req[3] = (uint8_t)(n >> 8);
    fw_handle(&fw, req, FW_REQ_HEADER + n, resp, sizeof resp);
    return resp[2];
}


/* send a host file to the device as a USB host would */
static int flash_file(const char *path)
{
    int fd = semihost_open(path, 0);
    if (fd < 0)
        return -1;
    long len = semihost_flen(fd);
    uint32_t crc = 0;
    uint8_t *chunk = req + FW_REQ_HEADER + 4;
    for (long off = 0; off < len; off += FW_MAX_PAYLOAD) { /* first pass: the CRC */
        uint32_t n = (uint32_t)(len - off < FW_MAX_PAYLOAD ? len - off : FW_MAX_PAYLOAD);
        if (semihost_read(fd, chunk, n) != (int)n)
            return -1;
        crc = sgi_crc32(crc, chunk, n);
    }
    semihost_close(fd);
    sgi_put32(req + FW_REQ_HEADER, (uint32_t)len);
    sgi_put32(req + FW_REQ_HEADER + 4, crc);
    int st = command(FW_CMD_BEGIN, 8);
    fd = semihost_open(path, 0);
    for (long off = 0; !st && off < len; off += FW_MAX_PAYLOAD) {
        uint32_t n = (uint32_t)(len - off < FW_MAX_PAYLOAD ? len - off : FW_MAX_PAYLOAD);
        if (semihost_read(fd, chunk, n) != (int)n)
            return -1;
        sgi_put32(req + FW_REQ_HEADER, (uint32_t)off);
        st = command(FW_CMD_WRITE, (uint16_t)(4 + n));
    }
    semihost_close(fd);
    return st ? st : command(FW_CMD_ACTIVATE, 0);
}

/* the request a frame carries; a longer one is read and refused */
static uint32_t get_request(void)
{
    while (uart_getc() != FW_SERIAL_REQ)
        ;
    uint32_t n = uart_getc();
    n |= (uint32_t)uart_getc() << 8;
    for (uint32_t i = 0; i < n; i++) {
        uint8_t c = uart_getc();
        if (i < sizeof req)
            req[i] = c;
    }
    return n <= sizeof req ? n : 0;
}

static int serve(const char *flash, long powercut)
{
    if (board_qemu_persist(flash, powercut) != 0) {
        semihost_puts("firmware: cannot open the flash file\n");
        return 2;
    }
    fw_init(&fw, board_qemu(), ram, RAM_BYTES);
    uart_init();
    for (;;) {
        uint32_t n = get_request();
        size_t m = fw_handle(&fw, req, n, resp, sizeof resp);
        uart_putc(FW_SERIAL_RESP);
        uart_putc((uint8_t)m);
        uart_putc((uint8_t)(m >> 8));
        for (size_t i = 0; i < m; i++)
            uart_putc(resp[i]);
    }
}

/* Decode part `part` of the active stream at `level` and say so on one
 * line; *parts: the stream's.  Returns 1 on a failure. */
static int decode_line(const char *file, uint8_t level, unsigned part, unsigned *parts)
{
    static char line[200];
    char *p = put_s(line, "firmware: ");
    p = put_s(p, file);
    req[FW_REQ_HEADER] = level;
    req[FW_REQ_HEADER + 1] = (uint8_t)part;
    int st = command(FW_CMD_DECODE, part ? 2 : 1);
    const uint8_t *r = resp + FW_RESP_HEADER;
    if (st != 0) {
        p = put_s(p, ": decode failed, status ");
        p = put_i(p, st);
        p = put_s(p, " decoder ");
        p = put_i(p, (int8_t)r[3]);
    } else {
        *parts = r[58] | r[59] << 8;
        if (*parts > 1) {
            p = put_s(p, ": part ");
            p = put_u(p, part + 1);
            p = put_s(p, " of ");
            p = put_u(p, *parts);
        }
        p = put_s(p, ": grid ");
        p = put_u(p, (uint32_t)(r[0] | r[1] << 8));
        p = put_s(p, " level ");
        p = put_u(p, r[2]);
        p = put_s(p, " bbox");
        for (int k = 0; k < 6; k++) {
            *p++ = ' ';
            p = put_i(p, (int32_t)sgi_get32(r + 4 + 4 * k));
        }
        p = put_s(p, " checksum ");
        p = put_x(p, sgi_get32(r + 28));
        p = put_s(p, " cycles ");
        p = put_u(p, sgi_get32(r + 32));
    }
    put_s(p, "\n")[0] = 0;
    semihost_puts(line);
    return st != 0;
}

/* non-zero when the words are the same */
static int same(const char *a, const char *b)
{
    while (*a && *a == *b)
        a++, b++;
    return *a == *b;
}

int main(void)
{
    static char cmdline[512], line[200];
    char *argv[16];
    cycles_start();
    if (semihost_cmdline(cmdline, sizeof cmdline) != 0) {
        semihost_puts("firmware: no command line\n");
        return 2;
    }
    int argc = split_words(cmdline, argv, 16), failures = 0;
    if (argc >= 3 && same(argv[1], "--serve")) {
        uint32_t cut = 0;
        if (argc > 3 && parse_u32(argv[3], &cut) != 0) {
            semihost_puts("firmware: --serve FLASH [POWERCUT]: POWERCUT is a byte count\n");
            return 2;
        }
        return serve(argv[2], argc > 3 ? (long)cut : -1);
    }
    fw_init(&fw, board_qemu(), ram, RAM_BYTES);
    /* argv[0] is the program; then FILE [LEVEL] pairs */
    for (int i = 1; i < argc; i++) {
        const char *file = argv[i];
        uint8_t level = 255;
        if (i + 1 < argc && argv[i + 1][0] >= '0' && argv[i + 1][0] <= '9')
            level = (uint8_t)(argv[++i][0] - '0');
        int st = flash_file(file);
        if (st != 0) {
            char *p = put_s(line, "firmware: ");
            p = put_s(p, file);
            p = put_s(p, ": flash failed, status ");
            p = put_i(p, st);
            put_s(p, "\n")[0] = 0;
            semihost_puts(line);
            failures++;
            continue;
        }
        /* every part of a stream of several, one line each */
        unsigned parts = 1;
        for (unsigned part = 0; part < parts; part++) {
            failures += decode_line(file, level, part, &parts);
            if (parts > 256)
                break;
        }
    }
    return failures;
}
