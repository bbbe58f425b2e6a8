/*
 * membus.c - the in-memory bus. See membus.h.
 */
#include "membus.h"

#include <errno.h>
#include <string.h>

_Static_assert(MEMBUS_MAX_PORTS <= 8, "membus_t.std_ports holds one bit per port in a byte");

void membus_init(membus_t *b)
{
    memset(b, 0, sizeof(*b));
}

int membus_add_port(membus_t *b, const membus_port_t *port)
{
    if (b->nports == MEMBUS_MAX_PORTS)
        return -ENOSPC;
    b->ports[b->nports] = *port;
    for (canid_t id = 0; id <= CAN_SFF_MASK; id++)
        if (membus_filter_match(port->filters, port->n_filters, id))
            b->std_ports[id] |= (uint8_t)(1u << b->nports);
    return b->nports++;
}

/* The next free queue slot for @sender, or -1 (full: counted). */
static long take_slot(membus_t *b, int sender)
{
    if (b->count == MEMBUS_QUEUE) {
        b->dropped++;
        return -1;
    }
    size_t tail = (b->head + b->count) % MEMBUS_QUEUE;

    b->q[tail].sender = sender;
    b->count++;
    b->sent++;
    return (long)tail;
}

int membus_send(membus_t *b, int sender, const struct can_frame *f)
{
    long t = take_slot(b, sender);

    if (t < 0)
        return -ENOBUFS;
    b->q[t].f = *f;
    b->q[t].is_fd = false;
    return 0;
}

int membus_send_fd(membus_t *b, int sender, const struct canfd_frame *f)
{
    long t = take_slot(b, sender);

    if (t < 0)
        return -ENOBUFS;
    b->fdq[t] = *f;
    b->q[t].is_fd = true;
    return 0;
}

int membus_filter_match(const struct can_filter *filters, size_t n, canid_t id)
{
    if (filters == NULL || n == 0)
        return 1;
    for (size_t i = 0; i < n; i++)
        if ((id & filters[i].can_mask) == (filters[i].can_id & filters[i].can_mask))
            return 1;
    return 0;
}

int membus_set_faults(membus_t *b, fault_bus_t *fb)
{
    for (int p = 0; p < b->nports; p++)
        if (fault_bus_add_receiver(fb, b->ports[p].name) != p)
            return -ENOSPC;
    b->faults = fb;
    return 0;
}

/* The ports (bit = index) whose filters take @id, from the table for a standard identifier. */
static uint32_t takers(const membus_t *b, canid_t id)
{
    uint32_t ports = 0;

    if (id <= CAN_SFF_MASK)
        return b->std_ports[id];
    for (int p = 0; p < b->nports; p++)
        if (membus_filter_match(b->ports[p].filters, b->ports[p].n_filters, id))
            ports |= 1u << p;
    return ports;
}

/* One frame to the ports in @mask (bit = port index) but @sender, through their filters, in port order. */
static uint64_t deliver(membus_t *b, const struct can_frame *f, int sender, uint32_t mask)
{
    uint64_t delivered = 0;
    uint32_t own = sender >= 0 && sender < MEMBUS_MAX_PORTS ? 1u << sender : 0u;
    uint32_t ports = takers(b, f->can_id) & mask & ~own;

    for (; ports != 0; ports &= ports - 1) {
        membus_port_t *port = &b->ports[__builtin_ctz(ports)];

        port->received++;
        delivered++;
        if (port->deliver_fd != NULL) {
            struct canfd_frame c = { .can_id = f->can_id, .len = f->len };

            memcpy(c.data, f->data, sizeof(f->data));
            port->deliver_fd(port->ctx, &c, false);
        } else
            port->deliver(port->ctx, f);
    }
    return delivered;
}

/* A CAN FD frame to every port that takes FD frames but @sender, through their filters. */
static uint64_t deliver_fd(membus_t *b, const struct canfd_frame *f, int sender)
{
    uint64_t delivered = 0;

    for (int p = 0; p < b->nports; p++) {
        membus_port_t *port = &b->ports[p];

        if (p == sender || port->deliver_fd == NULL ||
            !membus_filter_match(port->filters, port->n_filters, f->can_id))
            continue;
        port->received++;
        delivered++;
        port->deliver_fd(port->ctx, f, true);
    }
    return delivered;
}

uint64_t membus_run(membus_t *b)
{
    static fault_out_t out[FAULT_OUT_MAX]; /* one bus per process; too large for the stack */
    uint64_t delivered = 0;

    while (b->count > 0) {
        if (b->q[b->head].is_fd) {
            struct canfd_frame fd = b->fdq[b->head];
            int fd_sender = b->q[b->head].sender;

            b->head = (b->head + 1) % MEMBUS_QUEUE;
            b->count--;
            delivered += deliver_fd(b, &fd, fd_sender);
            continue;
        }
        struct can_frame f = b->q[b->head].f;
        int sender = b->q[b->head].sender;

        b->head = (b->head + 1) % MEMBUS_QUEUE;
        b->count--;
        if (b->faults == NULL) {
            delivered += deliver(b, &f, sender, UINT32_MAX);
            continue;
        }
        size_t n = fault_bus_frame(b->faults, &f, sender, out);

        for (size_t k = 0; k < n; k++)
            delivered += deliver(b, &out[k].f, sender, out[k].mask);
    }
    return delivered;
}
