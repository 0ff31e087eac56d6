/* usb_device.c - descriptors, bulk message framing and faults of the
 * emulated device; the firmware core does the rest. */
#include "usb_device.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const uint8_t device_desc[18] = {
    18, 1, 0x00, 0x02,            /* USB 2.0 */
    0, 0, 0, 64,                  /* class per interface, ep0 64 bytes */
    USBDEV_VID & 0xFF, USBDEV_VID >> 8, USBDEV_PID & 0xFF, USBDEV_PID >> 8,
    FW_VERSION & 0xFF, FW_VERSION >> 8, /* bcdDevice: the firmware version */
    1, 2, 3, 1                    /* strings: manufacturer, product, serial; 1 config */
};

static const uint8_t config_desc[32] = {
    9, 2, 32, 0, 1, 1, 0, 0x80, 50,          /* 1 interface, bus powered, 100 mA */
    9, 4, 0, 0, 2, 0xFF, 0x53, 0x01, 0,      /* vendor class, subclass 'S', protocol 1 */
    7, 5, USBDEV_EP_OUT, 2, USBDEV_PACKET & 0xFF, USBDEV_PACKET >> 8, 0, /* bulk OUT */
    7, 5, USBDEV_EP_IN, 2, USBDEV_PACKET & 0xFF, USBDEV_PACKET >> 8, 0   /* bulk IN */
};

static const char *const strings[] = {NULL, "sgi", "sgi firmware_demo (emulated)", "EMU0001"};

void usbdev_no_faults(usbdev_faults *f)
{
    f->unplug_after = f->powercut_after = f->corrupt_chunk = f->stall_chunk = f->stale_request = -1;
    f->stall_count = 1;
    f->slow_ms = 0;
    f->busy = 0;
}

static int parse_count(const char *s, long *v, char **end)
{
    errno = 0;
    long x = strtol(s, end, 10);
    if (errno || *end == s || x < 0)
        return -1;
    *v = x;
    return 0;
}

int usbdev_parse_fault(usbdev_faults *f, const char *spec, char *err, size_t errlen)
{
    static const struct {
        const char *name;
        size_t field;
    } counted[] = {
        {"unplug=", offsetof(usbdev_faults, unplug_after)},
        {"powercut=", offsetof(usbdev_faults, powercut_after)},
        {"corrupt=", offsetof(usbdev_faults, corrupt_chunk)},
        {"stall=", offsetof(usbdev_faults, stall_chunk)},
        {"slow=", offsetof(usbdev_faults, slow_ms)},
        {"stale=", offsetof(usbdev_faults, stale_request)},
    };
    if (!strcmp(spec, "busy")) {
        f->busy = 1;
        return 0;
    }
    for (size_t i = 0; i < sizeof counted / sizeof *counted; i++) {
        size_t n = strlen(counted[i].name);
        if (strncmp(spec, counted[i].name, n))
            continue;
        long *v = (long *)((char *)f + counted[i].field);
        char *end;
        if (parse_count(spec + n, v, &end) == 0) {
            if (v == &f->stall_chunk && *end == 'x' && parse_count(end + 1, &f->stall_count, &end) != 0)
                break;
            int from_one = v == &f->corrupt_chunk || v == &f->stall_chunk || v == &f->stale_request;
            if (*end == '\0' && !(from_one && *v == 0))
                return 0;
        }
        break;
    }
    snprintf(err, errlen,
             "bad fault '%s' (unplug=BYTES, powercut=BYTES, corrupt=CHUNK, stall=CHUNK[xTIMES], "
             "slow=MS, stale=REQUEST, busy; chunks and requests count from 1)", spec);
    return -1;
}

