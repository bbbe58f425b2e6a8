/*
 * can_socket.c - SocketCAN raw socket: filters, error frames, timestamps,
 * non-blocking send. See can_socket.h for the contract.
 */
#include "can_socket.h"

#include <errno.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <sys/uio.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>

#include "can_fd.h"

int can_sock_is_down_errno(int err)
{
    if (err < 0)
        err = -err;
    return err == ENETDOWN || err == ENXIO || err == ENODEV;
}

const char *can_bus_state_name(can_bus_state_t state)
{
    switch (state) {
    case CANBUS_ACTIVE:
        return "error-active";
    case CANBUS_WARNING:
        return "warning";
    case CANBUS_PASSIVE:
        return "passive";
    case CANBUS_OFF:
        return "bus-off";
    case CANBUS_DOWN:
        return "down";
    }
    return "unknown";
}

static int set_opt(int fd, int level, int name, const void *val, socklen_t len)
{
    if (setsockopt(fd, level, name, val, len) < 0)
        return -errno;
    return 0;
}

int can_sock_open(can_sock_t *s, const char *ifname)
{
    struct ifreq ifr;
    struct sockaddr_can addr;
    size_t len;
    int one = 1;
    int r;

    if (s == NULL)
        return -EINVAL;
    memset(s, 0, sizeof(*s));
    s->fd = -1;
    s->n_user_filters = -1;
    s->n_saved_filters = -2; /* none set: the kernel's default, every frame */
    if (ifname == NULL)
        return -EINVAL;
    len = strlen(ifname);
    if (len == 0 || len >= IF_NAMESIZE)
        return -EINVAL;
    memcpy(s->ifname, ifname, len + 1);

    s->fd = socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_RAW);
    if (s->fd < 0) {
        r = -errno;
        s->fd = -1;
        return r;
    }

    memset(&ifr, 0, sizeof(ifr));
    memcpy(ifr.ifr_name, ifname, len + 1);
    if (ioctl(s->fd, SIOCGIFINDEX, &ifr) < 0) {
        /* the kernel says ENODEV for an unknown name */
        r = -errno;
        goto fail;
    }
    s->ifindex = ifr.ifr_ifindex;

    {
        can_err_mask_t mask = CAN_SOCK_ERR_MASK_ALL;
        r = set_opt(s->fd, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &mask, sizeof(mask));
        /* Error frames are extra knowledge, not needed to talk: where the option
         * is unknown (ENOPROTOOPT: qemu-user 7.2 translates neither it nor the
         * two SOL_SOCKET options below) the socket works without them and says
         * so in no_err_frames. */
        if (r == -ENOPROTOOPT)
            s->no_err_frames = 1;
        else if (r < 0)
            goto fail;
        s->err_mask = s->no_err_frames ? 0 : mask;
    }
    /* likewise: without them frames are stamped on arrival in user space and
     * the kernel's drops on a full queue are not counted */
    r = set_opt(s->fd, SOL_SOCKET, SO_TIMESTAMPNS, &one, sizeof(one));
    if (r == -ENOPROTOOPT)
        s->no_timestamps = 1;
    else if (r < 0)
        goto fail;
    r = set_opt(s->fd, SOL_SOCKET, SO_RXQ_OVFL, &one, sizeof(one));
    if (r == -ENOPROTOOPT)
        s->no_drop_count = 1;
    else if (r < 0)
        goto fail;

    memset(&addr, 0, sizeof(addr));
    addr.can_family = AF_CAN;
    addr.can_ifindex = s->ifindex;
    if (bind(s->fd, (const struct sockaddr *)&addr, sizeof(addr)) < 0) {
        r = -errno;
        goto fail;
    }
    s->state = CANBUS_ACTIVE;
    return 0;

fail:
    close(s->fd);
    s->fd = -1;
    return r;
}

int can_sock_set_filters(can_sock_t *s, const struct can_filter *filters, size_t n)
{
    if (s == NULL || s->fd < 0 || (filters == NULL && n > 0))
        return -EINVAL;
    if (n > 512) /* the kernel's CAN_RAW_FILTER_MAX */
        return -EINVAL;
    /* n == 0 with a NULL pointer is the kernel's "receive no data frames" */
    int r = set_opt(s->fd, SOL_CAN_RAW, CAN_RAW_FILTER, filters, (socklen_t)(n * sizeof(struct can_filter)));
    int keep = n <= CAN_SOCK_USER_FILTERS_MAX;

    /* kept for can_sock_rebind() (the kernel forgets them with the interface) */
    if (keep && n > 0)
        memcpy(s->user_filters, filters, n * sizeof(*filters));
    s->n_saved_filters = keep ? (int)n : -1;
    if (r != -ENOPROTOOPT)
        return r;
    /* The option unknown (qemu-user): the same filters applied on receive,
     * so the caller sees what the kernel would have passed. */
    if (!keep)
        return r;
    s->n_user_filters = (int)n;
    return 0;
}

