/*
 * sgi-flash - sends .sgi streams to an sgi device over USB (libusb-1.0)
 * and has it decode them: list, info, write, activate, decode, erase.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "sgi_decoder.h"
#include "fw_client.h"
#include "gim.h"
#include "progress.h"
#include "timer.h"
#include "usb_link.h"

/* exit codes */
enum { EX_OK = 0, EX_REFUSED = 1, EX_USAGE = 2, EX_NODEV = 3, EX_LINK = 4 };

typedef struct {
    unsigned vid, pid;
    const char *serial;
    unsigned timeout_ms;
    int retries;
    int quiet;
    /* command options */
    int no_activate, restart, force;
    long level;
    long part; /* 1 = the first */
    const char *out;
    unsigned slot;
} options;

static void usage(FILE *f)
{
    fprintf(f,
        "usage: sgi-flash [options] COMMAND [ARGS]\n"
        "Sends .sgi streams to an sgi device over USB and has it decode them.\n"
        "commands:\n"
        "  list                 list connected devices\n"
        "  info                 firmware version, slots, RAM and the largest grid it decodes\n"
        "  write FILE.sgi       check FILE, send it to the inactive slot, have the device\n"
        "                       verify it, and make it active; an interrupted write resumes\n"
        "      --no-activate    stop after the transfer (activate later)\n"
        "      --restart        start over instead of resuming\n"
        "      --force          send FILE even if it fails the checks (the device's own\n"
        "                       checks then refuse it: for testing a device)\n"
        "  activate             verify and activate a completely sent stream\n"
        "  decode               decode the active stream on the device and report it\n"
        "      --level L        wavelet level (default: the finest the device's RAM fits)\n"
        "      --part N         decode part N of a stream of several parts (default 1)\n"
        "      -o OUT           read the result back: OUT.ply/.obj/.off mesh or OUT.pfm\n"
        "  erase [--slot S]     erase slot 0, 1 or all (default all)\n"
        "options:\n"
        "  --device VID:PID     USB ids in hex (default 1209:0001)\n"
        "  --serial S           the device with this serial number\n"
        "  --timeout MS         per-message timeout (default 2000)\n"
        "  --retries N          resend a request after a timeout, stall or I/O error up to\n"
        "                       N times (default 3)\n"
        "  -q, --quiet          no progress output\n"
        "exit status: 0 ok; 1 refused (bad file, or the device refused: CRC, size, ...);\n"
        "2 usage error; 3 no device, permission denied or device busy; 4 transfer failed\n"
        "(timeout, disconnect, stalls beyond the retries)\n");
}

/* ---- errors ------------------------------------------------------------------ */

static const char *call_error(int st)
{
    if (st >= 0)
        return fw_status_str(st);
    return st == FWC_E_PROTOCOL ? "the device's answer makes no sense (protocol error)"
                                : usb_link_error_str(st);
}

/* a failed call: message, and the exit code that goes with it */
static int fail(const char *what, int st)
{
    fprintf(stderr, "sgi-flash: %s: %s\n", what, call_error(st));
    return st < 0 ? EX_LINK : EX_REFUSED;
}

/* ---- commands --------------------------------------------------------------- */

static int cmd_list(const options *o)
{
    int n = usb_link_list((uint16_t)o->vid, (uint16_t)o->pid, stdout);
    if (n < 0) {
        fprintf(stderr, "sgi-flash: no sgi device found: cannot list USB devices (libusb: %s)\n",
                usb_link_error_str(n));
        return EX_NODEV;
    }
    if (n == 0) {
        fprintf(stderr, "sgi-flash: no sgi device found (looked for %04x:%04x)\n", o->vid, o->pid);
        return EX_NODEV;
    }
    return EX_OK;
}

static void print_slot(const fw_info *in, unsigned i)
{
    printf("slot %u       ", i);
    if (in->state[i] == 2)
        printf("valid, %u bytes%s\n", in->length[i], in->active == i ? " (active)" : "");
    else
        printf("%s\n", in->state[i] == 1 ? "being written" : "empty");
}

