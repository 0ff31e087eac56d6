/* usbfs_server.c - usbdevfs ioctls of the emulated device (see usbfs_server.h). */
#define _GNU_SOURCE
#include "usbfs_server.h"

#include <errno.h>
#include <fcntl.h>
#include <sys/ioctl.h>
#include <linux/usb/ch9.h>
#include <linux/usbdevice_fs.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#define DEVNODE "/dev/bus/usb/001/001"
#define SYSPATH "/devices/pci0000:00/usb1/1-1"


static int64_t now_ms(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (int64_t)ts.tv_sec * 1000 + ts.tv_nsec / 1000000;
}

/* ---- waking the client --------------------------------------------------- */

/* The client polls the node for POLLOUT: writable iff there is something
 * to reap (or the device is gone). */
static void update_wakeup(usbfs_server *e)
{
    if (e->fifo < 0)
        return;
    int ready = !g_queue_is_empty(&e->done) || e->dev.gone;
    char buf[4096];
    if (ready && e->fifo_full) {
        while (read(e->fifo, buf, sizeof buf) > 0)
            ;
        e->fifo_full = 0;
    } else if (!ready && !e->fifo_full) {
        memset(buf, 0, sizeof buf);
        while (write(e->fifo, buf, sizeof buf) > 0)
            ;
        /* a pipe reports POLLOUT while a page is free: fill it to the byte */
        while (write(e->fifo, buf, 1) > 0)
            ;
        e->fifo_full = 1;
    }
}

/* ---- URBs ---------------------------------------------------------------- */

/* an URB and the client (connection) that submitted it */
typedef struct {
    UMockdevIoctlData *d;
    UMockdevIoctlClient *owner;
} urb_ref;

static struct usbdevfs_urb *urb_of(const urb_ref *r)
{
    return (struct usbdevfs_urb *)r->d->data;
}

static void urb_free(gpointer p)
{
    urb_ref *r = p;
    umockdev_ioctl_data_unref(r->d);
    g_free(r);
}

static void complete_urb(usbfs_server *e, urb_ref *r, int status, int actual)
{
    urb_of(r)->status = status;
    urb_of(r)->actual_length = actual;
    g_queue_push_tail(&e->done, r);
}

/* answer waiting IN URBs with the responses that are due */
static void serve_in(usbfs_server *e)
{
    while (e->pending_in) {
        urb_ref *r = e->pending_in->data;
        struct usbdevfs_urb *u = urb_of(r);
        int n = usbdev_in(&e->dev, u->buffer, (size_t)u->buffer_length, now_ms());
        if (n == -EAGAIN)
            break;
        e->pending_in = g_list_delete_link(e->pending_in, e->pending_in);
        complete_urb(e, r, n < 0 ? (n == -ENODEV ? -ESHUTDOWN : n) : 0, n < 0 ? 0 : n);
    }
}

/* Forget the URBs of one client (drop_mine) or of every other one: they
 * point into a process that has closed the device or died. */
static void drop_urbs(usbfs_server *e, UMockdevIoctlClient *c, int drop_mine)
{
    for (GList *l = e->pending_in, *next; l; l = next) {
        next = l->next;
        if ((((urb_ref *)l->data)->owner == c) == drop_mine) {
            urb_free(l->data);
            e->pending_in = g_list_delete_link(e->pending_in, l);
        }
    }
    for (GList *l = e->done.head, *next; l; l = next) {
        next = l->next;
        if ((((urb_ref *)l->data)->owner == c) == drop_mine) {
            urb_free(l->data);
            g_queue_delete_link(&e->done, l);
        }
    }
}

