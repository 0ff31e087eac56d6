/*
 * sgi-usb-emu - runs a command against an emulated sgi device.
 *
 * The device is a umockdev testbed device whose usbdevfs ioctls are
 * answered by usbfs_server.c: URBs on its two bulk endpoints go to the host
 * build of firmware_demo (usb_device.c), so an unmodified libusb program
 * such as sgi-flash talks to the real firmware core, its flash kept in a
 * file.  This file is the command line and the process around it.
 */
#define _GNU_SOURCE
#include <errno.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>
#include <umockdev.h>

#include "usbfs_server.h"

#define EMU_FAIL 125 /* the emulator itself failed (timeout(1) style) */
#define EMU_NOEXEC 127

static void usage(FILE *f)
{
    fprintf(f,
            "usage: sgi-usb-emu [options] -- COMMAND [ARGS...]\n"
            "Runs COMMAND against an emulated sgi device (USB %04x:%04x) whose firmware is the\n"
            "host build of firmware_demo (or, with --qemu, the Cortex-M4 image under QEMU),\n"
            "through umockdev: COMMAND is an unmodified libusb\n"
            "program (e.g. sgi-flash); it runs with LD_PRELOAD=libumockdev-preload.so.0.\n"
            "  --flash FILE      the device's flash (kept across runs; created erased if\n"
            "                    missing; default: a fresh one for this run)\n"
            "  --flash-size N    flash bytes (default 262144; two slots)\n"
            "  --ram N           decoder RAM bytes (default 262144: grids up to 129x129)\n"
            "  --qemu ELF        the device is the Cortex-M4 firmware image ELF (built in\n"
            "                    serve mode's image, e.g. build/arm/fw-1048576.elf) running\n"
            "                    in qemu-system-arm, requests forwarded on its UART; its\n"
            "                    RAM is the image's (--ram is ignored)\n"
            "  --icount          with --qemu: QEMU's -icount shift=0, one instruction per\n"
            "                    nanosecond, so the device's decode time (SysTick at 25 MHz)\n"
            "                    times 40 is its instruction count, the same every run\n"
            "  --fault SPEC      inject a fault (repeatable):\n"
            "                      unplug=BYTES    the device drops off after BYTES sent to it\n"
            "                      powercut=BYTES  power fails after BYTES written to flash\n"
            "                      corrupt=K       flip a byte in the data of write request K\n"
            "                      stall=K[xN]     stall the OUT endpoint on write request K\n"
            "                                      (N times in a row, default once)\n"
            "                      slow=MS         every response MS milliseconds late\n"
            "                      stale=K         answer request K with the previous answer\n"
            "                                      first (a late answer, old sequence number)\n"
            "                      busy            the interface is claimed by someone else\n"
            "  --plain-node      a plain-file device node (the client busy-polls)\n"
            "  -v, --verbose     log every ioctl\n"
            "exit status: COMMAND's; 125 if the emulator fails, 127 if COMMAND cannot run\n",
            USBDEV_VID, USBDEV_PID);
}

static int run(char **cmd, const char *tmpdir)
{
    pid_t pid = fork();
    if (pid < 0) {
        perror("sgi-usb-emu: fork");
        return EMU_FAIL;
    }
    if (pid == 0) {
        const char *pre = getenv("LD_PRELOAD");
        char *all = g_strdup_printf("libumockdev-preload.so.0%s%s", pre && *pre ? ":" : "", pre ? pre : "");
        setenv("LD_PRELOAD", all, 1);
        if (tmpdir)
            setenv("TMPDIR", tmpdir, 1);
        else
            unsetenv("TMPDIR");
        execvp(cmd[0], cmd);
        fprintf(stderr, "sgi-usb-emu: cannot run %s: %s\n", cmd[0], strerror(errno));
        _exit(EMU_NOEXEC);
    }
    signal(SIGINT, SIG_IGN); /* Ctrl-C goes to the command; we follow it */
    int status;
    while (waitpid(pid, &status, 0) < 0)
        if (errno != EINTR)
            return EMU_FAIL;
    if (WIFEXITED(status))
        return WEXITSTATUS(status);
    return 128 + WTERMSIG(status);
}