static int cmd_info(fw_client *c, const usb_link *l)
{
    fw_info in;
    int st = fw_get_info(c, &in);
    if (st != FW_OK)
        return fail("info", st);
    printf("device       %s\n", l->where);
    printf("firmware     %u.%02u\n", in.version >> 8, in.version & 0xFF);
    printf("ram          %u bytes: decodes grids up to %ux%u\n", in.ram, in.largest_grid,
           in.largest_grid);
    printf("slot size    %u bytes\n", in.capacity);
    print_slot(&in, 0);
    print_slot(&in, 1);
    if (in.active == 255)
        printf("active       none\n");
    if (in.transfer_length)
        printf("transfer     %u of %u bytes received (crc %08x); `write` resumes it\n",
               in.received, in.transfer_length, in.transfer_crc);
    return EX_OK;
}

static const char *command_name(uint8_t cmd)
{
    static const char *const names[] = {"?", "info", "begin", "write", "activate", "decode", "read", "erase"};
    return cmd < sizeof names / sizeof *names ? names[cmd] : "?";
}

static progress *current_progress; /* so that a retry message starts on a fresh line */

static void on_retry(void *user, uint8_t cmd, int err, int attempt, int retries)
{
    (void)user;
    if (current_progress)
        progress_break(current_progress);
    fprintf(stderr, "sgi-flash: %s: %s; retrying (%d of %d)\n", command_name(cmd),
            call_error(err), attempt, retries);
}

static int activate(fw_client *c, const options *o, const fw_info *before)
{
    int st = fw_activate(c);
    if (st != FW_OK) {
        int rc = fail("activate", st);
        if (before->active != 255)
            fprintf(stderr, "sgi-flash: nothing was activated; the device still has its previous "
                            "stream (slot %u)\n", before->active);
        if (st == FW_E_CRC || st == FW_E_STREAM)
            fprintf(stderr, "sgi-flash: run the write again to send the stream anew\n");
        if (st == FW_E_INCOMPLETE && before->transfer_length)
            fprintf(stderr, "sgi-flash: %u of its %u bytes reached the device; `sgi-flash write FILE` "
                            "with the same file sends the rest and activates it\n",
                    before->received, before->transfer_length);
        else if (st == FW_E_INCOMPLETE || st == FW_E_STATE)
            fprintf(stderr, "sgi-flash: no transfer is waiting; `sgi-flash write FILE` sends one\n");
        return rc;
    }
    fw_info after;
    if ((st = fw_get_info(c, &after)) != FW_OK)
        return fail("info", st);
    if (!o->quiet)
        fprintf(stderr, "sgi-flash: verified and active in slot %u\n", after.active);
    return EX_OK;
}

