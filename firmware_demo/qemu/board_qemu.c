/* board_qemu.c - the board behind the firmware core on QEMU mps2-an386. */
#include "board_qemu.h"

#include "semihost.h"

#define FLASH_MAX (1024u * 1024u) /* the FLASHSIM region of link.ld */
#define FLASH_SIZE (256u * 1024u)
#define SECTOR 4096u

__attribute__((section(".flash"))) static uint8_t flash[FLASH_MAX];

/* persistence (board_qemu_persist): the host file every change goes to,
 * and the bytes that may still be written before the power fails */
static int file = -1;
static long budget = -1;

/* the change of [a, a + n) goes to the file too */
static int store(uint32_t a, uint32_t n)
{
    if (file < 0)
        return 0;
    return semihost_seek(file, a) == 0 && semihost_write(file, flash + a, n) == 0 ? 0 : -1;
}

static uint32_t flash_size = FLASH_SIZE;

/* NOR flash in memory: an erase sets bytes to 0xFF, a write only clears bits */
static int f_read(void *c, uint32_t a, void *b, uint32_t n)
{
    (void)c;
    if (a > flash_size || n > flash_size - a)
        return -1;
    for (uint32_t i = 0; i < n; i++)
        ((uint8_t *)b)[i] = flash[a + i];
    return 0;
}
static int f_write(void *c, uint32_t a, const void *b, uint32_t n)
{
    (void)c;
    if (a > flash_size || n > flash_size - a)
        return -1;
    uint32_t k = budget >= 0 && (long)n > budget ? (uint32_t)budget : n;
    for (uint32_t i = 0; i < k; i++)
        flash[a + i] &= ((const uint8_t *)b)[i];
    int st = store(a, k);
    if (k < n)
        semihost_exit(3); /* the power fails: what reached the flash stays */
    if (budget >= 0)
        budget -= (long)n;
    return st;
}
static int f_erase(void *c, uint32_t a, uint32_t n)
{
    (void)c;
    if (a > flash_size || n > flash_size - a)
        return -1;
    for (uint32_t i = 0; i < n; i++)
        flash[a + i] = 0xFF;
    return store(a, n);
}
static uint32_t cyc(void *c)
{
    (void)c;
    return cycles_now();
}
static void lg(void *c, const char *m)
{
    (void)c;
    if (file >= 0)
        return; /* serving: the console is not ours */
    semihost_puts(m);
    semihost_puts("\n");
}
static fw_board board = {0, FLASH_SIZE, SECTOR, f_read, f_write, f_erase, cyc, lg};

const fw_board *board_qemu(void)
{
    return &board;
}

int board_qemu_persist(const char *path, long powercut)
{
    int fd = semihost_open(path, 3); /* "r+b": it exists, as the emulator made it */
    if (fd < 0)
        return -1;
    long len = semihost_flen(fd);
    if (len < (long)(4 * SECTOR) || len > (long)FLASH_MAX || len % (long)SECTOR ||
        semihost_read(fd, flash, (uint32_t)len) != (int)len) {
        semihost_close(fd);
        return -1;
    }
    file = fd;
    flash_size = (uint32_t)len;
    board.flash_size = flash_size;
    budget = powercut;
    return 0;
}
