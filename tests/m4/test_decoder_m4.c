/*
 * test_decoder_m4 - the decoder's unit tests on the emulated Cortex-M4
 * (QEMU mps2-an386, run by tests/qemu_tests.sh), in fixed memory with
 * guard words around the buffer: exact buffers, any chunking, prefixes,
 * coarser levels, SGI_LEVEL_FIT, one word too little, bit flips,
 * garbage payloads and trailing bytes.
 *
 * Command line: FILE LEVEL CHECKSUM ... where CHECKSUM is what the host
 * decoder (sgi-decode --checksum --level LEVEL) gives for FILE.
 */
#include <stdint.h>

#include "fmt.h"
#include "sgi_decoder.h"
#include "semihost.h"
#include "stream_layout.h"

uint32_t cycles_now(void);
void cycles_start(void);

#define MAX_STREAM (32u * 1024u)
#define MAX_GRID 257u
#define GUARD 64u /* words each side */
#define CANARY 0xA5C3E1F7u

static uint8_t stream[MAX_STREAM], work[MAX_STREAM + 1], piece[MAX_STREAM];
static int32_t arena[MAX_GRID * MAX_GRID * 3u + 2u * GUARD];
static int passed, failed;
static char line[160];

static void report(const char *file, const char *what, int ok)
{
    if (ok) {
        passed++;
        return;
    }
    failed++;
    char *p = put_s(line, "FAIL: ");
    p = put_s(p, file);
    p = put_s(p, ": ");
    put_s(put_s(p, what), "\n")[0] = 0;
    semihost_puts(line);
}

static void set_guards(uint32_t bytes)
{
    for (uint32_t i = 0; i < GUARD; i++)
        arena[i] = arena[GUARD + bytes / 4 + i] = (int32_t)CANARY;
}

static int guards_ok(uint32_t bytes)
{
    for (uint32_t i = 0; i < GUARD; i++)
        if (arena[i] != (int32_t)CANARY || arena[GUARD + bytes / 4 + i] != (int32_t)CANARY)
            return 0;
    return 1;
}

typedef struct {
    sgi_status st;
    uint32_t sum, grid, level, cycles;
    int guards;
} result;

/* decode len bytes of s at level into a buffer of `bytes`, fed in chunks */
static result decode(const uint8_t *s, uint32_t len, unsigned level, uint32_t bytes, uint32_t chunk)
{
    result r = {SGI_OK, 0, 0, 0, 0, 0};
    int32_t *buf = arena + GUARD;
    set_guards(bytes);
    sgi_decoder d;
    sgi_image img;
    uint32_t t0 = cycles_now();
    r.st = sgi_decoder_init(&d, buf, bytes, level);
    for (uint32_t off = 0; r.st >= 0 && off < len; off += chunk)
        r.st = sgi_decoder_feed(&d, s + off, len - off < chunk ? len - off : chunk);
    if (r.st >= 0)
        r.st = sgi_decoder_finish(&d, &img);
    r.cycles = cycles_now() - t0;
    if (r.st >= 0) {
        r.grid = img.grid;
        r.level = img.level;
        for (uint32_t i = 0; i < img.grid * img.grid * 3u; i++) {
            uint8_t le[4] = {(uint8_t)img.samples[i], (uint8_t)(img.samples[i] >> 8),
                             (uint8_t)(img.samples[i] >> 16), (uint8_t)(img.samples[i] >> 24)};
            r.sum = sgi_crc32(r.sum, le, 4);
        }
    }
    r.guards = guards_ok(bytes);
    return r;
}

static uint32_t load(const char *path)
{
    int fd = semihost_open(path, 0);
    if (fd < 0)
        return 0;
    long n = semihost_flen(fd);
    uint32_t got = n > 0 && (uint32_t)n <= MAX_STREAM ? (uint32_t)semihost_read(fd, stream, (uint32_t)n) : 0;
    semihost_close(fd);
    return n > 0 && got == (uint32_t)n ? got : 0;
}

