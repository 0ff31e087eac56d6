/* fmt.c - see fmt.h. */
#include "fmt.h"

char *put_u(char *p, uint32_t v)
{
    char t[11];
    int n = 0;
    do
        t[n++] = (char)('0' + v % 10);
    while (v /= 10);
    while (n)
        *p++ = t[--n];
    return p;
}

char *put_i(char *p, int32_t v)
{
    if (v < 0) {
        *p++ = '-';
        return put_u(p, (uint32_t)(-(int64_t)v));
    }
    return put_u(p, (uint32_t)v);
}

char *put_x(char *p, uint32_t v)
{
    for (int i = 7; i >= 0; i--)
        *p++ = "0123456789abcdef"[(v >> (4 * i)) & 15];
    return p;
}

char *put_s(char *p, const char *s)
{
    while (*s)
        *p++ = *s++;
    return p;
}

int split_words(char *s, char **argv, int max)
{
    int n = 0;
    while (*s && n < max) {
        while (*s == ' ')
            *s++ = 0;
        if (!*s)
            break;
        argv[n++] = s;
        while (*s && *s != ' ')
            s++;
    }
    return n;
}

static int digit(char c, unsigned base)
{
    unsigned d = c >= '0' && c <= '9' ? (unsigned)(c - '0')
                 : c >= 'a' && c <= 'f' ? (unsigned)(c - 'a' + 10)
                 : c >= 'A' && c <= 'F' ? (unsigned)(c - 'A' + 10) : 99u;
    return d < base ? (int)d : -1;
}

int parse_u32(const char *s, uint32_t *v)
{
    unsigned base = 10;
    if (s[0] == '0' && s[1] == 'x') {
        base = 16;
        s += 2;
    }
    uint64_t x = 0;
    if (!*s)
        return -1;
    for (; *s; s++) {
        int d = digit(*s, base);
        if (d < 0 || (x = x * base + (unsigned)d) > 0xFFFFFFFFu)
            return -1;
    }
    *v = (uint32_t)x;
    return 0;
}