/* A kernel CAN_RAW_FILTER match, done here for a socket that filters in user space. */
static int user_filter_passes(const can_sock_t *s, canid_t id)
{
    for (int i = 0; i < s->n_user_filters; i++) {
        const struct can_filter *f = &s->user_filters[i];
        canid_t mask = f->can_mask & ~CAN_INV_FILTER;
        int hit = ((id ^ f->can_id) & mask) == 0;

        if ((f->can_id & CAN_INV_FILTER) ? !hit : hit)
            return 1;
    }
    return 0;
}

int can_sock_set_err_mask(can_sock_t *s, can_err_mask_t mask)
{
    int r;

    if (s == NULL || s->fd < 0)
        return -EINVAL;
    r = set_opt(s->fd, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &mask, sizeof(mask));
    if (r == 0)
        s->err_mask = mask;
    /* no error frames is what a socket without the option has already */
    if (r == -ENOPROTOOPT && mask == 0)
        return 0;
    return r;
}

int can_sock_set_rcvbuf(can_sock_t *s, int bytes)
{
    if (s == NULL || s->fd < 0 || bytes <= 0)
        return -EINVAL;
    /* with CAP_NET_ADMIN the size may pass net.core.rmem_max; else the capped one */
    if (set_opt(s->fd, SOL_SOCKET, SO_RCVBUFFORCE, &bytes, sizeof(bytes)) == 0)
        return 0;
    return set_opt(s->fd, SOL_SOCKET, SO_RCVBUF, &bytes, sizeof(bytes));
}

/* A frame got through: an interface we thought down is evidently back. */
static void note_traffic(can_sock_t *s)
{
    if (s->state == CANBUS_DOWN)
        s->state = CANBUS_ACTIVE;
}

/* The send errno as can_sock_send() reports and counts it. */
static int send_error(can_sock_t *s, int err)
{
    if (err == EAGAIN || err == EWOULDBLOCK) {
        s->cnt.tx_again++;
        return -EAGAIN;
    }
    if (err == ENOBUFS) {
        s->cnt.tx_nobufs++;
        return -ENOBUFS;
    }
    if (can_sock_is_down_errno(err)) {
        s->cnt.tx_down++;
        s->state = CANBUS_DOWN;
        return -ENETDOWN;
    }
    s->cnt.tx_err++;
    return -err;
}

int can_sock_send(can_sock_t *s, const struct can_frame *frame)
{
    ssize_t n;
    int err;

    if (s == NULL || s->fd < 0 || frame == NULL || frame->can_dlc > CAN_MAX_DLEN)
        return -EINVAL;
    do {
        n = send(s->fd, frame, sizeof(*frame), MSG_DONTWAIT);
    } while (n < 0 && errno == EINTR);

    if (n == (ssize_t)sizeof(*frame)) {
        s->cnt.tx_ok++;
        note_traffic(s);
        return 0;
    }
    if (n >= 0) {
        s->cnt.tx_err++;
        return -EIO;
    }
    err = errno;
    return send_error(s, err);
}

/* The bytes frame @f takes on the wire of socket @s (its MTU), or 0 when its length is invalid there. */
typedef size_t (*frame_mtu_fn)(const can_sock_t *s, const void *f);

/*
 * One sendmmsg(2) of up to CAN_SOCK_BATCH_MAX frames @frames[0..n-1], each
 * @stride bytes apart in the caller's array and @mtu(frame) bytes long.
 * Return: as can_sock_send_many().
 */
