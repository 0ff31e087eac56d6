/*
 * qemu_device.h - the shipped firmware image behind the USB emulator: the
 * Cortex-M4 ELF runs in QEMU (mps2-an386) in serve mode, its UART0 on
 * QEMU's stdio, which are pipes to us; each request is forwarded framed
 * (fw_protocol.h, FW_SERIAL_*) and the framed response read back.  The
 * flash is a host file the firmware keeps through semihosting, so it
 * persists across runs as the host build's does.
 */
#ifndef SGI_QEMU_DEVICE_H
#define SGI_QEMU_DEVICE_H

#include <stddef.h>
#include <stdint.h>
#include <sys/types.h>

typedef struct {
    pid_t pid;
    int to, from; /* pipes to QEMU's stdin and from its stdout */
} qemu_device;

/* Boot ELF in QEMU with its flash in flash_path (which exists, erased or
 * written, as big as the flash); powercut >= 0: the power fails after that
 * many bytes written; icount: QEMU's -icount shift=0, one instruction per
 * nanosecond of the device's clock (deterministic).  0, or -1 with a
 * message in err. */
int qemu_device_start(qemu_device *q, const char *elf, const char *flash_path, long powercut,
                      int icount, char *err, size_t errlen);

/* Send one request and wait for its response: its length, or 0 when the
 * device is gone (QEMU ended: a power cut, a crash). */
size_t qemu_device_call(qemu_device *q, const uint8_t *req, size_t len, uint8_t *resp, size_t cap);

/* Power off: QEMU is stopped (the flash file keeps what was written). */
void qemu_device_stop(qemu_device *q);

#endif
