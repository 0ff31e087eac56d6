/*
 * usb_link.h - the device over libusb-1.0: find it by vendor/product id
 * (and serial), claim its vendor interface, one message per bulk
 * transfer.  Errors are libusb's (negative), with messages that say what
 * to do about them.
 */
#ifndef SGI_USB_LINK_H
#define SGI_USB_LINK_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

typedef struct {
    void *ctx;    /* libusb_context */
    void *handle; /* libusb_device_handle */
    int iface;
    uint8_t ep_out, ep_in;
    char where[96]; /* "bus 1 device 4 (serial ...)" */
} usb_link;

/* Print one line per matching device.  The count, or a libusb error. */
int usb_link_list(uint16_t vid, uint16_t pid, FILE *out);

/* Open the device; with several, `serial` chooses (NULL: there must be
 * exactly one).  0, or a libusb error with a message in err. */
int usb_link_open(usb_link *l, uint16_t vid, uint16_t pid, const char *serial, char *err,
                  size_t errlen);
void usb_link_close(usb_link *l);

/* fw_client's link calls (io is the usb_link) */
int usb_link_send(void *io, const uint8_t *msg, size_t len, unsigned timeout_ms);
int usb_link_recv(void *io, uint8_t *buf, size_t cap, unsigned timeout_ms);

/* Whether a link error is worth resending the message for (timeout,
 * stall, I/O error), and whether it means the device is gone. */
int usb_link_retryable(int err);
int usb_link_gone(int err);

/* What a link error means. */
const char *usb_link_error_str(int err);

#endif
