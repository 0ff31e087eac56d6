/* qemu_device.c - forwarding the device protocol to the firmware in QEMU. */
#include "qemu_device.h"

#include <errno.h>
#include <fcntl.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include "fw_protocol.h"

int qemu_device_start(qemu_device *q, const char *elf, const char *flash_path, long powercut,
                      int icount, char *err, size_t errlen)
{
    int in[2], out[2];
    q->pid = -1;
    q->to = q->from = -1;
    if (strchr(flash_path, ',') || strchr(elf, ',')) {
        snprintf(err, errlen, "QEMU options cannot take a path with a comma: %s", flash_path);
        return -1;
    }
    char semi[4096];
    int n = powercut >= 0 ? snprintf(semi, sizeof semi,
                                     "enable=on,target=native,arg=fw,arg=--serve,arg=%s,arg=%ld",
                                     flash_path, powercut)
                          : snprintf(semi, sizeof semi, "enable=on,target=native,arg=fw,arg=--serve,arg=%s",
                                     flash_path);
    if (n < 0 || (size_t)n >= sizeof semi) {
        snprintf(err, errlen, "flash path too long for QEMU: %s", flash_path);
        return -1;
    }
    if (pipe(in) != 0 || pipe(out) != 0) {
        snprintf(err, errlen, "pipe: %s", strerror(errno));
        return -1;
    }
    pid_t pid = fork();
    if (pid < 0) {
        snprintf(err, errlen, "fork: %s", strerror(errno));
        return -1;
    }
    if (pid == 0) {
        dup2(in[0], 0);
        dup2(out[1], 1);
        close(in[0]), close(in[1]), close(out[0]), close(out[1]);
        char *argv[16] = {"qemu-system-arm", "-M", "mps2-an386", "-display", "none", "-monitor", "none",
                          "-serial", "stdio", "-semihosting-config", semi, "-kernel", (char *)elf};
        if (icount) {
            argv[13] = "-icount";
            argv[14] = "shift=0";
        }
        execvp(argv[0], argv);
        fprintf(stderr, "sgi-usb-emu: cannot run qemu-system-arm: %s\n", strerror(errno));
        _exit(127);
    }
    close(in[0]);
    close(out[1]);
    q->pid = pid;
    q->to = in[1];
    q->from = out[0];
    fcntl(q->to, F_SETFD, FD_CLOEXEC); /* not for the command the emulator runs */
    fcntl(q->from, F_SETFD, FD_CLOEXEC);
    signal(SIGPIPE, SIG_IGN); /* a QEMU gone shows as a failed write */
    return 0;
}

static int put_all(int fd, const uint8_t *p, size_t n)
{
    while (n) {
        ssize_t w = write(fd, p, n);
        if (w < 0 && errno == EINTR)
            continue;
        if (w <= 0)
            return -1;
        p += w;
        n -= (size_t)w;
    }
    return 0;
}

static int get_byte(int fd, uint8_t *c)
{
    for (;;) {
        ssize_t r = read(fd, c, 1);
        if (r == 1)
            return 0;
        if (r < 0 && errno == EINTR)
            continue;
        return -1; /* end of file: QEMU ended */
    }
}

size_t qemu_device_call(qemu_device *q, const uint8_t *req, size_t len, uint8_t *resp, size_t cap)
{
    uint8_t h[3] = {FW_SERIAL_REQ, (uint8_t)len, (uint8_t)(len >> 8)};
    if (q->pid < 0 || len > 0xFFFF || put_all(q->to, h, 3) != 0 || put_all(q->to, req, len) != 0)
        return 0;
    uint8_t c = 0, lo, hi;
    while (c != FW_SERIAL_RESP) /* nothing else comes on the line; skip it if it does */
        if (get_byte(q->from, &c) != 0)
            return 0;
    if (get_byte(q->from, &lo) != 0 || get_byte(q->from, &hi) != 0)
        return 0;
    size_t n = (size_t)lo | (size_t)hi << 8;
    for (size_t i = 0; i < n; i++) {
        if (get_byte(q->from, &c) != 0)
            return 0;
        if (i < cap)
            resp[i] = c;
    }
    return n <= cap ? n : 0;
}

void qemu_device_stop(qemu_device *q)
{
    if (q->pid < 0)
        return;
    close(q->to);
    kill(q->pid, SIGKILL); /* power off: abrupt, and QEMU says nothing */
    while (waitpid(q->pid, NULL, 0) < 0 && errno == EINTR)
        ;
    close(q->from);
    q->pid = -1;
}
