/* cli.c - file and option helpers of the command-line tools. */
#include "cli.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>
#ifdef __GLIBC__
#include <malloc.h>
#endif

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

uint8_t *cli_read_stream(const char *path, size_t *len, char *err, size_t errlen)
{
    FILE *f = fopen(path, "rb");
    if (!f) {
        snprintf(err, errlen, "%s: %s", path, strerror(errno));
        return NULL;
    }
    /* the head: the header is at most this long, and says how long the
     * stream is; no more than that is read */
    uint8_t head[SGI_HDR_MAX_SIZE];
    size_t n = fread(head, 1, sizeof head, f), want = n;
    sgi_info info;
    sgi_status st = sgi_read_header(head, n, &info);
    if (st == SGI_OK && info.version == SGI_VERSION_PARTS) {
        /* parts, one after another: the whole file, whose walk finds the end */
        struct stat sb;
        if (fstat(fileno(f), &sb) < 0 || sb.st_size < 0 || (uint64_t)sb.st_size > (1ull << 30)) {
            snprintf(err, errlen, "%s: cannot size the file (or past 1 GiB)", path);
            fclose(f);
            return NULL;
        }
        want = (size_t)sb.st_size;
    } else if (st == SGI_OK)
        want = (size_t)info.header_bytes + info.payload_bytes;
    else if (st != SGI_NEED_MORE || n == sizeof head) {
        snprintf(err, errlen, "%s: %s", path, sgi_status_str(st));
        fclose(f);
        return NULL;
    }
    /* one byte more than declared, to see trailing bytes */
    uint8_t *buf = malloc(want + 1);
    if (!buf) {
        snprintf(err, errlen, "%s: out of memory", path);
        fclose(f);
        return NULL;
    }
    memcpy(buf, head, n < want + 1 ? n : want + 1);
    if (n < want + 1)
        n += fread(buf + n, 1, want + 1 - n, f);
    int bad = ferror(f);
    fclose(f);
    if (bad) {
        snprintf(err, errlen, "%s: %s", path, strerror(errno));
        free(buf);
        return NULL;
    }
    *len = n;
    return buf;
}

/* ---- outputs: written beside their path, renamed onto it when complete ----
 * Each output is a temporary file in its own directory (so that rename is
 * atomic) until it is whole; a failure, an exit before the commit or a
 * fatal signal removes it, and an existing file at the path stays as it
 * was.  The table is static so that a signal handler can walk it. */
enum { MAX_OUTPUTS = 8, PATH_BYTES = 4096 };
typedef struct {
    FILE *f;
    int waiting; /* complete, waiting for cli_commit_outputs */
    char path[PATH_BYTES], tmp[PATH_BYTES + 256];
} output;
static output outputs[MAX_OUTPUTS];
static volatile sig_atomic_t noutputs;
static int deferred;

static void remove_unfinished(void)
{
    for (int i = 0; i < noutputs; i++)
        if (outputs[i].tmp[0])
            unlink(outputs[i].tmp);
}

static void on_fatal_signal(int sig)
{
    remove_unfinished();
    signal(sig, SIG_DFL);
    raise(sig);
}

static void guard_outputs(void)
{
    static int done;
    if (done++)
        return;
    atexit(remove_unfinished);
    static const int fatal[] = {SIGINT, SIGTERM, SIGHUP, SIGPIPE};
    for (size_t i = 0; i < sizeof fatal / sizeof fatal[0]; i++)
        signal(fatal[i], on_fatal_signal);
    /* past a file size limit a write fails (EFBIG) rather than killing us */
    signal(SIGXFSZ, SIG_IGN);
}

/* the directory of path, into dir */
static void dir_of(const char *path, char *dir, size_t len)
{
    const char *slash = strrchr(path, '/');
    if (!slash)
        snprintf(dir, len, ".");
    else if (slash == path)
        snprintf(dir, len, "/");
    else
        snprintf(dir, len, "%.*s", (int)(slash - path), path);
}

int cli_check_output(const char *path, char *err, size_t errlen)
{
    char dir[PATH_BYTES];
    struct stat st;
    if (strlen(path) + 16 >= PATH_BYTES) {
        snprintf(err, errlen, "%.64s...: path too long", path);
        return -1;
    }
    dir_of(path, dir, sizeof dir);
    if (stat(dir, &st) != 0 || !S_ISDIR(st.st_mode)) {
        snprintf(err, errlen, "%s: the directory %s does not exist", path, dir);
        return -1;
    }
    if (access(dir, W_OK | X_OK) != 0) {
        snprintf(err, errlen, "%s: cannot write in %s: %s", path, dir, strerror(errno));
        return -1;
    }
    if (stat(path, &st) == 0 && S_ISDIR(st.st_mode)) {
        snprintf(err, errlen, "%s: is a directory", path);
        return -1;
    }
    return 0;
}