static int send_batch(can_sock_t *s, const void *frames, size_t stride, size_t n, frame_mtu_fn mtu)
{
    struct mmsghdr msgs[CAN_SOCK_BATCH_MAX];
    struct iovec iov[CAN_SOCK_BATCH_MAX];
    int r;

    if (s == NULL || s->fd < 0 || (frames == NULL && n > 0))
        return -EINVAL;
    if (n > CAN_SOCK_BATCH_MAX)
        n = CAN_SOCK_BATCH_MAX;
    if (n == 0)
        return 0;
    memset(msgs, 0, sizeof(msgs));
    for (size_t i = 0; i < n; i++) {
        const void *f = (const uint8_t *)frames + i * stride;

        /* the kernel only reads the buffer: dropping const here is safe */
        iov[i].iov_base = (void *)(uintptr_t)f;
        if ((iov[i].iov_len = mtu(s, f)) == 0)
            return -EINVAL;
        msgs[i].msg_hdr.msg_iov = &iov[i];
        msgs[i].msg_hdr.msg_iovlen = 1;
    }
    do {
        r = sendmmsg(s->fd, msgs, (unsigned)n, MSG_DONTWAIT);
    } while (r < 0 && errno == EINTR);
    if (r < 0)
        return send_error(s, errno);
    s->cnt.tx_ok += (uint64_t)r;
    if (r > 0)
        note_traffic(s);
    if ((size_t)r < n)
        s->cnt.tx_again++; /* the rest did not fit: counted once, like one refused send */
    return r;
}

static size_t classical_mtu(const can_sock_t *s, const void *p)
{
    const struct can_frame *f = p;

    (void)s;
    return f->can_dlc <= CAN_MAX_DLEN ? sizeof(*f) : 0;
}

/* A classical frame is the first CAN_MTU bytes of the canfd_frame layout. */
static size_t mixed_mtu(const can_sock_t *s, const void *p)
{
    const struct canfd_frame *f = p;

    if ((f->flags & CANFD_FDF) == 0)
        return f->len <= CAN_MAX_DLEN ? CAN_MTU : 0;
    return s->fd_frames && can_fd_len_valid(f->len) ? CANFD_MTU : 0;
}

int can_sock_send_many(can_sock_t *s, const struct can_frame *frames, size_t n)
{
    return send_batch(s, frames, sizeof(*frames), n, classical_mtu);
}

int can_sock_send_fd_many(can_sock_t *s, const struct canfd_frame *frames, size_t n)
{
    return send_batch(s, frames, sizeof(*frames), n, mixed_mtu);
}

int can_sock_enable_fd(can_sock_t *s)
{
    int on = 1;

    if (s == NULL || s->fd < 0)
        return -EINVAL;
    if (setsockopt(s->fd, SOL_CAN_RAW, CAN_RAW_FD_FRAMES, &on, sizeof(on)) < 0)
        return -errno;
    s->fd_frames = 1;
    return 0;
}

/* Worse states win; only explicit recoveries lower the state. */
static void raise_state(can_sock_t *s, can_bus_state_t st)
{
    if (st > s->state)
        s->state = st;
}

int can_sock_decode_error(can_sock_t *s, const struct can_frame *frame)
{
    canid_t cls;

    if (s == NULL || frame == NULL || !(frame->can_id & CAN_ERR_FLAG))
        return -EINVAL;
    cls = frame->can_id & CAN_ERR_MASK;
    s->cnt.err_frames++;

    if (cls & CAN_ERR_TX_TIMEOUT)
        s->cnt.err_tx_timeout++;
    if (cls & CAN_ERR_LOSTARB)
        s->cnt.err_lostarb++;
    if (cls & CAN_ERR_PROT)
        s->cnt.err_prot++;
    if (cls & CAN_ERR_TRX)
        s->cnt.err_trx++;
    if (cls & CAN_ERR_ACK)
        s->cnt.err_ack++;
    if (cls & CAN_ERR_BUSERROR)
        s->cnt.err_buserror++;
    if (cls & CAN_ERR_CNT) {
        s->tx_err_count = frame->data[6];
        s->rx_err_count = frame->data[7];
    }
    if (cls & CAN_ERR_CRTL) {
        uint8_t c = frame->data[1];
        s->cnt.err_ctrl++;
        if (c & (CAN_ERR_CRTL_RX_OVERFLOW | CAN_ERR_CRTL_TX_OVERFLOW))
            s->cnt.ctrl_overflow++;
        if (c & CAN_ERR_CRTL_ACTIVE) {
            /* recovered to error-active: drop warning/passive (not bus-off, not down) */
            if (s->state == CANBUS_WARNING || s->state == CANBUS_PASSIVE)
                s->state = CANBUS_ACTIVE;
        }
        if (c & (CAN_ERR_CRTL_RX_PASSIVE | CAN_ERR_CRTL_TX_PASSIVE))
            raise_state(s, CANBUS_PASSIVE);
        else if (c & (CAN_ERR_CRTL_RX_WARNING | CAN_ERR_CRTL_TX_WARNING))
            raise_state(s, CANBUS_WARNING);
    }
    if (cls & CAN_ERR_BUSOFF) {
        s->cnt.bus_off++;
        raise_state(s, CANBUS_OFF);
    }
    if (cls & CAN_ERR_RESTARTED) {
        /* the controller is back on the bus, error counters reset */
        s->cnt.restarted++;
        if (s->state == CANBUS_OFF || s->state == CANBUS_WARNING || s->state == CANBUS_PASSIVE)
            s->state = CANBUS_ACTIVE;
    }
    return 0;
}

