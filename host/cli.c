/* cli.c - file and option helpers of the command-line tools. */
#include "cli.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "sgi_decoder.h"

int cli_same_file(const char *a, const char *b)
{
    struct stat sa, sb;
    if (stat(a, &sa) != 0 || stat(b, &sb) != 0)
        return 0;
    return sa.st_dev == sb.st_dev && sa.st_ino == sb.st_ino;
}

int cli_refuse_overwrite(const char *tool, const char *in, const char *out)
{
    if (!out || !(cli_same_file(in, out) || !strcmp(in, out)))
        return 0;
    fprintf(stderr, "%s: output %s is the input; refusing to overwrite it\n", tool, out);
    return 1;
}

int cli_need_in_out(const char *tool, const char *in, const char *out, void (*usage)(FILE *f))
{
    if (!in || !out) {
        usage(stderr);
        return CLI_USAGE;
    }
    return cli_refuse_overwrite(tool, in, out) ? CLI_USAGE : 0;
}

uint8_t *cli_read_file(const char *path, size_t *len, size_t max, char *err, size_t errlen)
{
    FILE *f = fopen(path, "rb");
    if (!f) {
        snprintf(err, errlen, "%s: %s", path, strerror(errno));
        return NULL;
    }
    size_t cap = 65536, n = 0;
    uint8_t *buf = malloc(cap);
    while (buf) {
        size_t got = fread(buf + n, 1, cap - n, f);
        n += got;
        if (got == 0)
            break;
        if (n > max) {
            snprintf(err, errlen, "%s: larger than %zu bytes", path, max);
            free(buf);
            fclose(f);
            return NULL;
        }
        if (n == cap) {
            uint8_t *nb = realloc(buf, cap * 2);
            if (!nb) {
                free(buf);
                buf = NULL;
                break;
            }
            buf = nb;
            cap *= 2;
        }
    }
    if (!buf || ferror(f)) {
        snprintf(err, errlen, "%s: %s", path, buf ? strerror(errno) : "out of memory");
        free(buf);
        fclose(f);
        return NULL;
    }
    fclose(f);
    *len = n;
    return buf;
}

FILE *cli_create(const char *path, char *err, size_t errlen)
{
    FILE *f = fopen(path, "wb");
    if (!f)
        snprintf(err, errlen, "%s: %s", path, strerror(errno));
    return f;
}

int cli_close_written(FILE *f, int ok, const char *path, char *err, size_t errlen)
{
    if (fclose(f) != 0)
        ok = 0;
    if (!ok) {
        snprintf(err, errlen, "%s: write failed: %s", path, strerror(errno));
        return -1;
    }
    return 0;
}

int cli_write_file(const char *path, const uint8_t *data, size_t len, char *err, size_t errlen)
{
    FILE *f = cli_create(path, err, errlen);
    if (!f)
        return -1;
    return cli_close_written(f, fwrite(data, 1, len, f) == len, path, err, errlen);
}

int cli_two_paths(const char *arg, const char **first, const char **second)
{
    if (arg[0] == '-')
        return 0;
    if (!*first)
        *first = arg;
    else if (!*second)
        *second = arg;
    else
        return 0;
    return 1;
}

long cli_parse_count(const char *s, long max)
{
    if (!s || !*s)
        return -1;
    char *end;
    errno = 0;
    long v = strtol(s, &end, 10);
    if (*end || errno || v < 0 || v > max)
        return -1;
    return v;
}

const char *cli_ext(const char *path)
{
    const char *d = strrchr(path, '.'), *s = strrchr(path, '/');
    return d && (!s || d > s) ? d + 1 : "";
}

int cli_check_stream(const uint8_t *s, size_t len, sgi_info *info, char *err, size_t errlen)
{
    sgi_status st = sgi_read_header(s, len, info);
    if (st != SGI_OK) {
        snprintf(err, errlen, "not a valid sgi stream: %s",
                 sgi_status_str(st == SGI_NEED_MORE ? SGI_ERR_TRUNCATED : st));
        return -1;
    }
    uint64_t want = (uint64_t)info->header_bytes + info->payload_bytes;
    if (len != want) {
        snprintf(err, errlen, "%s: the header declares %llu bytes, the file has %zu",
                 len < want ? "truncated" : "trailing bytes", (unsigned long long)want, len);
        return -1;
    }
    uint32_t crc = sgi_stream_crc(0, s, len, 0);
    if (crc != info->crc) {
        snprintf(err, errlen, "CRC-32 mismatch (header %08x, data %08x): the file is corrupt",
                 info->crc, crc);
        return -1;
    }
    return 0;
}