static int cmd_write(fw_client *c, const options *o, const char *path)
{
    char err[512];
    size_t len;
    sgi_info si;
    uint8_t *s = cli_read_stream(path, &len, err, sizeof err);
    if (!s) {
        fprintf(stderr, "sgi-flash: %s\n", err);
        return EX_REFUSED;
    }
    int valid = cli_check_stream(s, len, &si, err, sizeof err) == 0;
    if (!valid && !o->force) {
        fprintf(stderr, "sgi-flash: %s: %s; not sending it\n", path, err);
        free(s);
        return EX_REFUSED;
    }
    if (!valid)
        fprintf(stderr, "sgi-flash: %s: %s; sending it anyway (--force)\n", path, err);
    fw_info in;
    int st = fw_get_info(c, &in), rc = EX_OK;
    if (st != FW_OK) {
        free(s);
        return fail("info", st);
    }
    if (len > in.capacity && !o->force) {
        fprintf(stderr, "sgi-flash: %s is %zu bytes; the device's slot holds %u bytes\n", path,
                len, in.capacity);
        free(s);
        return EX_REFUSED;
    }
    unsigned grid = valid ? sgi_level_grid(&si, si.levels) : 0;
    if (!o->quiet && grid > in.largest_grid)
        fprintf(stderr, "sgi-flash: note: the device's RAM decodes up to %ux%u; this %ux%u "
                        "stream will decode at a coarser level\n",
                in.largest_grid, in.largest_grid, grid, grid);
    uint32_t crc = sgi_crc32(0, s, len), off = 0;
    if (!o->restart && in.transfer_length == len && in.transfer_crc == crc && in.received > 0 &&
        in.received <= len) {
        off = in.received;
        if (!o->quiet)
            fprintf(stderr, "sgi-flash: resuming an interrupted transfer at byte %u of %zu\n", off, len);
    } else if ((st = fw_begin(c, (uint32_t)len, crc)) != FW_OK) {
        free(s);
        return fail("begin", st);
    }
    progress p;
    progress_start(&p, "writing", "bytes", o->quiet);
    current_progress = &p;
    double t0 = sgi_seconds();
    uint32_t first = off;
    for (; off < len; off += FW_MAX_PAYLOAD) {
        size_t n = len - off < FW_MAX_PAYLOAD ? len - off : FW_MAX_PAYLOAD;
        progress_show(&p, off, len);
        st = fw_write(c, off, s + off, n);
        if (st != FW_OK) {
            progress_break(&p);
            char what[96];
            snprintf(what, sizeof what, "write at byte %u of %zu", off, len);
            rc = fail(what, st);
            if (st < 0)
                fprintf(stderr, "sgi-flash: %s; run the same write again to resume%s\n",
                        in.active == 255 ? "the device had no active stream"
                                         : "the device keeps its previous stream",
                        usb_link_gone(st) ? " once it is back" : "");
            free(s);
            return rc;
        }
    }
    progress_show(&p, len, len);
    current_progress = NULL;
    double dt = sgi_seconds() - t0;
    if (!o->quiet)
        fprintf(stderr, "sgi-flash: sent %u bytes in %.3f s (%.1f KiB/s)\n", (unsigned)(len - first),
                dt, (len - first) / 1024.0 / (dt + 1e-9));
    free(s);
    if (o->no_activate) {
        if (!o->quiet)
            fprintf(stderr, "sgi-flash: not activated (--no-activate); `sgi-flash activate` does it\n");
        return EX_OK;
    }
    return activate(c, o, &in);
}

static int cmd_activate(fw_client *c, const options *o)
{
    fw_info in;
    int st = fw_get_info(c, &in);
    if (st != FW_OK)
        return fail("info", st);
    return activate(c, o, &in);
}

static float f32(uint32_t u)
{
    float f;
    memcpy(&f, &u, sizeof f);
    return f;
}

/* READ the decoded image back and write it as a mesh or a PFM */
static int read_back(fw_client *c, const options *o, const fw_decoded *r)
{
    if (r->grid > (1u << SGI_MAX_GRID_LOG2) + 1 || r->image_bytes != r->grid * r->grid * 12u) {
        fprintf(stderr, "sgi-flash: decode: the device reports %u image bytes for a %ux%u grid\n",
                r->image_bytes, r->grid, r->grid);
        return EX_LINK;
    }
    uint8_t *raw = malloc(r->image_bytes);
    int32_t *v = malloc(r->image_bytes);
    int rc = EX_OK;
    if (!raw || !v) {
        fprintf(stderr, "sgi-flash: out of memory\n");
        rc = EX_REFUSED;
        goto out;
    }
    progress p;
    progress_start(&p, "reading", "bytes", o->quiet);
    for (uint32_t off = 0; off < r->image_bytes; off += FW_MAX_PAYLOAD) {
        size_t n = r->image_bytes - off < FW_MAX_PAYLOAD ? r->image_bytes - off : FW_MAX_PAYLOAD;
        progress_show(&p, off, r->image_bytes);
        int st = fw_read(c, off, raw + off, n);
        if (st != FW_OK) {
            progress_break(&p);
            rc = fail("read", st);
            goto out;
        }
    }
    progress_show(&p, r->image_bytes, r->image_bytes);
    for (uint32_t i = 0; i < r->image_bytes / 4; i++)
        v[i] = (int32_t)((uint32_t)raw[4 * i] | (uint32_t)raw[4 * i + 1] << 8 |
                         (uint32_t)raw[4 * i + 2] << 16 | (uint32_t)raw[4 * i + 3] << 24);
    gim g;
    char err[512];
    if (gim_from_decoded(v, (int)r->grid, r->offset_bits, r->scale_bits, &g) != 0 ||
        gim_write_output(o->out, &g, err, sizeof err) != 0) {
        fprintf(stderr, "sgi-flash: %s: %s\n", o->out, g.xyz ? err : "out of memory");
        rc = EX_REFUSED;
    } else if (!o->quiet) {
        fprintf(stderr, "sgi-flash: wrote %s (%ux%u geometry image)\n", o->out, r->grid, r->grid);
    }
    gim_free(&g);
out:
    free(raw);
    free(v);
    return rc;
}

