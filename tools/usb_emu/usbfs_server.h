/*
 * usbfs_server.h - answers the usbdevfs ioctls of a umockdev testbed
 * device node for an emulated device (usb_device.h): URBs on its bulk
 * endpoints and endpoint 0, claims, capabilities, discards.
 *
 * The handlers run on umockdev's ioctl thread and never block.  The
 * device node is made a FIFO kept full while nothing is there to reap,
 * so a client's poll() sleeps instead of spinning; it is drained when a
 * URB completes.  A clock thread completes responses that a `slow` fault
 * holds back.
 */
#ifndef SGI_USBFS_SERVER_H
#define SGI_USBFS_SERVER_H

#include <umockdev.h>

#include "usb_device.h"

typedef struct {
    GMutex lock; /* guards everything below */
    GCond changed;
    usbdev dev;        /* the device; power it on before starting */
    GList *pending_in; /* IN URBs waiting for a response */
    GQueue done;       /* completed URBs, reaped in order by their owners */
    int fifo;          /* our end of the device node; -1 when it is a plain file */
    int fifo_full;
    int quit;
    int verbose;       /* log every ioctl on stderr */
    GThread *clock;
    UMockdevIoctlBase *handler;
    UMockdevTestbed *testbed;
} usbfs_server;

/* Add the device to the testbed at bus 1, device 1 (/dev/bus/usb/001/001)
 * and serve it; with plain_node, leave the node a plain file.  0, or -1
 * with a message in err. */
int usbfs_server_start(usbfs_server *s, UMockdevTestbed *tb, int plain_node, char *err,
                       size_t errlen);
void usbfs_server_stop(usbfs_server *s);

#endif