static int submit(usbfs_server *e, UMockdevIoctlClient *c, UMockdevIoctlData *arg)
{
    UMockdevIoctlData *d = umockdev_ioctl_data_resolve(arg, 0, sizeof(struct usbdevfs_urb), NULL);
    if (!d)
        return EFAULT;
    struct usbdevfs_urb *u = (struct usbdevfs_urb *)d->data;
    if (u->buffer_length < 0 ||
        !umockdev_ioctl_data_resolve(d, G_STRUCT_OFFSET(struct usbdevfs_urb, buffer),
                                     (gsize)u->buffer_length, NULL)) {
        umockdev_ioctl_data_unref(d);
        return EFAULT;
    }
    /* resolve() keeps the child in its parent: the buffer lives as long as d */
    if (e->dev.gone) {
        umockdev_ioctl_data_unref(d);
        return ENODEV;
    }
    urb_ref *r = g_new(urb_ref, 1);
    r->d = d;
    r->owner = c;
    uint8_t *buf = u->buffer;
    if (u->type == USBDEVFS_URB_TYPE_CONTROL && u->endpoint == 0 && u->buffer_length >= 8) {
        int n = usbdev_control(&e->dev, buf, buf + 8, (size_t)u->buffer_length - 8);
        complete_urb(e, r, n < 0 ? n : 0, n < 0 ? 0 : n);
    } else if (u->type == USBDEVFS_URB_TYPE_BULK && u->endpoint == USBDEV_EP_OUT) {
        int n = usbdev_out(&e->dev, buf, (size_t)u->buffer_length, now_ms());
        complete_urb(e, r, n == -ENODEV ? -ESHUTDOWN : n, n == 0 ? u->buffer_length : 0);
        serve_in(e); /* an answer due now, or -ESHUTDOWN if the device just went away */
    } else if (u->type == USBDEVFS_URB_TYPE_BULK && u->endpoint == USBDEV_EP_IN) {
        e->pending_in = g_list_append(e->pending_in, r);
        serve_in(e);
    } else {
        urb_free(r);
        return EINVAL;
    }
    g_cond_signal(&e->changed);
    return 0;
}

/* the client's oldest completed URB */
static int reap(usbfs_server *e, UMockdevIoctlClient *c, UMockdevIoctlData *arg)
{
    serve_in(e);
    GList *l = e->done.head;
    while (l && ((urb_ref *)l->data)->owner != c)
        l = l->next;
    if (!l)
        return e->dev.gone ? ENODEV : EAGAIN;
    urb_ref *r = l->data;
    UMockdevIoctlData *p = umockdev_ioctl_data_resolve(arg, 0, sizeof(gpointer), NULL);
    if (!p)
        return EFAULT;
    g_queue_delete_link(&e->done, l);
    umockdev_ioctl_data_set_ptr(p, 0, r->d); /* hands the URB (and its buffer) back */
    umockdev_ioctl_data_unref(p);
    urb_free(r);
    return 0;
}

static int discard(usbfs_server *e, UMockdevIoctlClient *c, UMockdevIoctlData *arg)
{
    gulong addr = (gulong) * (void **)arg->data;
    for (GList *l = e->pending_in; l; l = l->next) {
        urb_ref *r = l->data;
        if (r->owner == c && r->d->client_addr == addr) {
            e->pending_in = g_list_delete_link(e->pending_in, l);
            complete_urb(e, r, -ENOENT, 0); /* a discarded URB is still reaped, with -ENOENT */
            return 0;
        }
    }
    return EINVAL;
}

static int put_u32(UMockdevIoctlData *arg, uint32_t v)
{
    UMockdevIoctlData *d = umockdev_ioctl_data_resolve(arg, 0, sizeof v, NULL);
    if (!d)
        return EFAULT;
    memcpy(d->data, &v, sizeof v);
    umockdev_ioctl_data_unref(d);
    return 0;
}

static int connect_info(UMockdevIoctlData *arg)
{
    UMockdevIoctlData *d = umockdev_ioctl_data_resolve(arg, 0, sizeof(struct usbdevfs_connectinfo), NULL);
    if (!d)
        return EFAULT;
    struct usbdevfs_connectinfo ci = {.devnum = 1, .slow = 0};
    memcpy(d->data, &ci, sizeof ci);
    umockdev_ioctl_data_unref(d);
    return 0;
}