static void copy(uint8_t *dst, const uint8_t *src, uint32_t n)
{
    for (uint32_t i = 0; i < n; i++)
        dst[i] = src[i];
}

/* recompute the file CRC after the payload was changed (header untouched) */
static void reseal(uint8_t *s, uint32_t len)
{
    for (int i = 0; i < 4; i++)
        s[SGI_HDR_CRC + i] = 0;
    uint32_t c = sgi_crc32(0, s, len);
    for (int i = 0; i < 4; i++)
        s[SGI_HDR_CRC + i] = (uint8_t)(c >> (8 * i));
}

static void test_stream(const char *file, unsigned level, uint32_t want)
{
    uint32_t len = load(file);
    sgi_info info;
    report(file, "readable, at most 32 KiB", len > 0);
    if (!len || sgi_read_header(stream, len, &info) != SGI_OK) {
        report(file, "header", 0);
        return;
    }
    uint32_t g = sgi_level_grid(&info, level), bytes = (uint32_t)SGI_DECODER_BUFFER_SIZE(g);
    report(file, "level fits the test's memory", g <= MAX_GRID && level <= info.levels);
    if (g > MAX_GRID || level > info.levels)
        return;

    /* exactly its buffer, in one piece: the host decoder's result */
    result r = decode(stream, len, level, bytes, len);
    report(file, "decodes in exactly its buffer", r.st == SGI_OK && r.guards && r.grid == g);
    report(file, "checksum equals the host decoder's", r.sum == want);
    char *p = put_s(line, "decoder-m4: ");
    p = put_s(p, file);
    p = put_s(p, ": ");
    p = put_u(p, g);
    p = put_s(p, "x");
    p = put_u(p, g);
    p = put_s(p, " in ");
    p = put_u(p, r.cycles);
    put_s(p, " cycles\n")[0] = 0;
    semihost_puts(line);

    /* any chunking, the same samples */
    static const uint32_t chunks[] = {1, 13, 700};
    for (int i = 0; i < 3; i++) {
        result c = decode(stream, len, level, bytes, chunks[i]);
        report(file, "chunked feeding gives the same samples", c.st == SGI_OK && c.guards && c.sum == want);
    }
    /* one word too little: refused, nothing written outside */
    result s = decode(stream, len, level, bytes - 4, len);
    report(file, "one word too little is refused", s.st == SGI_ERR_BUFFER && s.guards);
    /* SGI_LEVEL_FIT picks this level for this buffer */
    result f = decode(stream, len, SGI_LEVEL_FIT, bytes, len);
    report(file, "SGI_LEVEL_FIT picks the level that fits", f.st == SGI_OK && f.level == level && f.guards);
    /* prefixes decode a coarser shape; a cut inside the header says so */
    for (uint32_t k = 1; k < 7; k++) {
        uint32_t n = info.header_bytes + (len - info.header_bytes) * k / 7;
        result q = decode(stream, n, level, bytes, 256);
        report(file, "a prefix decodes (partial)", q.st == SGI_PARTIAL && q.guards);
    }
    result h = decode(stream, info.header_bytes - 1, level, bytes, len);
    report(file, "a cut inside the header is truncated", h.st == SGI_ERR_TRUNCATED && h.guards);
    /* every coarser level in exactly its own buffer */
    for (unsigned l = 0; l < level; l++) {
        uint32_t gl = sgi_level_grid(&info, l);
        result c = decode(stream, len, l, (uint32_t)SGI_DECODER_BUFFER_SIZE(gl), len);
        report(file, "a coarser level decodes in its own buffer", c.st == SGI_OK && c.grid == gl && c.guards);
    }
    /* bit flips: caught, and never outside the buffer */
    uint32_t bits = len * 8, step = bits / 48 + 1;
    for (uint32_t bit = 5; bit < bits; bit += step) {
        copy(work, stream, len);
        work[bit / 8] ^= (uint8_t)(1u << (bit % 8));
        result b = decode(work, len, level, bytes, len);
        report(file, "a flipped bit is caught", b.st < 0 && b.guards);
    }
    /* garbage pieces under intact layer tables that pass the CRC: the
     * decoder stays in its memory */
    uint32_t seed = 7, end[SGI_MAX_LAYERS];
    report(file, "the layer tables are whole", th_layout(stream, len, end, piece) == info.layers);
    for (int round = 0; round < 4; round++) {
        copy(work, stream, len);
        for (uint32_t i = info.header_bytes; i < len; i++) {
            seed = seed * 1664525u + 1013904223u;
            if (piece[i])
                work[i] = (uint8_t)(seed >> 24);
        }
        reseal(work, len);
        result b = decode(work, len, level, bytes, 512);
        report(file, "a garbage payload stays in bounds", b.st == SGI_OK && b.guards);
    }
    /* a garbage hole mask (a part with holes) that passes the CRC: the
     * decoder stays in its memory */
    for (int round = 0; info.mask_bytes && round < 4; round++) {
        copy(work, stream, len);
        for (uint32_t i = info.header_bytes; i < info.header_bytes + info.mask_bytes; i++) {
            seed = seed * 1664525u + 1013904223u;
            work[i] = (uint8_t)(seed >> 24);
        }
        reseal(work, len);
        result b = decode(work, len, level, bytes, 512);
        report(file, "a garbage mask stays in bounds", b.st == SGI_OK && b.guards);
    }
    /* a byte after the end */
    copy(work, stream, len);
    work[len] = 0;
    result t = decode(work, len + 1, level, bytes, len + 1);
    report(file, "a trailing byte is refused", t.st == SGI_ERR_TRAILING && t.guards);
}