static void read_cmsgs(can_sock_t *s, struct msghdr *msg, can_rx_t *rx)
{
    struct cmsghdr *c;

    rx->rx_realtime_ns = 0;
    for (c = CMSG_FIRSTHDR(msg); c != NULL; c = CMSG_NXTHDR(msg, c)) {
        if (c->cmsg_level != SOL_SOCKET)
            continue;
        if (c->cmsg_type == SO_TIMESTAMPNS && c->cmsg_len >= CMSG_LEN(sizeof(struct timespec))) {
            struct timespec ts;
            memcpy(&ts, CMSG_DATA(c), sizeof(ts));
            rx->rx_realtime_ns = (uint64_t)ts.tv_sec * 1000000000u + (uint64_t)ts.tv_nsec;
        } else if (c->cmsg_type == SO_RXQ_OVFL && c->cmsg_len >= CMSG_LEN(sizeof(uint32_t))) {
            uint32_t drops;
            memcpy(&drops, CMSG_DATA(c), sizeof(drops));
            /* cumulative in the kernel; count only what is new (wraps at 2^32) */
            s->cnt.rx_overflow += (uint32_t)(drops - s->kernel_drops);
            s->kernel_drops = drops;
        }
    }
}

/* The receive error @err (positive) counted and mapped as can_sock_recv() documents. */
static int recv_error(can_sock_t *s, int err)
{
    if (err == EAGAIN || err == EWOULDBLOCK)
        return -EAGAIN;
    if (can_sock_is_down_errno(err)) {
        s->cnt.rx_down++;
        s->state = CANBUS_DOWN;
        return -ENETDOWN;
    }
    s->cnt.rx_err++;
    return -err;
}

/* One message of @len bytes read into rx->frame (control data in @msg): 1 data frame, 0 consumed. */
static int classify(can_sock_t *s, struct msghdr *msg, size_t len, can_rx_t *rx)
{
    rx->fd = s->fd_frames && len == CANFD_MTU;
    if (len < CAN_MTU || (len != CAN_MTU && !rx->fd)) {
        s->cnt.rx_short++;
        return 0;
    }
    read_cmsgs(s, msg, rx);
    if (rx->fd ? rx->fdframe.len > CANFD_MAX_DLEN : rx->frame.can_dlc > CAN_MAX_DLEN) {
        s->cnt.rx_bad_dlc++;
        return 0;
    }
    note_traffic(s);
    if (rx->frame.can_id & CAN_ERR_FLAG) {
        can_sock_decode_error(s, &rx->frame);
        return 0;
    }
    if (s->n_user_filters >= 0 && !user_filter_passes(s, rx->frame.can_id)) {
        s->cnt.rx_filtered++;
        return 0;
    }
    s->cnt.rx_ok++;
    return 1;
}

/* room for a timespec and a uint32 control message, aligned as cmsg needs */
typedef union {
    char buf[CMSG_SPACE(sizeof(struct timespec)) + CMSG_SPACE(sizeof(uint32_t))];
    struct cmsghdr align;
} rx_ctrl_t;

static void rx_msg_init(struct msghdr *msg, struct iovec *iov, can_rx_t *rx, rx_ctrl_t *ctrl)
{
    memset(&rx->fdframe, 0, sizeof(rx->fdframe));
    iov->iov_base = &rx->fdframe; /* room for a CAN FD frame; a classical one fills its first CAN_MTU bytes */
    iov->iov_len = sizeof(rx->fdframe);
    memset(msg, 0, sizeof(*msg));
    msg->msg_iov = iov;
    msg->msg_iovlen = 1;
    msg->msg_control = ctrl->buf;
    msg->msg_controllen = sizeof(ctrl->buf);
}

int can_sock_recv(can_sock_t *s, can_rx_t *rx)
{
    struct iovec iov;
    struct msghdr msg;
    rx_ctrl_t ctrl;
    ssize_t n;

    if (s == NULL || s->fd < 0 || rx == NULL)
        return -EINVAL;
    rx_msg_init(&msg, &iov, rx, &ctrl);
    do {
        n = recvmsg(s->fd, &msg, MSG_DONTWAIT);
    } while (n < 0 && errno == EINTR);
    if (n < 0)
        return recv_error(s, errno);
    return classify(s, &msg, (size_t)n, rx);
}