static const char *ioctl_name(gulong req)
{
    switch (req) {
    case USBDEVFS_SUBMITURB: return "SUBMITURB";
    case USBDEVFS_REAPURBNDELAY: return "REAPURBNDELAY";
    case USBDEVFS_REAPURB: return "REAPURB";
    case USBDEVFS_DISCARDURB: return "DISCARDURB";
    case USBDEVFS_CLAIMINTERFACE: return "CLAIMINTERFACE";
    case USBDEVFS_RELEASEINTERFACE: return "RELEASEINTERFACE";
    case USBDEVFS_GET_CAPABILITIES: return "GET_CAPABILITIES";
    case USBDEVFS_CLEAR_HALT: return "CLEAR_HALT";
    default: return "?";
    }
}

static gboolean on_ioctl(UMockdevIoctlBase *h, UMockdevIoctlClient *c, gpointer user)
{
    (void)h;
    usbfs_server *e = user;
    gulong req = umockdev_ioctl_client_get_request(c);
    UMockdevIoctlData *arg = umockdev_ioctl_client_get_arg(c);
    int err = 0, result = 0;
    g_mutex_lock(&e->lock);
    switch (req) {
    case USBDEVFS_GET_CAPABILITIES:
        err = put_u32(arg, USBDEVFS_CAP_BULK_CONTINUATION | USBDEVFS_CAP_NO_PACKET_SIZE_LIM |
                               USBDEVFS_CAP_REAP_AFTER_DISCONNECT | USBDEVFS_CAP_ZERO_PACKET);
        break;
    case USBDEVFS_CLAIMINTERFACE:
    case USBDEVFS_DISCONNECT_CLAIM:
        err = e->dev.gone ? ENODEV : e->dev.faults.busy ? EBUSY : 0;
        if (!err)
            drop_urbs(e, c, 0); /* the interface is the claimer's alone now */
        break;
    case USBDEVFS_CLEAR_HALT:
        e->dev.halted = 0;
        err = e->dev.gone ? ENODEV : 0;
        break;
    case USBDEVFS_RELEASEINTERFACE:
    case USBDEVFS_SETINTERFACE:
    case USBDEVFS_SETCONFIGURATION:
    case USBDEVFS_RESET:
    case USBDEVFS_RESETEP:
        err = e->dev.gone ? ENODEV : 0;
        break;
    case USBDEVFS_GETDRIVER:
    case USBDEVFS_IOCTL:
        err = ENODATA; /* no kernel driver bound */
        break;
    case USBDEVFS_CONNECTINFO:
        err = connect_info(arg);
        break;
    case USBDEVFS_GET_SPEED:
        result = USB_SPEED_HIGH;
        break;
    case USBDEVFS_SUBMITURB:
        err = submit(e, c, arg);
        break;
    case USBDEVFS_REAPURB:
    case USBDEVFS_REAPURBNDELAY:
        err = reap(e, c, arg);
        break;
    case USBDEVFS_DISCARDURB:
        err = discard(e, c, arg);
        break;
    default:
        err = ENOTTY;
        break;
    }
    if (e->verbose && req != USBDEVFS_REAPURBNDELAY)
        fprintf(stderr, "sgi-usb-emu: ioctl %s (0x%lx): %s\n", ioctl_name(req), req,
                err ? strerror(err) : "ok");
    update_wakeup(e);
    g_mutex_unlock(&e->lock);
    umockdev_ioctl_client_complete(c, err ? -1 : result, err);
    return TRUE;
}

/* A client went away (closed the device, or died with URBs in flight):
 * forget its URBs.  The firmware keeps running, as a device does when its
 * host goes away; a stale answer is told apart by its sequence number. */
static void on_client_vanished(UMockdevIoctlBase *h, UMockdevIoctlClient *c, gpointer user)
{
    (void)h;
    usbfs_server *e = user;
    g_mutex_lock(&e->lock);
    drop_urbs(e, c, 1);
    update_wakeup(e);
    g_mutex_unlock(&e->lock);
}

/* completes IN URBs whose (late) responses fall due */
static gpointer clock_thread(gpointer user)
{
    usbfs_server *e = user;
    g_mutex_lock(&e->lock);
    while (!e->quit) {
        int64_t due = e->pending_in ? usbdev_next_due(&e->dev) : -1;
        if (due >= 0 && due <= now_ms()) {
            serve_in(e);
            update_wakeup(e);
            continue;
        }
        gint64 until = g_get_monotonic_time() + (due >= 0 ? (due - now_ms()) * 1000 : G_USEC_PER_SEC);
        g_cond_wait_until(&e->changed, &e->lock, until);
    }
    g_mutex_unlock(&e->lock);
    return NULL;
}

