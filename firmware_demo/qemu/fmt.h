/* fmt.h - the little text output a freestanding Cortex-M program needs:
 * numbers into a line buffer (each returns the end), and the semihosting
 * command line split into words. */
#ifndef FW_FMT_H
#define FW_FMT_H

#include <stdint.h>

char *put_u(char *p, uint32_t v);
char *put_i(char *p, int32_t v);
char *put_x(char *p, uint32_t v); /* 8 hex digits */
char *put_s(char *p, const char *s);

/* split s at spaces, in place: the word count (at most max) */
int split_words(char *s, char **argv, int max);

/* parse a decimal or (with 0x) hexadecimal number; -1 if s is not one */
int parse_u32(const char *s, uint32_t *v);

#endif
