/*
 * bench_m4.c - where the decoder spends its instructions on a Cortex-M4.
 *
 * A bare-metal image for QEMU mps2-an386 (built and run by
 * tools/bench_m4.sh, with -icount shift=0: one instruction per virtual
 * nanosecond, so SysTick's 25 MHz ticks are 40 instructions each).  It reads
 * the stream named on its semihosting command line, decodes it to the level
 * asked for, and prints the ticks of each stage, from a decoder built with
 * -DSGI_PROFILE, and the checksum of the reconstruction.
 * Command line: FILE.sgi LEVEL
 */
#include <stdint.h>

#include "board_qemu.h"
#include "fmt.h"
#include "semihost.h"
#include "sgi_decoder.h"

enum { STAGE_SETUP = 4, STAGE_SCAN, STAGE_COUNT };

static const char *const stage_name[STAGE_COUNT] = {"dequantize", "frames", "boundary",
                                                    "lifting",    "setup",  "scan"};
static uint32_t stage_ticks[STAGE_COUNT], last;
uint32_t sgi_profile_symbols; /* symbols decoded (asked for, with those a cut stops at) */

/* the decoder's hook: stage ended now */
void sgi_profile_mark(int stage)
{
    uint32_t now = cycles_now();
    stage_ticks[stage] += now - last;
    last = now;
}

static uint8_t stream[96 * 1024];
static int32_t buf[SGI_DECODER_BUFFER_SIZE(257) / 4];

static int say(const char *what, uint32_t v)
{
    char line[80];
    char *p = put_s(put_s(line, what), " ");
    put_s(put_u(p, v), "\n")[0] = 0;
    semihost_puts(line);
    return 0;
}

static long load(const char *path)
{
    int fd = semihost_open(path, 0);
    if (fd < 0)
        return -1;
    long len = semihost_flen(fd);
    if (len <= 0 || len > (long)sizeof stream || semihost_read(fd, stream, (uint32_t)len) != (int)len)
        len = -1;
    semihost_close(fd);
    return len;
}

int main(void)
{
    static char cmdline[256];
    char *argv[4];
    uint32_t level;
    cycles_start();
    if (semihost_cmdline(cmdline, sizeof cmdline) != 0 || split_words(cmdline, argv, 4) != 3 ||
        parse_u32(argv[2], &level) != 0) {
        semihost_puts("usage: bench_m4 FILE.sgi LEVEL\n");
        return 2;
    }
    long len = load(argv[1]);
    if (len < 0) {
        semihost_puts("bench_m4: cannot read the stream (at most 96 KiB)\n");
        return 2;
    }
    static sgi_decoder d;
    sgi_image img;
    size_t at = 0;
    last = cycles_now();
    sgi_status st = sgi_decoder_init(&d, buf, sizeof buf, level);
    /* the header alone: parse, and clear the buffer */
    while (st >= 0 && !sgi_decoder_info(&d) && at < (size_t)len) {
        st = sgi_decoder_feed(&d, stream + at, 1);
        at++;
    }
    sgi_profile_mark(STAGE_SETUP);
    if (st >= 0)
        st = sgi_decoder_feed(&d, stream + at, (size_t)len - at);
    sgi_profile_mark(STAGE_SCAN);
    if (st >= 0)
        st = sgi_decoder_finish(&d, &img);
    if (st != SGI_OK) {
        semihost_puts("bench_m4: ");
        semihost_puts(sgi_status_str(st));
        semihost_puts("\n");
        return 1;
    }
    say("grid", img.grid);
    say("symbols", sgi_profile_symbols);
    for (int s = 0; s < STAGE_COUNT; s++)
        say(stage_name[s], stage_ticks[s]);
    char line[40];
    put_s(put_x(put_s(line, "checksum "), sgi_image_checksum(&img)), "\n")[0] = 0;
    semihost_puts(line);
    return 0;
}
