/* semihost.c - semihosting calls (bkpt 0xAB). */
#include "semihost.h"

static int call(int op, void *arg)
{
    register int r0 __asm__("r0") = op;
    register void *r1 __asm__("r1") = arg;
    __asm__ volatile("bkpt 0xAB" : "+r"(r0) : "r"(r1) : "memory");
    return r0;
}

static uint32_t length(const char *s)
{
    uint32_t n = 0;
    while (s[n])
        n++;
    return n;
}

int semihost_open(const char *path, int mode)
{
    uint32_t a[3] = {(uint32_t)path, (uint32_t)mode, length(path)};
    return call(0x01, a);
}

int semihost_read(int fd, void *buf, uint32_t len)
{
    uint32_t a[3] = {(uint32_t)fd, (uint32_t)buf, len};
    return (int)len - call(0x06, a); /* the call returns bytes NOT read */
}

int semihost_write(int fd, const void *buf, uint32_t len)
{
    uint32_t a[3] = {(uint32_t)fd, (uint32_t)buf, len};
    return call(0x05, a);
}

long semihost_flen(int fd)
{
    uint32_t a[1] = {(uint32_t)fd};
    return call(0x0C, a);
}

int semihost_seek(int fd, uint32_t pos)
{
    uint32_t a[2] = {(uint32_t)fd, pos};
    return call(0x0A, a);
}

void semihost_close(int fd)
{
    uint32_t a[1] = {(uint32_t)fd};
    call(0x02, a);
}

void semihost_puts(const char *s)
{
    call(0x04, (void *)s);
}

int semihost_cmdline(char *buf, uint32_t len)
{
    uint32_t a[2] = {(uint32_t)buf, len};
    return call(0x15, a);
}

void semihost_exit(int code)
{
    /* SYS_EXIT_EXTENDED: ADP_Stopped_ApplicationExit with a status */
    uint32_t a[2] = {0x20026, (uint32_t)code};
    call(0x20, a);
    for (;;)
        ;
}