/* what the device says of its decode: grid, level, the bounding box in
 * world units, the checksum, the time */
static void print_decoded(const fw_decoded *r)
{
    float scale = f32(r->scale_bits);
    if (r->parts > 1)
        printf("part      %u of %u\n", r->part + 1, r->parts);
    printf("grid      %ux%u (level %u)\n", r->grid, r->grid, r->level);
    printf("bbox      %.6g %.6g %.6g .. %.6g %.6g %.6g\n",
           f32(r->offset_bits[0]) + r->lo[0] * scale, f32(r->offset_bits[1]) + r->lo[1] * scale,
           f32(r->offset_bits[2]) + r->lo[2] * scale, f32(r->offset_bits[0]) + r->hi[0] * scale,
           f32(r->offset_bits[1]) + r->hi[1] * scale, f32(r->offset_bits[2]) + r->hi[2] * scale);
    printf("checksum  %08x\n", r->checksum);
    printf("time      %u device clock ticks\n", r->cycles);
}

static int cmd_decode(fw_client *c, const options *o)
{
    fw_decoded r;
    int st = fw_decode(c, o->level < 0 ? 255u : (unsigned)o->level, (unsigned)o->part - 1u, &r);
    if (st != FW_OK) {
        int rc = fail("decode", st);
        if (st == FW_E_DECODE || st == FW_E_MEMORY)
            fprintf(stderr, "sgi-flash: the device's decoder said: %s\n",
                    sgi_status_str((sgi_status)r.decoder_status));
        return rc;
    }
    print_decoded(&r);
    return o->out ? read_back(c, o, &r) : EX_OK;
}

static int cmd_erase(fw_client *c, const options *o)
{
    int st = fw_erase(c, o->slot);
    if (st != FW_OK)
        return fail("erase", st);
    if (!o->quiet)
        fprintf(stderr, "sgi-flash: erased %s\n", o->slot == 255 ? "both slots" : o->slot ? "slot 1" : "slot 0");
    return EX_OK;
}

/* ---- main ------------------------------------------------------------------------ */

static int parse_ids(const char *s, unsigned *vid, unsigned *pid)
{
    char *end;
    unsigned long v = strtoul(s, &end, 16);
    if (end == s || *end != ':' || v > 0xFFFF)
        return -1;
    const char *q = end + 1;
    unsigned long p = strtoul(q, &end, 16);
    if (end == q || *end || p > 0xFFFF)
        return -1;
    *vid = (unsigned)v;
    *pid = (unsigned)p;
    return 0;
}

static int bad_usage(const char *fmt, const char *arg)
{
    fprintf(stderr, "sgi-flash: ");
    fprintf(stderr, fmt, arg);
    fprintf(stderr, "\n(sgi-flash --help lists the commands and options)\n");
    return EX_USAGE;
}

static const char *const commands[] = {"list", "info", "write", "activate", "decode", "erase"};
enum { C_LIST, C_INFO, C_WRITE, C_ACTIVATE, C_DECODE, C_ERASE };

/* The command line into o, *cmd (an index of commands) and *file: EX_OK to
 * go on, EX_USAGE (said why), or -1 for --help (printed). */
