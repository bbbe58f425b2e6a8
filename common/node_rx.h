/*
 * node_rx.h - a node's receive side, from its receiver list in the DBC.
 *
 * dbc2c writes, per BU_ node, the list of messages the node receives
 * (ecbs_<node>_rx_ids[]), an index for each (ECBS_<NODE>_RX_<MSG>) and a
 * union of their physical structs (ecbs_<node>_rx_phys_t). This module is the
 * one dispatch every node uses over that list: the frame's id is looked up,
 * common/msg_io checks and unpacks it (length, E2E CRC and counter), and the
 * generated _to_phys() turns the raw values into physical ones with the one
 * out-of-range policy: a value outside the DBC's [min|max] becomes NaN (an
 * integer -1) and the frame is counted in out_of_range. What a node still
 * writes by hand is only the mapping of those structs onto its logic's
 * inputs.
 *
 * Messages sent only while their sender is active (GenMsgSendType
 * CyclicIfActive: PLANT_Sync, the Acks) belong to the node shell
 * (common/node_daemon.h); here they count as not this node's.
 *
 * The heartbeat's RxErrorCount means the same in every node:
 * node_rx_errors() = frames refused + frames with a value out of range +
 * timeouts of the protected sources + frames the bus layer lost before the
 * node could see them (node_rx_note_bus_lost()), saturating at 65535.
 *
 * Pure: frames and time come in as arguments; the one exception is the
 * bus-lost count, which the daemon shell notes for its process.
 */
#ifndef ECBS_NODE_RX_H
#define ECBS_NODE_RX_H

#include <stddef.h>
#include <stdint.h>

#include <linux/can.h>

#include "ecbs_msgs.h"
#include "msg_io.h"

#define NODE_RX_MAX 16 /* messages one node may receive */

typedef struct {
    const ecbs_rx_id_t *ids;
    size_t n;
    msg_rx_t rx[NODE_RX_MAX]; /* rx[i] for ids[i]; unused for if_active entries */
    uint32_t frames;          /* frames offered */
    uint32_t foreign;         /* ids this node does not read (the kernel filters normally drop them) */
    uint32_t rejected;        /* refused: length, CRC, counter, unpack */
    uint32_t out_of_range;    /* accepted, with a value outside its DBC range (made NaN / -1) */
    /* Per standard identifier, 1 + the index of the entry that reads it, 0 for none: a frame finds its
     * entry in one look-up (extended identifiers walk the list) */
    uint8_t std_index[CAN_SFF_MASK + 1];
} node_rx_t;

/*
 * node_rx_init() - a receiver per entry of @ids[0..@n-1] (the node's generated list).
 * Return: 0; -E2BIG for more than NODE_RX_MAX; -ENOENT / -EINVAL from msg_rx_init().
 */
int node_rx_init(node_rx_t *r, const ecbs_rx_id_t *ids, size_t n);

/*
 * node_rx_frame() - one received frame at @now_us. On success @phys (the
 * node's ecbs_<node>_rx_phys_t) holds the message's physical values.
 * Return: the message's index in the list (>= 0); -ENOENT for a frame this
 * node does not read (extended, RTR, error, another id, a CyclicIfActive
 * message: counted in foreign); -EBADMSG / -EINVAL when msg_io refused it
 * (counted in rejected; the source's status shows it).
 */
int node_rx_frame(node_rx_t *r, const struct can_frame *f, uint64_t now_us, void *phys);

/* node_rx_poll() - the receive status of entry @index at @now_us (timeouts applied). */
rx_status_t node_rx_poll(node_rx_t *r, size_t index, uint64_t now_us);

/*
 * node_rx_note_stall() - the node was not running from @from_us to @to_us
 * (its wake-up came that late): for every entry, that time is not silence of
 * its input (common/rx_stall.h). The daemon shell calls it through the
 * node's on_stall hook, after the wake-up's frames were read, before the step.
 */
void node_rx_note_stall(node_rx_t *r, uint64_t from_us, uint64_t to_us);

/* node_rx_status() - the present receive status of entry @index. */
rx_status_t node_rx_status(const node_rx_t *r, size_t index);

/* node_rx_errors() - the heartbeat's RxErrorCount (see the top of this file). */
uint16_t node_rx_errors(const node_rx_t *r);

/*
 * node_rx_note_bus_lost() - the total of frames this process's CAN sockets
 * lost so far (receive-queue overflows, SO_RXQ_OVFL, and controller
 * overflow error frames), counted into every node_rx_errors() from then on.
 * The node daemon shell sets it (common/bus_supervise.c counts); a program
 * without a socket (ecbs-sim, unit tests) leaves it 0.
 */
void node_rx_note_bus_lost(uint64_t total);

#endif /* ECBS_NODE_RX_H */