int usbdev_power_on(usbdev *d, const char *flash_path, uint32_t flash_bytes, int32_t *ram,
                    uint32_t ram_bytes, char *err, size_t errlen)
{
    usbdev_faults f = d->faults;
    const char *elf = d->qemu_elf;
    int icount = d->qemu_icount;
    memset(d, 0, sizeof *d);
    d->faults = f;
    d->qemu_elf = elf;
    d->qemu_icount = icount;
    d->qemu.pid = -1;
    int rc = fw_host_board_open(&d->board, &d->flash, flash_path, flash_bytes, 4096);
    if (rc == -2) {
        snprintf(err, errlen, "%s exists and is not a flash image of %u bytes; not touching it",
                 flash_path, flash_bytes);
        return -1;
    }
    if (rc != 0) {
        snprintf(err, errlen, "cannot open the flash file %s", flash_path);
        return -1;
    }
    if (elf) { /* the file exists now, erased if it was not there; the firmware keeps it */
        fw_host_board_close(&d->flash);
        return qemu_device_start(&d->qemu, elf, flash_path, f.powercut_after, icount, err, errlen);
    }
    d->flash.write_budget = f.powercut_after;
    fw_init(&d->fw, &d->board, ram, ram_bytes);
    return 0;
}

void usbdev_power_off(usbdev *d)
{
    if (d->qemu_elf)
        qemu_device_stop(&d->qemu);
    else
        fw_host_board_close(&d->flash);
}

size_t usbdev_descriptors(uint8_t *out, size_t cap)
{
    if (cap < sizeof device_desc + sizeof config_desc)
        return 0;
    memcpy(out, device_desc, sizeof device_desc);
    memcpy(out + sizeof device_desc, config_desc, sizeof config_desc);
    return sizeof device_desc + sizeof config_desc;
}

static int string_desc(unsigned index, uint8_t *out, size_t cap)
{
    uint8_t d[64];
    size_t n = 2;
    if (index == 0) {
        d[2] = 0x09, d[3] = 0x04; /* en-US */
        n = 4;
    } else if (index < sizeof strings / sizeof *strings) {
        for (const char *s = strings[index]; *s && n + 2 <= sizeof d; s++) {
            d[n++] = (uint8_t)*s;
            d[n++] = 0;
        }
    } else {
        return -EPIPE;
    }
    d[0] = (uint8_t)n;
    d[1] = 3;
    n = n < cap ? n : cap;
    memcpy(out, d, n);
    return (int)n;
}

static int copy_desc(const uint8_t *desc, size_t len, uint8_t *out, size_t cap)
{
    len = len < cap ? len : cap;
    memcpy(out, desc, len);
    return (int)len;
}

int usbdev_control(usbdev *d, const uint8_t setup[8], uint8_t *data, size_t cap)
{
    if (d->gone)
        return -ENODEV;
    unsigned type = setup[0], request = setup[1], value = setup[2] | setup[3] << 8;
    size_t want = (size_t)(setup[6] | setup[7] << 8);
    cap = want < cap ? want : cap;
    if (type == 0x80 && request == 6) { /* GET_DESCRIPTOR */
        switch (value >> 8) {
        case 1: return copy_desc(device_desc, sizeof device_desc, data, cap);
        case 2: return copy_desc(config_desc, sizeof config_desc, data, cap);
        case 3: return string_desc(value & 0xFF, data, cap);
        default: return -EPIPE;
        }
    }
    if ((type & 0x80) == 0)
        return 0; /* SET_CONFIGURATION, SET_INTERFACE, CLEAR_FEATURE ...: accepted */
    if (request == 0 && cap >= 2) { /* GET_STATUS */
        data[0] = data[1] = 0;
        return 2;
    }
    return -EPIPE;
}

static void queue_response(usbdev *d, const uint8_t *resp, size_t len, int64_t due)
{
    if (d->tx_count == USBDEV_RESPONSES) { /* nobody reads them: drop the oldest */
        d->tx_head = (d->tx_head + 1) % USBDEV_RESPONSES;
        d->tx_count--;
    }
    int i = (d->tx_head + d->tx_count++) % USBDEV_RESPONSES;
    memcpy(d->tx[i].data, resp, len);
    d->tx[i].len = len;
    d->tx[i].due_ms = due;
}

static void lose_power(usbdev *d, const char *why)
{
    d->gone = 1;
    d->tx_count = 0;
    fprintf(stderr, "sgi-usb-emu: device %s\n", why);
}