int can_sock_recv_many(can_sock_t *s, can_rx_t *rx, size_t max, size_t *n_data)
{
    struct mmsghdr msgs[CAN_SOCK_RECV_MAX];
    struct iovec iov[CAN_SOCK_RECV_MAX];
    rx_ctrl_t ctrl[CAN_SOCK_RECV_MAX];
    can_rx_t tmp[CAN_SOCK_RECV_MAX];
    size_t k = 0;
    int n;

    if (s == NULL || s->fd < 0 || rx == NULL || n_data == NULL || max == 0)
        return -EINVAL;
    *n_data = 0;
    if (max > CAN_SOCK_RECV_MAX)
        max = CAN_SOCK_RECV_MAX;
    for (size_t i = 0; i < max; i++) {
        rx_msg_init(&msgs[i].msg_hdr, &iov[i], &tmp[i], &ctrl[i]);
        msgs[i].msg_len = 0;
    }
    do {
        n = recvmmsg(s->fd, msgs, (unsigned)max, MSG_DONTWAIT, NULL);
    } while (n < 0 && errno == EINTR);
    if (n < 0)
        return recv_error(s, errno);
    if (n == 0)
        return -EAGAIN;
    for (int i = 0; i < n; i++)
        if (classify(s, &msgs[i].msg_hdr, msgs[i].msg_len, &tmp[i]) == 1)
            rx[k++] = tmp[i];
    *n_data = k;
    return n;
}

int can_sock_discard(can_sock_t *s)
{
    can_rx_t rx[CAN_SOCK_RECV_MAX];
    size_t nd;
    int r;

    do
        r = can_sock_recv_many(s, rx, CAN_SOCK_RECV_MAX, &nd);
    while (r == CAN_SOCK_RECV_MAX);
    return r < 0 ? r : -EAGAIN;
}

int can_sock_rebind(can_sock_t *s)
{
    struct ifreq ifr;
    struct sockaddr_can addr;
    int r;

    if (s == NULL || s->fd < 0)
        return -EINVAL;
    if (s->n_saved_filters == -1)
        return -E2BIG;
    memset(&ifr, 0, sizeof(ifr));
    memcpy(ifr.ifr_name, s->ifname, sizeof(ifr.ifr_name));
    if (ioctl(s->fd, SIOCGIFINDEX, &ifr) < 0)
        return -errno;
    memset(&addr, 0, sizeof(addr));
    addr.can_family = AF_CAN;
    addr.can_ifindex = ifr.ifr_ifindex;
    if (bind(s->fd, (const struct sockaddr *)&addr, sizeof(addr)) < 0)
        return -errno;
    s->ifindex = ifr.ifr_ifindex;
    if (s->n_saved_filters >= 0 && s->n_user_filters < 0) {
        r = set_opt(s->fd, SOL_CAN_RAW, CAN_RAW_FILTER, s->n_saved_filters > 0 ? s->user_filters : NULL,
                    (socklen_t)((size_t)s->n_saved_filters * sizeof(struct can_filter)));
        if (r < 0)
            return r;
    }
    if (!s->no_err_frames &&
        (r = set_opt(s->fd, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &s->err_mask, sizeof(s->err_mask))) < 0)
        return r;
    s->state = CANBUS_ACTIVE;
    return 0;
}

int can_sock_missing_options(const can_sock_t *s, char *buf, size_t size)
{
    const struct {
        int missing;
        const char *what;
    } opt[] = {
        { s->no_err_frames, "error frames (CAN_RAW_ERR_FILTER)" },
        { s->no_timestamps, "receive timestamps (SO_TIMESTAMPNS)" },
        { s->no_drop_count, "queue-drop counts (SO_RXQ_OVFL)" },
        { s->n_user_filters >= 0, "kernel receive filters (CAN_RAW_FILTER, done in user space)" },
    };
    size_t used = 0;
    int n = 0;

    if (size > 0)
        buf[0] = '\0';
    for (size_t i = 0; i < sizeof(opt) / sizeof(opt[0]); i++) {
        if (!opt[i].missing)
            continue;
        if (used < size)
            used += (size_t)snprintf(buf + used, size - used, "%s%s", n > 0 ? ", " : "", opt[i].what);
        n++;
    }
    return n;
}

void can_sock_close(can_sock_t *s)
{
    if (s == NULL || s->fd < 0)
        return;
    close(s->fd);
    s->fd = -1;
}
