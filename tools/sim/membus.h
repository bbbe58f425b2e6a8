/*
 * membus.h - an in-memory CAN bus for the in-process simulator.
 *
 * It keeps the one property of a vcan interface that lockstep relies on:
 * there is a single global order of frames, every port sees the frames of
 * the other ports in that order (never its own, as a raw socket without
 * CAN_RAW_RECV_OWN_MSGS), filtered by the port's CAN_RAW_FILTER-style list.
 * A frame sent while frames are being delivered goes to the end of the queue,
 * as a frame written to vcan from a receive handler would.
 *
 * CAN FD frames (the security profile's, docs/SECURITY.md) travel the same
 * queue: a port with deliver_fd gets every frame as it is on the bus (its
 * node checks the secured ones itself); a port with only deliver gets the
 * classical frames and never an FD one, as a raw socket without
 * CAN_RAW_FD_FRAMES. The fault model (membus_set_faults) acts on the
 * classical frames only.
 */
#ifndef ECBS_SIM_MEMBUS_H
#define ECBS_SIM_MEMBUS_H

#include <stdbool.h>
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
    /* optional, instead of deliver: every frame; @fd: it is a CAN FD frame */
    void (*deliver_fd)(void *ctx, const struct canfd_frame *f, bool fd);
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
        struct can_frame f; /* a classical frame (its id also for an FD one) */
        int sender;
        bool is_fd; /* the frame is fdq[] at the same index */
    } q[MEMBUS_QUEUE];
    struct canfd_frame fdq[MEMBUS_QUEUE]; /* beside q[]: classical traffic never touches it */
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

/* membus_send_fd() - queue a CAN FD frame (len up to 64); as membus_send(). */
int membus_send_fd(membus_t *b, int sender, const struct canfd_frame *f);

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
