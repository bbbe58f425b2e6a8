/*
 * node_sched.h - a node's cyclic transmit side, from its transmit list in the DBC.
 *
 * dbc2c writes, per BU_ node, the messages it sends (ecbs_<node>_tx_ids[],
 * with GenMsgCycleTime and GenMsgDelayTime), an index for each
 * (ECBS_<NODE>_TX_<MSG>) and a union of their physical structs
 * (ecbs_<node>_tx_phys_t). This module turns that list into the node's
 * common/tx_sched table, one msg_io sender per message, and starts the grid
 * the same way in every node: at the first node_sched_frames() call (whatever
 * clock the caller uses), or again at node_sched_start(). Each message's
 * GenMsgDelayTime is the least gap between an event send of it and the send
 * before (tx_sched_set_min_gap()): the DBC is the one source of that gap.
 *
 * What a node writes is one fill function: the physical values of the
 * message due, from its outputs; packing, clamping into the DBC's ranges and
 * E2E are msg_tx_phys()'s. The node's heartbeat needs no fill: named with
 * node_sched_heartbeat(), it is built from node_sched_t.hb, which the node
 * sets from its step's outputs, and node_rx_errors() of its receive side
 * (the fields' one meaning: common/node_heartbeat.h).
 *
 * Messages sent only while their sender is active (GenMsgSendType
 * CyclicIfActive: PLANT_Sync, the lockstep Acks) keep their index but are
 * never due here: the node shell sends them.
 *
 * A node_sched_t points into itself: set it up where it stays.
 */
#ifndef ECBS_NODE_SCHED_H
#define ECBS_NODE_SCHED_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include <linux/can.h>

#include "ecbs_msgs.h"
#include "msg_io.h"
#include "node_rx.h"
#include "tx_sched.h"

#define NODE_SCHED_MAX 8 /* messages one node may send */

/*
 * Fill @phys, the member of the node's ecbs_<node>_tx_phys_t for transmit
 * entry @index, from the node's outputs in @ctx.
 * Return: 0, or -errno to skip this send (counted in build_errors).
 */
typedef int (*node_fill_fn)(void *ctx, size_t index, void *phys);

/* The heartbeat's State, FaultCode and FaultCount, as the node's last step set them. */
typedef struct {
    int state;
    int fault_code;
    uint32_t fault_count;
} node_hb_t;

typedef struct {
    const ecbs_tx_id_t *ids;
    size_t n;
    node_fill_fn fill;
    msg_tx_t tx[NODE_SCHED_MAX]; /* tx[i] sends ids[i] (unused for if_active entries) */
    tx_sched_entry_t table[NODE_SCHED_MAX];
    tx_sched_slot_t slots[NODE_SCHED_MAX];
    tx_sched_t sched;
    uint64_t late_tol_us;
    bool started;           /* the grid has started (first node_sched_frames() or node_sched_start()) */
    uint32_t build_errors;  /* frames that could not be built */
    size_t hb_index;        /* the heartbeat's entry (node_sched_heartbeat()), n when none */
    const node_rx_t *hb_rx; /* its node_rx_errors() is the heartbeat's RxErrorCount */
    node_hb_t hb;
} node_sched_t;

/*
 * node_sched_init() - senders and schedule entries for @ids[0..@n-1], each
 * filled by @fill; @late_tol_us is the lateness that still counts as on time.
 * The grid is not started yet. Return: 0; -E2BIG for more than
 * NODE_SCHED_MAX; -ENOENT / -EINVAL from msg_io.
 */
int node_sched_init(node_sched_t *t, const ecbs_tx_id_t *ids, size_t n, node_fill_fn fill,
                    uint64_t late_tol_us);

/*
 * node_sched_heartbeat() - entry @index is the node's heartbeat: built from
 * t->hb and node_rx_errors(@rx), not by the fill function.
 * Return: 0, or -EINVAL when its message lacks a heartbeat signal.
 */
int node_sched_heartbeat(node_sched_t *t, size_t index, const node_rx_t *rx);

/* node_sched_start() - (re)start the grid at @now_us: every cyclic entry is due then. Return: 0 or -EINVAL.
 */
int node_sched_start(node_sched_t *t, uint64_t now_us);

/*
 * node_sched_frames() - the frames due at @now_us, built with @ctx, into
 * @frames[0..@max-1], in table order; the first call starts the grid.
 * Return: how many.
 */
int node_sched_frames(node_sched_t *t, uint64_t now_us, void *ctx, struct can_frame *frames, size_t max);

/* node_sched_build() - one frame of entry @index now, outside the schedule. Return: 0 or -EINVAL. */
int node_sched_build(node_sched_t *t, size_t index, void *ctx, struct can_frame *f);

#endif /* ECBS_NODE_SCHED_H */