FILE *cli_create(const char *path, char *err, size_t errlen)
{
    guard_outputs();
    if (cli_check_output(path, err, errlen) < 0)
        return NULL;
    if (noutputs == MAX_OUTPUTS) {
        snprintf(err, errlen, "%s: too many outputs", path);
        return NULL;
    }
    output *o = &outputs[noutputs];
    char dir[PATH_BYTES];
    dir_of(path, dir, sizeof dir);
    const char *base = strrchr(path, '/') ? strrchr(path, '/') + 1 : path;
    snprintf(o->tmp, sizeof o->tmp, "%s/.%.200s.XXXXXX", dir, base);
    snprintf(o->path, sizeof o->path, "%s", path);
    o->waiting = 0;
    noutputs++; /* before the file exists, so that a signal finds its name */
    int fd = mkstemp(o->tmp);
    mode_t mask = umask(0);
    umask(mask);
    if (fd < 0 || fchmod(fd, 0666 & ~mask) != 0 || !(o->f = fdopen(fd, "wb"))) {
        snprintf(err, errlen, "%s: %s", path, strerror(errno));
        if (fd >= 0)
            close(fd);
        if (fd >= 0)
            unlink(o->tmp);
        o->tmp[0] = 0;
        return NULL;
    }
    return o->f;
}

static output *output_of(FILE *f)
{
    for (int i = 0; i < noutputs; i++)
        if (outputs[i].f == f)
            return &outputs[i];
    return NULL;
}

/* the temporary file onto its path; 0 or -1 */
static int commit(output *o, char *err, size_t errlen)
{
    if (rename(o->tmp, o->path) != 0) {
        snprintf(err, errlen, "%s: %s", o->path, strerror(errno));
        unlink(o->tmp);
        o->tmp[0] = 0;
        return -1;
    }
    o->tmp[0] = 0;
    o->waiting = 0;
    return 0;
}

int cli_close_written(FILE *f, int ok, const char *path, char *err, size_t errlen)
{
    output *o = output_of(f);
    if (fflush(f) != 0 || ferror(f))
        ok = 0;
    int saved = errno;
    if (fclose(f) != 0)
        ok = 0, saved = errno;
    if (o)
        o->f = NULL;
    if (!ok) {
        snprintf(err, errlen, "%s: write failed: %s", path, strerror(saved ? saved : EIO));
        if (o && o->tmp[0]) {
            unlink(o->tmp);
            o->tmp[0] = 0;
        }
        return -1;
    }
    if (!o)
        return 0;
    if (deferred) {
        o->waiting = 1;
        return 0;
    }
    return commit(o, err, errlen);
}

void cli_defer_outputs(void)
{
    deferred = 1;
}

int cli_commit_outputs(char *err, size_t errlen)
{
    int rc = 0;
    for (int i = 0; i < noutputs; i++)
        if (outputs[i].waiting && outputs[i].tmp[0] && commit(&outputs[i], err, errlen) < 0)
            rc = -1;
    return rc;
}

void cli_keep_heap(void)
{
#ifdef __GLIBC__
    /* buffers up to glibc's largest mmap threshold (32 MB on 64 bits:
     * the 513 x 513 image's doubles, a decode's grid) from the heap, and
     * the heap trimmed only past 1 GB free; both set, so that glibc's own
     * sliding threshold does not undo them */
    mallopt(M_MMAP_THRESHOLD, 32 << 20);
    mallopt(M_TRIM_THRESHOLD, 1 << 30);
#endif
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
    size_t off = 0;
    for (unsigned i = 0;; i++) {
        sgi_info in;
        sgi_status st = sgi_read_header(s + off, len - off, &in);
        if (st != SGI_OK) {
            snprintf(err, errlen, "%snot a valid sgi stream: %s", i ? "after the parts before, " : "",
                     sgi_status_str(st == SGI_NEED_MORE ? SGI_ERR_TRUNCATED : st));
            return -1;
        }
        if (i == 0)
            *info = in;
        if (in.part != i || in.parts != info->parts) {
            snprintf(err, errlen, "part %u holds the header of part %u of %u", i + 1, in.part + 1,
                     in.parts);
            return -1;
        }
        uint64_t want = (uint64_t)in.header_bytes + in.mask_bytes + in.payload_bytes;
        if (len - off < want && in.parts == 1) {
            snprintf(err, errlen, "truncated: the header declares %llu bytes, the file has %zu",
                     (unsigned long long)want, len);
            return -1;
        }
        if (len - off < want) {
            snprintf(err, errlen, "truncated: part %u of %u declares %llu bytes, %zu are left",
                     i + 1, in.parts, (unsigned long long)want, len - off);
            return -1;
        }
        uint32_t crc = sgi_stream_crc(0, s + off, (size_t)want, 0);
        if (crc != in.crc) {
            snprintf(err, errlen, "CRC-32 mismatch%s (header %08x, data %08x): the file is corrupt",
                     in.parts > 1 ? " in a part" : "", in.crc, crc);
            return -1;
        }
        off += (size_t)want;
        if (in.part + 1 == in.parts)
            break;
    }
    if (off != len) {
        snprintf(err, errlen, "trailing bytes: the header declares %zu bytes, the file has %zu", off,
                 len);
        return -1;
    }
    return 0;
}
