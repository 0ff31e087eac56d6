/* usb_link.c - libusb-1.0 transport for fw_client. */
#include "usb_link.h"

#include <libusb.h>
#include <string.h>

static void describe(libusb_device *dev, libusb_device_handle *h,
                     const struct libusb_device_descriptor *d, char *out, size_t cap)
{
    unsigned char serial[64] = "";
    if (h && d->iSerialNumber)
        libusb_get_string_descriptor_ascii(h, d->iSerialNumber, serial, sizeof serial);
    snprintf(out, cap, "bus %u device %u%s%s%s", libusb_get_bus_number(dev),
             libusb_get_device_address(dev), serial[0] ? " (serial " : "", (char *)serial,
             serial[0] ? ")" : "");
}

static int matches(libusb_device *dev, uint16_t vid, uint16_t pid, struct libusb_device_descriptor *d)
{
    return libusb_get_device_descriptor(dev, d) == 0 && d->idVendor == vid && d->idProduct == pid;
}

int usb_link_list(uint16_t vid, uint16_t pid, FILE *out)
{
    libusb_context *ctx;
    libusb_device **list;
    int r = libusb_init(&ctx);
    if (r < 0)
        return r;
    ssize_t n = libusb_get_device_list(ctx, &list);
    int count = 0;
    for (ssize_t i = 0; i < n; i++) {
        struct libusb_device_descriptor d;
        if (!matches(list[i], vid, pid, &d))
            continue;
        libusb_device_handle *h = NULL;
        unsigned char product[128] = "";
        int o = libusb_open(list[i], &h);
        if (o == 0 && d.iProduct)
            libusb_get_string_descriptor_ascii(h, d.iProduct, product, sizeof product);
        char where[96];
        describe(list[i], h, &d, where, sizeof where);
        fprintf(out, "%04x:%04x %s: %s, firmware %x.%02x%s\n", vid, pid, where,
                product[0] ? (char *)product : "sgi device", d.bcdDevice >> 8, d.bcdDevice & 0xFF,
                o == LIBUSB_ERROR_ACCESS ? " [no permission to open it]" : "");
        if (h)
            libusb_close(h);
        count++;
    }
    if (n >= 0)
        libusb_free_device_list(list, 1);
    libusb_exit(ctx);
    return n < 0 ? (int)n : count;
}

/* the first interface with a bulk OUT and a bulk IN endpoint, vendor class */
static int find_interface(libusb_device *dev, usb_link *l)
{
    struct libusb_config_descriptor *cfg;
    if (libusb_get_active_config_descriptor(dev, &cfg) != 0 &&
        libusb_get_config_descriptor(dev, 0, &cfg) != 0)
        return -1;
    int found = -1;
    for (int i = 0; found < 0 && i < cfg->bNumInterfaces; i++) {
        const struct libusb_interface_descriptor *alt = &cfg->interface[i].altsetting[0];
        if (cfg->interface[i].num_altsetting < 1 || alt->bInterfaceClass != LIBUSB_CLASS_VENDOR_SPEC)
            continue;
        l->ep_out = l->ep_in = 0;
        for (int e = 0; e < alt->bNumEndpoints; e++) {
            const struct libusb_endpoint_descriptor *ep = &alt->endpoint[e];
            if ((ep->bmAttributes & 3) != LIBUSB_TRANSFER_TYPE_BULK)
                continue;
            if (ep->bEndpointAddress & LIBUSB_ENDPOINT_IN)
                l->ep_in = ep->bEndpointAddress;
            else
                l->ep_out = ep->bEndpointAddress;
        }
        if (l->ep_in && l->ep_out)
            found = alt->bInterfaceNumber;
    }
    libusb_free_config_descriptor(cfg);
    return found;
}

static int open_one(usb_link *l, libusb_device *dev, const struct libusb_device_descriptor *d,
                    char *err, size_t errlen)
{
    libusb_device_handle *h;
    char where[96];
    describe(dev, NULL, d, where, sizeof where);
    int r = libusb_open(dev, &h);
    if (r == LIBUSB_ERROR_ACCESS) {
        snprintf(err, errlen, "permission denied opening %04x:%04x at %s: run as root, or give "
                 "yourself access with a udev rule (tools/flash/70-sgi-device.rules)",
                 d->idVendor, d->idProduct, where);
        return r;
    }
    if (r < 0) {
        snprintf(err, errlen, "cannot open %04x:%04x at %s: %s", d->idVendor, d->idProduct, where,
                 usb_link_error_str(r));
        return r;
    }
    describe(dev, h, d, l->where, sizeof l->where);
    l->iface = find_interface(dev, l);
    if (l->iface < 0) {
        snprintf(err, errlen, "%04x:%04x at %s has no vendor interface with bulk endpoints: "
                 "not an sgi device?", d->idVendor, d->idProduct, where);
        libusb_close(h);
        return LIBUSB_ERROR_NOT_SUPPORTED;
    }
    libusb_set_auto_detach_kernel_driver(h, 1); /* not supported everywhere: harmless */
    r = libusb_claim_interface(h, l->iface);
    if (r < 0) {
        snprintf(err, errlen, r == LIBUSB_ERROR_BUSY
                 ? "device busy: another program has claimed the interface of %04x:%04x at %s"
                 : "cannot claim the interface of %04x:%04x at %s: %s",
                 d->idVendor, d->idProduct, l->where, usb_link_error_str(r));
        libusb_close(h);
        return r;
    }
    l->handle = h;
    return 0;
}