static long parse_size(const char *s)
{
    char *end;
    errno = 0;
    long v = strtol(s, &end, 10);
    return errno || *end || v <= 0 ? -1 : v;
}

int main(int argc, char **argv)
{
    static usbfs_server e;
    const char *flash = NULL;
    long flash_size = 262144, ram = 262144;
    int plain = 0, i;
    char err[512];
    usbdev_no_faults(&e.dev.faults);
    for (i = 1; i < argc && strcmp(argv[i], "--"); i++) {
        const char *a = argv[i];
        int more = i + 1 < argc;
        if (!strcmp(a, "-h") || !strcmp(a, "--help")) {
            usage(stdout);
            return 0;
        } else if (!strcmp(a, "--flash") && more) {
            flash = argv[++i];
        } else if (!strcmp(a, "--flash-size") && more) {
            if ((flash_size = parse_size(argv[++i])) < 16384 || flash_size > (1L << 30)) {
                fprintf(stderr, "sgi-usb-emu: --flash-size takes 16384 .. 2^30 bytes\n");
                return EMU_FAIL;
            }
        } else if (!strcmp(a, "--ram") && more) {
            if ((ram = parse_size(argv[++i])) < 4096 || ram > (1L << 30)) {
                fprintf(stderr, "sgi-usb-emu: --ram takes 4096 .. 2^30 bytes\n");
                return EMU_FAIL;
            }
        } else if (!strcmp(a, "--qemu") && more) {
            e.dev.qemu_elf = argv[++i];
            if (access(e.dev.qemu_elf, R_OK) != 0) {
                fprintf(stderr, "sgi-usb-emu: --qemu %s: %s\n", e.dev.qemu_elf, strerror(errno));
                return EMU_FAIL;
            }
        } else if (!strcmp(a, "--icount")) {
            e.dev.qemu_icount = 1;
        } else if (!strcmp(a, "--fault") && more) {
            if (usbdev_parse_fault(&e.dev.faults, argv[++i], err, sizeof err) != 0) {
                fprintf(stderr, "sgi-usb-emu: %s\n", err);
                return EMU_FAIL;
            }
        } else if (!strcmp(a, "--plain-node")) {
            plain = 1;
        } else if (!strcmp(a, "-v") || !strcmp(a, "--verbose")) {
            e.verbose = 1;
        } else {
            fprintf(stderr, "sgi-usb-emu: unexpected argument '%s'\n", a);
            usage(stderr);
            return EMU_FAIL;
        }
    }
    if (i + 1 >= argc) {
        fprintf(stderr, "sgi-usb-emu: no command given (put it after --)\n");
        usage(stderr);
        return EMU_FAIL;
    }
    /* the testbed's unix sockets need a short path (108 bytes) */
    const char *tmp = getenv("TMPDIR");
    char *user_tmp = tmp ? g_strdup(tmp) : NULL;
    if (tmp && strlen(tmp) > 40)
        setenv("TMPDIR", "/tmp", 1);

    UMockdevTestbed *tb = umockdev_testbed_new();
    char *root = umockdev_testbed_get_root_dir(tb); /* ours to free */
    char *flash_path = flash ? g_strdup(flash) : g_build_filename(root, "flash.bin", NULL);
    int32_t *mem = g_malloc0((gsize)ram);
    int rc = EMU_FAIL;
    if (usbdev_power_on(&e.dev, flash_path, (uint32_t)flash_size, mem, (uint32_t)ram, err,
                        sizeof err) != 0) {
        fprintf(stderr, "sgi-usb-emu: %s\n", err);
    } else {
        if (usbfs_server_start(&e, tb, plain, err, sizeof err) != 0)
            fprintf(stderr, "sgi-usb-emu: %s\n", err);
        else
            rc = run(argv + i + 1, user_tmp);
        usbfs_server_stop(&e);
        usbdev_power_off(&e.dev);
    }
    g_object_unref(tb);
    g_free(root);
    g_free(mem);
    g_free(flash_path);
    g_free(user_tmp);
    return rc;
}