static int parse_args(int argc, char **argv, options *o, int *cmd, const char **file)
{
    *o = (options){.vid = 0x1209, .pid = 0x0001, .timeout_ms = 2000, .retries = 3, .level = -1, .part = 1,
                   .slot = 255};
    const char *command = NULL;
    *file = NULL;
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        int more = i + 1 < argc;
        long v;
        if (!strcmp(a, "-h") || !strcmp(a, "--help")) {
            usage(stdout);
            return -1;
        } else if (!strcmp(a, "--device") && more) {
            if (parse_ids(argv[++i], &o->vid, &o->pid) != 0)
                return bad_usage("--device takes VID:PID in hex, e.g. 1209:0001, not '%s'", argv[i]);
        } else if (!strcmp(a, "--serial") && more) {
            o->serial = argv[++i];
        } else if (!strcmp(a, "--timeout") && more) {
            if ((v = cli_parse_count(argv[++i], 600000)) <= 0)
                return bad_usage("--timeout takes milliseconds (1 .. 600000), not '%s'", argv[i]);
            o->timeout_ms = (unsigned)v;
        } else if (!strcmp(a, "--retries") && more) {
            if ((v = cli_parse_count(argv[++i], 100)) < 0)
                return bad_usage("--retries takes 0 .. 100, not '%s'", argv[i]);
            o->retries = (int)v;
        } else if (!strcmp(a, "-q") || !strcmp(a, "--quiet")) {
            o->quiet = 1;
        } else if (!strcmp(a, "--no-activate")) {
            o->no_activate = 1;
        } else if (!strcmp(a, "--force")) {
            o->force = 1;
        } else if (!strcmp(a, "--restart")) {
            o->restart = 1;
        } else if (!strcmp(a, "--part") && more) {
            if ((o->part = cli_parse_count(argv[++i], 256)) < 1)
                return bad_usage("--part takes a part of the stream (1 .. 256), not '%s'", argv[i]);
        } else if (!strcmp(a, "--level") && more) {
            if ((o->level = cli_parse_count(argv[++i], SGI_MAX_LEVELS)) < 0)
                return bad_usage("--level takes a wavelet level (0 .. 12), not '%s'", argv[i]);
        } else if (!strcmp(a, "-o") && more) {
            o->out = argv[++i];
        } else if (!strcmp(a, "--slot") && more) {
            const char *sl = argv[++i];
            if (!strcmp(sl, "all"))
                o->slot = 255;
            else if (!strcmp(sl, "0") || !strcmp(sl, "1"))
                o->slot = (unsigned)(sl[0] - '0');
            else
                return bad_usage("--slot takes 0, 1 or all, not '%s'", sl);
        } else if (a[0] == '-') {
            return bad_usage("unknown option '%s'", a);
        } else if (!command) {
            command = a;
        } else if (!*file && !strcmp(command, "write")) {
            *file = a;
        } else {
            return bad_usage("unexpected argument '%s'", a);
        }
    }
    int k = -1;
    for (int i = 0; command && i < 6; i++)
        if (!strcmp(command, commands[i]))
            k = i;
    if (k < 0) {
        if (!command) {
            usage(stderr);
            return EX_USAGE;
        }
        return bad_usage("unknown command '%s'", command);
    }
    if (k == C_WRITE && !*file)
        return bad_usage("%swrite needs a FILE.sgi", "");
    if (o->out) {
        const char *ext = cli_ext(o->out);
        if (strcmp(ext, "ply") && strcmp(ext, "obj") && strcmp(ext, "off") && strcmp(ext, "pfm"))
            return bad_usage("-o %s: the output must be .ply, .obj, .off or .pfm", o->out);
    }
    *cmd = k;
    return EX_OK;
}

int main(int argc, char **argv)
{
    options o;
    const char *file;
    int k = -1, st = parse_args(argc, argv, &o, &k, &file);
    if (st != EX_OK)
        return st < 0 ? EX_OK : st;

    if (k == C_LIST)
        return cmd_list(&o);

    usb_link link;
    char err[512];
    int r = usb_link_open(&link, (uint16_t)o.vid, (uint16_t)o.pid, o.serial, err, sizeof err);
    if (r < 0) {
        fprintf(stderr, "sgi-flash: %s\n", err);
        return EX_NODEV;
    }
    fw_client c = {.io = &link, .send = usb_link_send, .recv = usb_link_recv,
                   .timeout_ms = o.timeout_ms, .seq = (uint8_t)(sgi_seconds() * 1000),
                   .retries = o.retries, .retryable = usb_link_retryable, .on_retry = on_retry};
    int rc;
    switch (k) {
    case C_INFO: rc = cmd_info(&c, &link); break;
    case C_WRITE: rc = cmd_write(&c, &o, file); break;
    case C_ACTIVATE: rc = cmd_activate(&c, &o); break;
    case C_DECODE: rc = cmd_decode(&c, &o); break;
    default: rc = cmd_erase(&c, &o); break;
    }
    usb_link_close(&link);
    return rc;
}