static void handle_request(usbdev *d, size_t len, int64_t now)
{
    uint8_t resp[FW_RESP_HEADER + FW_MAX_PAYLOAD];
    if (d->rx[0] == FW_CMD_WRITE && d->writes == d->faults.corrupt_chunk && len > FW_REQ_HEADER + 4) {
        d->rx[FW_REQ_HEADER + 4 + (len - FW_REQ_HEADER - 4) / 2] ^= 0x5A;
        fprintf(stderr, "sgi-usb-emu: fault: corrupted a byte of write request %ld\n", d->writes);
    }
    size_t n;
    if (d->qemu_elf) {
        n = qemu_device_call(&d->qemu, d->rx, len, resp, sizeof resp);
        if (n == 0) { /* QEMU ended: the firmware's board cut the power */
            lose_power(d, d->faults.powercut_after >= 0
                              ? "lost power while writing its flash (fault powercut)"
                              : "stopped: QEMU ended");
            return;
        }
    } else {
        n = fw_handle(&d->fw, d->rx, len, resp, sizeof resp);
        if (d->flash.dead) {
            lose_power(d, "lost power while writing its flash (fault powercut)");
            return;
        }
    }
    if (++d->requests == d->faults.stale_request && d->last_len) {
        /* the late answer to an earlier request, as after a timeout */
        queue_response(d, d->last, d->last_len, now + d->faults.slow_ms);
        fprintf(stderr, "sgi-usb-emu: fault: answered request %ld with the previous answer first\n",
                d->requests);
    }
    queue_response(d, resp, n, now + d->faults.slow_ms);
    memcpy(d->last, resp, n);
    d->last_len = n;
}

/* the request length once its header is in */
static size_t request_length(const usbdev *d)
{
    return FW_REQ_HEADER + (size_t)(d->rx[2] | d->rx[3] << 8);
}

int usbdev_out(usbdev *d, const uint8_t *data, size_t len, int64_t now_ms)
{
    if (d->gone)
        return -ENODEV;
    if (d->halted)
        return -EPIPE;
    if (d->rx_len == 0 && len > 0 && data[0] == FW_CMD_WRITE) {
        d->writes++;
        long first = d->faults.stall_chunk;
        if (first > 0 && d->writes >= first && d->stalls < d->faults.stall_count) {
            d->stalls++;
            d->halted = 1;
            fprintf(stderr, "sgi-usb-emu: fault: stalled the OUT endpoint on write request %ld\n",
                    d->writes);
            return -EPIPE;
        }
    }
    if (d->faults.unplug_after >= 0 && d->out_bytes + (long)len > d->faults.unplug_after) {
        lose_power(d, "unplugged (fault unplug)");
        return -ENODEV;
    }
    d->out_bytes += (long)len;
    for (size_t i = 0; i < len; i++) {
        if (d->rx_len == sizeof d->rx) {
            d->rx_len = 0; /* longer than any request: the firmware refuses it below */
            handle_request(d, 0, now_ms);
        }
        d->rx[d->rx_len++] = data[i];
        if (d->rx_len >= FW_REQ_HEADER && d->rx_len == request_length(d)) {
            size_t n = d->rx_len;
            d->rx_len = 0;
            handle_request(d, n, now_ms);
            if (d->gone)
                return 0; /* the transfer went out; the answer never comes */
        }
    }
    return 0;
}

int usbdev_in(usbdev *d, uint8_t *data, size_t cap, int64_t now_ms)
{
    if (d->gone)
        return -ENODEV;
    if (d->tx_count == 0 || d->tx[d->tx_head].due_ms > now_ms)
        return -EAGAIN;
    size_t n = d->tx[d->tx_head].len;
    if (n > cap)
        return -EOVERFLOW;
    memcpy(data, d->tx[d->tx_head].data, n);
    d->tx_head = (d->tx_head + 1) % USBDEV_RESPONSES;
    d->tx_count--;
    return (int)n;
}

int64_t usbdev_next_due(const usbdev *d)
{
    return d->gone || d->tx_count == 0 ? -1 : d->tx[d->tx_head].due_ms;
}
