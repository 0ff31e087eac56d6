/* board_host.c - file-backed NOR flash for the host build. */
#include "board_host.h"

#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>

static int rd(void *ctx, uint32_t addr, void *buf, uint32_t len)
{
    fw_host_flash *fl = ctx;
    if (fl->dead || fseek(fl->f, (long)addr, SEEK_SET) != 0)
        return -1;
    return fread(buf, 1, len, fl->f) == len ? 0 : -1;
}

/* a write clears bits: new = old & data; a power cut stops it mid-way */
static int wr(void *ctx, uint32_t addr, const void *buf, uint32_t len)
{
    fw_host_flash *fl = ctx;
    const uint8_t *d = buf;
    uint8_t old[256];
    int cut = 0;
    if (fl->dead)
        return -1;
    if (fl->write_budget >= 0 && (long)len > fl->write_budget) {
        len = (uint32_t)fl->write_budget; /* what gets written before the power fails */
        cut = 1;
    }
    if (fl->write_budget >= 0)
        fl->write_budget -= (long)len;
    for (uint32_t off = 0; off < len; off += sizeof old) {
        uint32_t n = len - off < sizeof old ? len - off : (uint32_t)sizeof old;
        if (fseek(fl->f, (long)(addr + off), SEEK_SET) != 0 || fread(old, 1, n, fl->f) != n)
            return -1;
        for (uint32_t i = 0; i < n; i++)
            old[i] &= d[off + i];
        if (fseek(fl->f, (long)(addr + off), SEEK_SET) != 0 || fwrite(old, 1, n, fl->f) != n)
            return -1;
    }
    if (fflush(fl->f) != 0)
        return -1;
    if (cut) {
        fl->dead = 1;
        return -1;
    }
    return 0;
}

static int er(void *ctx, uint32_t addr, uint32_t len)
{
    fw_host_flash *fl = ctx;
    static uint8_t ff[4096];
    memset(ff, 0xFF, sizeof ff);
    if (fl->dead || fseek(fl->f, (long)addr, SEEK_SET) != 0)
        return -1;
    for (uint32_t off = 0; off < len; off += sizeof ff) {
        uint32_t n = len - off < sizeof ff ? len - off : (uint32_t)sizeof ff;
        if (fwrite(ff, 1, n, fl->f) != n)
            return -1;
    }
    return fflush(fl->f) == 0 ? 0 : -1;
}

static uint32_t cycles(void *ctx)
{
    (void)ctx;
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (uint32_t)(ts.tv_sec * 1000000000ull + (uint64_t)ts.tv_nsec); /* nanoseconds */
}

static void log_line(void *ctx, const char *msg)
{
    (void)ctx;
    fprintf(stderr, "device: %s\n", msg);
}

int fw_host_board_open(fw_board *b, fw_host_flash *fl, const char *path, uint32_t size,
                       uint32_t sector)
{
    struct stat st;
    int fresh = stat(path, &st) != 0;
    fl->write_budget = -1;
    fl->dead = 0;
    fl->f = NULL;
    if (!fresh && (uint64_t)st.st_size != size)
        return -2; /* someone else's file, or another flash size: leave it alone */
    fl->f = fopen(path, fresh ? "w+b" : "r+b");
    if (!fl->f)
        return -1;
    b->ctx = fl;
    b->flash_size = size;
    b->sector_size = sector;
    b->flash_read = rd;
    b->flash_write = wr;
    b->flash_erase = er;
    b->cycles = cycles;
    b->log = log_line;
    return fresh ? er(fl, 0, size) : 0;
}

void fw_host_board_close(fw_host_flash *fl)
{
    if (fl->f)
        fclose(fl->f);
    fl->f = NULL;
}
