/*
 * usb_device.h - the emulated sgi device as the USB bus sees it: its
 * descriptors, its two bulk endpoints carrying firmware_demo's protocol
 * (one request per OUT transfer, one response per IN transfer), the
 * firmware behind them (the host build of fw_core, or the Cortex-M4 image
 * in QEMU: qemu_device.h), and injected faults.
 *
 * Independent of umockdev: usbfs_server.c maps usbdevfs URBs onto these
 * calls.  Not thread-safe; one caller at a time.
 */
#ifndef SGI_USB_DEVICE_H
#define SGI_USB_DEVICE_H

#include <stddef.h>
#include <stdint.h>

#include "board_host.h"
#include "fw_core.h"
#include "qemu_device.h"

#define USBDEV_VID 0x1209 /* pid.codes */
#define USBDEV_PID 0x0001 /* pid.codes test PID */
#define USBDEV_EP_OUT 0x01
#define USBDEV_EP_IN 0x81
#define USBDEV_PACKET 512 /* high-speed bulk */

/* faults, from --fault SPEC (see usbdev_parse_fault) */
typedef struct {
    long unplug_after;  /* device gone after this many OUT bytes; -1 never */
    long powercut_after; /* power lost after this many bytes written to flash; -1 never */
    long corrupt_chunk; /* flip a byte in the data of this WRITE request (1 = first); -1 */
    long stall_chunk;   /* stall the OUT endpoint on this WRITE request (1 = first); -1 */
    long stall_count;   /* ... this many times in a row */
    long slow_ms;       /* every response this late */
    long stale_request; /* before answering this request (1 = first), repeat the
                         * previous answer, sequence number and all; -1 */
    int busy;           /* another program holds the interface */
} usbdev_faults;

#define USBDEV_RESPONSES 4

typedef struct {
    const char *qemu_elf; /* the firmware image in QEMU behind the device, or
                           * NULL: the host build of fw_core in this process */
    int qemu_icount;      /* QEMU's -icount shift=0 */
    qemu_device qemu;
    fw_state fw;
    fw_board board;
    fw_host_flash flash;
    usbdev_faults faults;
    int gone;       /* unplugged or out of power: every call fails */
    int halted;     /* OUT endpoint stalled until CLEAR_HALT */
    long out_bytes; /* bytes received on the OUT endpoint */
    long writes;    /* WRITE requests seen */
    long stalls;    /* stalls injected so far */
    long requests;  /* requests answered */
    uint8_t last[FW_RESP_HEADER + FW_MAX_PAYLOAD]; /* the previous answer */
    size_t last_len;
    uint8_t rx[FW_REQ_HEADER + FW_MAX_PAYLOAD + 8];
    size_t rx_len;
    struct {
        uint8_t data[FW_RESP_HEADER + FW_MAX_PAYLOAD];
        size_t len;
        int64_t due_ms;
    } tx[USBDEV_RESPONSES];
    int tx_head, tx_count;
} usbdev;

/* Parse one fault: unplug=BYTES, powercut=BYTES, corrupt=CHUNK,
 * stall=CHUNK[xTIMES], slow=MS, stale=REQUEST, busy.  0, or -1 with a
 * message in err. */
int usbdev_parse_fault(usbdev_faults *f, const char *spec, char *err, size_t errlen);
void usbdev_no_faults(usbdev_faults *f);

/* Power the device on: open (or create) its flash file and boot the
 * firmware with `ram` (ram_bytes) as its decoder memory (with d->qemu_elf
 * set before: boot that image in QEMU, whose RAM it is).  0, or -1 with a
 * message in err. */
int usbdev_power_on(usbdev *d, const char *flash_path, uint32_t flash_bytes, int32_t *ram,
                    uint32_t ram_bytes, char *err, size_t errlen);
void usbdev_power_off(usbdev *d);

/* The `descriptors` sysfs attribute: device descriptor then the whole
 * configuration descriptor.  Returns its length. */
size_t usbdev_descriptors(uint8_t *out, size_t cap);

/* A control transfer on endpoint 0 (GET_DESCRIPTOR and the like): the
 * bytes answered into data, or -EPIPE for a request the device refuses. */
int usbdev_control(usbdev *d, const uint8_t setup[8], uint8_t *data, size_t cap);

/* An OUT transfer: 0 taken, -EPIPE stalled, -ENODEV gone. */
int usbdev_out(usbdev *d, const uint8_t *data, size_t len, int64_t now_ms);

/* An IN transfer: bytes of the next response, -EAGAIN none ready yet,
 * -ENODEV gone. */
int usbdev_in(usbdev *d, uint8_t *data, size_t cap, int64_t now_ms);

/* When the next queued response is due (ms), or -1 if none is queued. */
int64_t usbdev_next_due(const usbdev *d);

#endif
