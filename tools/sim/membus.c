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

int membus_send(membus_t *b, int sender, const struct can_frame *f)
{
    if (b->count == MEMBUS_QUEUE) {
        b->dropped++;
        return -ENOBUFS;
    }
    size_t tail = (b->head + b->count) % MEMBUS_QUEUE;

    b->q[tail].f = *f;
    b->q[tail].sender = sender;
    b->count++;
    b->sent++;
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

/* One frame to the ports in @mask (bit = port index) but @sender, through their filters. */
static uint64_t deliver(membus_t *b, const struct can_frame *f, int sender, uint32_t mask)
{
    uint64_t delivered = 0;
    uint32_t std = f->can_id <= CAN_SFF_MASK ? b->std_ports[f->can_id] : 0;

    for (int p = 0; p < b->nports; p++) {
        membus_port_t *port = &b->ports[p];

        if (p == sender || !(mask & (1u << p)))
            continue;
        if (f->can_id <= CAN_SFF_MASK ? !(std & (1u << p))
                                      : !membus_filter_match(port->filters, port->n_filters, f->can_id))
            continue;
        port->received++;
        delivered++;
        port->deliver(port->ctx, f);
    }
    return delivered;
}

uint64_t membus_run(membus_t *b)
{
    static fault_out_t out[FAULT_OUT_MAX]; /* one bus per process; too large for the stack */
    uint64_t delivered = 0;

    while (b->count > 0) {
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
