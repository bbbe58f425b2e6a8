/*
 * plant_io.h - the plant's frames: node commands in, sensor frames out.
 *
 * Received: EBC_BrakeCmd, EBC_RearMotorLimit, GEN_PowerStageCmd and
 * BMS_PackSwitchCmd become plant_in_t (the commands the model obeys);
 * GEN_Status, GEN_BusStatus, BMS_Limits, BMS_PackStatus and the nodes'
 * heartbeats become plant_obs_t (what the recorder writes down); the nodes'
 * lockstep Acks are handed back to the caller. Sent: PLANT_RiderInput,
 * PLANT_WheelSpeed, PLANT_GenSense, PLANT_PackSense (packs alternating),
 * PLANT_Solar, PLANT_Heartbeat from one cyclic table, and PLANT_Sync on
 * request. The daemon and ecbs-sim both use this, so both put the same
 * bytes on their bus. Receiving is node_rx over the DBC's receiver list for
 * PLANT (values out of range NaN, counted); sending clamps into the DBC's
 * ranges (msg_tx_phys()).
 */
#ifndef ECBS_PLANT_IO_H
#define ECBS_PLANT_IO_H

#include <stdbool.h>
#include <stdint.h>

#include <linux/can.h>

#include "msg_io.h"
#include "node_rx.h"
#include "plant.h"
#include "recorder.h"
#include "node_sched.h"

/* Lockstep nodes, in the order of their Ack ids. */
enum { PLANT_NODE_EBC = 0, PLANT_NODE_GEN = 1, PLANT_NODE_BMS = 2, PLANT_NODES = 3 };
extern const char *const plant_node_names[PLANT_NODES];

#define PLANT_TX_MAX 8 /* frames plant_io_tx() can produce in one tick */

typedef struct {
    node_rx_t rx;    /* the DBC's receiver list for PLANT: frames, foreign, rejected, out_of_range */
    node_sched_t tx; /* the DBC's transmit list for PLANT, indexed by ECBS_PLANT_TX_<MSG> */
    msg_tx_t sync;   /* PLANT_Sync (CyclicIfActive), sent by the lockstep master */
    const plant_out_t *cur_out; /* the outputs plant_io_tx() builds from */
    int next_pack;              /* PLANT_PackSense alternates A, B */
    plant_in_t in;
    plant_obs_t obs;
    bool polled; /* plant_io_poll() has run, last at polled_us */
    uint64_t polled_us;
} plant_io_t;

/* plant_io_init() - Return: 0, or -errno if the DBC lacks a message the plant needs. */
int plant_io_init(plant_io_t *io, uint64_t now_us);

/*
 * plant_io_rx() - take one received frame.
 * Return: the node index (PLANT_NODE_*) when it is a lockstep Ack, with its
 * tick in *@ack_tick; -1 for any other frame (used, refused or ignored).
 */
int plant_io_rx(plant_io_t *io, const struct can_frame *f, uint64_t now_us, uint32_t *ack_tick);

/* plant_io_poll() - receive timeouts; updates the statuses in io->in. */
void plant_io_poll(plant_io_t *io, uint64_t now_us);

/* plant_io_tx() - the sensor frames due at @now_us from @out, in table order. Return: how many (<=
 * PLANT_TX_MAX). */
int plant_io_tx(plant_io_t *io, const plant_out_t *out, uint64_t now_us, struct can_frame *frames);

/* plant_io_sync() - the PLANT_Sync frame of @tick. Return: 0 or -EINVAL. */
int plant_io_sync(plant_io_t *io, uint32_t tick, uint32_t period_ms, struct can_frame *f);

#endif /* ECBS_PLANT_IO_H */
