/* semihost.h - ARM semihosting: the emulator's files, console and exit. */
#ifndef FW_SEMIHOST_H
#define FW_SEMIHOST_H

#include <stdint.h>

int semihost_open(const char *path, int mode); /* mode 0 = "rb", 3 = "r+b", 4 = "wb" */
int semihost_read(int fd, void *buf, uint32_t len); /* bytes read */
int semihost_write(int fd, const void *buf, uint32_t len);
long semihost_flen(int fd);
int semihost_seek(int fd, uint32_t pos); /* 0, or negative */
void semihost_close(int fd);
void semihost_puts(const char *s);
int semihost_cmdline(char *buf, uint32_t len);
void semihost_exit(int code);

#endif
