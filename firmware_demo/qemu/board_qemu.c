/* board_qemu.c - the board behind the firmware core on QEMU mps2-an386. */
#include "board_qemu.h"

#include "semihost.h"

#define FLASH_SIZE (256u * 1024u)
#define SECTOR 4096u

__attribute__((section(".flash"))) static uint8_t flash[FLASH_SIZE];

/* NOR flash in memory: an erase sets bytes to 0xFF, a write only clears bits */
static int f_read(void *c, uint32_t a, void *b, uint32_t n)
{
    (void)c;
    if (a > FLASH_SIZE || n > FLASH_SIZE - a)
        return -1;
    for (uint32_t i = 0; i < n; i++)
        ((uint8_t *)b)[i] = flash[a + i];
    return 0;
}
static int f_write(void *c, uint32_t a, const void *b, uint32_t n)
{
    (void)c;
    if (a > FLASH_SIZE || n > FLASH_SIZE - a)
        return -1;
    for (uint32_t i = 0; i < n; i++)
        flash[a + i] &= ((const uint8_t *)b)[i];
    return 0;
}
static int f_erase(void *c, uint32_t a, uint32_t n)
{
    (void)c;
    if (a > FLASH_SIZE || n > FLASH_SIZE - a)
        return -1;
    for (uint32_t i = 0; i < n; i++)
        flash[a + i] = 0xFF;
    return 0;
}
static uint32_t cyc(void *c)
{
    (void)c;
    return cycles_now();
}
static void lg(void *c, const char *m)
{
    (void)c;
    semihost_puts(m);
    semihost_puts("\n");
}
static const fw_board board = {0, FLASH_SIZE, SECTOR, f_read, f_write, f_erase, cyc, lg};

const fw_board *board_qemu(void)
{
    return &board;
}