/* The cycle count across a SysTick wrap whose interrupt has not run yet
 * (interrupts masked, as when a wrap lands between the two reads of
 * cycles_now): it must not step back by 2^24. */
#define SCB_ICSR (*(volatile uint32_t *)0xE000ED04)
static int cycles_across_wrap(void)
{
    __asm volatile("cpsid i" ::: "memory");
    uint32_t before = cycles_now(), spins = 0;
    while (!(SCB_ICSR & (1u << 26)) && spins < 1u << 26) /* the wrap, pending */
        spins++;
    uint32_t during = cycles_now();
    __asm volatile("cpsie i" ::: "memory");
    uint32_t after = cycles_now();
    /* a step back shows as a difference near 2^32 */
    return spins < 1u << 26 && during - before < 1u << 25 && after - during < 1u << 24;
}

int main(void)
{
    static char cmdline[512];
    char *argv[22];
    cycles_start();
    if (semihost_cmdline(cmdline, sizeof cmdline) != 0) {
        semihost_puts("decoder-m4: no command line\n");
        return 1;
    }
    int argc = split_words(cmdline, argv, 22), streams = 0;
    report("command line", "arguments in threes: FILE LEVEL CHECKSUM", argc > 1 && (argc - 1) % 3 == 0);
    for (int i = 1; i + 2 < argc; i += 3) {
        uint32_t level, want;
        if (parse_u32(argv[i + 1], &level) != 0 || parse_u32(argv[i + 2], &want) != 0) {
            report(argv[i], "arguments FILE LEVEL CHECKSUM", 0);
            continue;
        }
        test_stream(argv[i], level, want);
        streams++;
    }
    report("cycle counter", "never steps back across a SysTick wrap", cycles_across_wrap());
    report("status strings", "every status has a message",
           sgi_status_str(SGI_ERR_CRC)[0] != 0 && sgi_status_str((sgi_status)-100)[0] != 0);
    char *p = put_s(line, "decoder-m4: ");
    p = put_u(p, (uint32_t)streams);
    p = put_s(p, " streams, ");
    p = put_u(p, (uint32_t)passed);
    p = put_s(p, " passed, ");
    p = put_u(p, (uint32_t)failed);
    put_s(p, " failed\n")[0] = 0;
    semihost_puts(line);
    return failed ? 1 : 0;
}
