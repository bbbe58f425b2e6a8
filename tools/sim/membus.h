/*
 * membus.h - an in-memory CAN bus for the in-process simulator.
 *
 * It keeps the one property of a vcan interface that lockstep relies on:
 * there is a single global order of frames, every port sees the frames of
 * the other ports in that order (never its own, as a raw socket without
 * CAN_RAW_RECV_OWN_MSGS), filtered by the port's CAN_RAW_FILTER-style list.
 * A frame sent while frames are being delivered goes to the end of the queue,
 * as a frame written to vcan from a receive handler would.
 */
#ifndef ECBS_SIM_MEMBUS_H
#define ECBS_SIM_MEMBUS_H

#include <stddef.h>
#include <stdint.h>

#include <linux/can.h>

#include "fault_plan.h"

#define MEMBUS_MAX_PORTS 8    /* a bit each in membus_t.std_ports */
#define MEMBUS_QUEUE     1024 /* frames in flight; far above one tick's traffic */

typedef struct {
    const char *name;
    const struct can_filter *filters; /* NULL: every frame */
    size_t n_filters;
    void (*deliver)(void *ctx, const struct can_frame *f);
    void *ctx;
    uint64_t received;
} membus_port_t;

typedef struct {
    membus_port_t ports[MEMBUS_MAX_PORTS];
    int nports;
    /* Per standard identifier (a can_id below 2048: 11 bits, no flag), bit p set if port p's filters take
     * it: filled when a port is added, so a frame finds its receivers without walking the filter lists. */
    uint8_t std_ports[CAN_SFF_MASK + 1];
    struct {
        struct can_frame f;
        int sender;
    } q[MEMBUS_QUEUE];
    size_t head, count;
    uint64_t sent, dropped;
    fault_bus_t *faults; /* NULL: every frame delivered as sent */
} membus_t;

void membus_init(membus_t *b);

/* membus_add_port() - Return: the port's index, or -ENOSPC. Its filters are read here (and kept for
 * identifiers with a flag), so they must not change afterwards. */
int membus_add_port(membus_t *b, const membus_port_t *port);

/* membus_send() - queue a frame from port @sender. Return: 0, or -ENOBUFS (counted in dropped). */
int membus_send(membus_t *b, int sender, const struct can_frame *f);

/* membus_filter_match() - the CAN_RAW_FILTER rule: any (id & mask) == (can_id & mask); no filters: match. */
int membus_filter_match(const struct can_filter *filters, size_t n, canid_t id);

/*
 * membus_set_faults() - carry out @fb's plan on every frame from now on: each
 * port becomes the receiver of its name (port index = receiver bit), so
 * call it after the last membus_add_port(). @fb must outlive the bus.
 * Return: 0, or -ENOSPC (more ports than the fault bus has receivers).
 */
int membus_set_faults(membus_t *b, fault_bus_t *fb);

/* membus_run() - deliver queued frames, in order, until the queue is empty. Return: frames delivered. */
uint64_t membus_run(membus_t *b);

#endif /* ECBS_SIM_MEMBUS_H */