int usb_link_open(usb_link *l, uint16_t vid, uint16_t pid, const char *serial, char *err,
                  size_t errlen)
{
    libusb_context *ctx;
    libusb_device **list;
    memset(l, 0, sizeof *l);
    int r = libusb_init(&ctx);
    if (r < 0) {
        /* e.g. a container without /dev/bus/usb */
        snprintf(err, errlen, "no sgi device found: USB is not available here (libusb: %s)",
                 usb_link_error_str(r));
        return r;
    }
    ssize_t n = libusb_get_device_list(ctx, &list);
    if (n < 0) {
        snprintf(err, errlen, "cannot list USB devices: %s", usb_link_error_str((int)n));
        libusb_exit(ctx);
        return (int)n;
    }
    libusb_device *pick = NULL;
    struct libusb_device_descriptor pd;
    int candidates = 0;
    for (ssize_t i = 0; i < n; i++) {
        struct libusb_device_descriptor d;
        if (!matches(list[i], vid, pid, &d))
            continue;
        if (serial) {
            libusb_device_handle *h;
            unsigned char s[64] = "";
            if (libusb_open(list[i], &h) != 0)
                continue;
            if (d.iSerialNumber)
                libusb_get_string_descriptor_ascii(h, d.iSerialNumber, s, sizeof s);
            libusb_close(h);
            if (strcmp((char *)s, serial))
                continue;
        }
        candidates++;
        if (!pick) {
            pick = list[i];
            pd = d;
        }
    }
    if (!pick) {
        snprintf(err, errlen, "no sgi device found (looked for %04x:%04x%s%s): is it plugged in?",
                 vid, pid, serial ? " with serial " : "", serial ? serial : "");
        r = LIBUSB_ERROR_NOT_FOUND;
    } else if (candidates > 1) {
        snprintf(err, errlen, "%d devices %04x:%04x found: choose one with --serial "
                 "(see sgi-flash list)", candidates, vid, pid);
        r = LIBUSB_ERROR_NOT_FOUND;
    } else {
        r = open_one(l, pick, &pd, err, errlen);
    }
    libusb_free_device_list(list, 1);
    if (r < 0) {
        libusb_exit(ctx);
        return r;
    }
    l->ctx = ctx;
    return 0;
}

void usb_link_close(usb_link *l)
{
    if (l->handle) {
        libusb_release_interface(l->handle, l->iface);
        libusb_close(l->handle);
    }
    if (l->ctx)
        libusb_exit(l->ctx);
    l->handle = l->ctx = NULL;
}

/* after a stall the endpoint must be cleared before anything else goes */
static int transfer(usb_link *l, uint8_t ep, uint8_t *buf, int len, int *got, unsigned timeout_ms)
{
    int r = libusb_bulk_transfer(l->handle, ep, buf, len, got, timeout_ms);
    if (r == LIBUSB_ERROR_PIPE)
        libusb_clear_halt(l->handle, ep);
    return r;
}

int usb_link_send(void *io, const uint8_t *msg, size_t len, unsigned timeout_ms)
{
    usb_link *l = io;
    int got = 0;
    int r = transfer(l, l->ep_out, (uint8_t *)msg, (int)len, &got, timeout_ms);
    if (r == 0 && got != (int)len)
        r = LIBUSB_ERROR_IO;
    return r;
}

int usb_link_recv(void *io, uint8_t *buf, size_t cap, unsigned timeout_ms)
{
    usb_link *l = io;
    int got = 0;
    int r = transfer(l, l->ep_in, buf, (int)cap, &got, timeout_ms);
    return r < 0 ? r : got;
}

int usb_link_retryable(int err)
{
    return err == LIBUSB_ERROR_TIMEOUT || err == LIBUSB_ERROR_PIPE || err == LIBUSB_ERROR_IO ||
           err == LIBUSB_ERROR_OVERFLOW || err == LIBUSB_ERROR_INTERRUPTED;
}

int usb_link_gone(int err)
{
    return err == LIBUSB_ERROR_NO_DEVICE;
}

const char *usb_link_error_str(int err)
{
    switch (err) {
    case LIBUSB_ERROR_TIMEOUT: return "timeout: the device did not answer in time";
    case LIBUSB_ERROR_NO_DEVICE: return "the device was disconnected";
    case LIBUSB_ERROR_PIPE: return "the device stalled the endpoint";
    case LIBUSB_ERROR_ACCESS: return "permission denied";
    case LIBUSB_ERROR_BUSY: return "device busy";
    case LIBUSB_ERROR_OVERFLOW: return "the device sent more than asked for";
    case LIBUSB_ERROR_IO: return "USB input/output error";
    default: return libusb_strerror((enum libusb_error)err);
    }
}