/* ---- the testbed device ---------------------------------------------------- */

static char *device_record(void)
{
    uint8_t desc[64];
    size_t n = usbdev_descriptors(desc, sizeof desc);
    GString *s = g_string_new(NULL);
    g_string_append(s, "P: " SYSPATH "\nN: bus/usb/001/001\n"
                       "E: SUBSYSTEM=usb\nE: DEVTYPE=usb_device\nE: DRIVER=usb\n"
                       "E: BUSNUM=001\nE: DEVNUM=001\nE: DEVNAME=" DEVNODE "\n");
    g_string_append_printf(s, "E: PRODUCT=%x/%x/%x\n", USBDEV_VID, USBDEV_PID, FW_VERSION);
    g_string_append(s, "A: busnum=1\\n\nA: devnum=1\\n\nA: speed=480\\n\n"
                       "A: bConfigurationValue=1\\n\nA: bNumConfigurations=1\\n\n");
    g_string_append_printf(s, "A: idVendor=%04x\\n\nA: idProduct=%04x\\n\n", USBDEV_VID, USBDEV_PID);
    g_string_append(s, "H: descriptors=");
    for (size_t i = 0; i < n; i++)
        g_string_append_printf(s, "%02X", desc[i]);
    g_string_append(s, "\n");
    return g_string_free(s, FALSE);
}

/* make the device node a FIFO, full, so the client sleeps in poll() */
static int make_fifo_node(usbfs_server *e, const char *root)
{
    char *node = g_build_filename(root, DEVNODE, NULL);
    int ok = unlink(node) == 0 && mkfifo(node, 0666) == 0 &&
             (e->fifo = open(node, O_RDWR | O_NONBLOCK)) >= 0;
    g_free(node);
    if (!ok)
        return -1;
    e->fifo_full = 0;
    update_wakeup(e);
    return 0;
}

int usbfs_server_start(usbfs_server *s, UMockdevTestbed *tb, int plain_node, char *err,
                       size_t errlen)
{
    s->fifo = -1;
    s->testbed = tb;
    g_mutex_init(&s->lock);
    g_cond_init(&s->changed);
    g_queue_init(&s->done);
    s->handler = umockdev_ioctl_base_new();
    g_signal_connect(s->handler, "handle-ioctl", G_CALLBACK(on_ioctl), s);
    g_signal_connect(s->handler, "client-vanished", G_CALLBACK(on_client_vanished), s);
    GError *gerr = NULL;
    char *record = device_record();
    /* attach first: the node must answer by the time it exists */
    int ok = umockdev_testbed_attach_ioctl(tb, DEVNODE, s->handler, &gerr) &&
             umockdev_testbed_add_from_string(tb, record, &gerr);
    g_free(record);
    if (!ok) {
        snprintf(err, errlen, "umockdev: %s", gerr ? gerr->message : "failed");
        if (gerr)
            g_error_free(gerr);
        return -1;
    }
    char *root = umockdev_testbed_get_root_dir(tb);
    int fifo_failed = !plain_node && make_fifo_node(s, root) != 0;
    g_free(root);
    if (fifo_failed) {
        snprintf(err, errlen, "cannot make the device node a FIFO: %s", strerror(errno));
        return -1;
    }
    s->clock = g_thread_new("clock", clock_thread, s);
    return 0;
}

void usbfs_server_stop(usbfs_server *s)
{
    if (s->clock) {
        g_mutex_lock(&s->lock);
        s->quit = 1;
        g_cond_signal(&s->changed);
        g_mutex_unlock(&s->lock);
        g_thread_join(s->clock);
        s->clock = NULL;
    }
    umockdev_testbed_detach_ioctl(s->testbed, DEVNODE, NULL);
    g_object_unref(s->handler);
    drop_urbs(s, NULL, 0); /* every URB left */
    if (s->fifo >= 0)
        close(s->fifo);
    s->fifo = -1;
}
