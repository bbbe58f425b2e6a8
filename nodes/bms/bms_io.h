/*
 * bms_io.h - the BMS's frames: received frames -> bms_in_t, bms_out_t -> frames.
 *
 * Receive: the DBC's receiver list for BMS through the one dispatch
 * (common/node_rx.h). A signal outside its DBC range makes that pack's
 * voltage NaN (counted), so the logic takes its lost-sensing reaction. Each
 * pack has its own freshness: the E2E status covers PLANT_PackSense, and a
 * pack whose multiplexed half has not come for BMS_IO_PACK_TIMEOUT_CYCLES
 * frame cycles is RX_TIMEOUT even while the other pack's half keeps arriving.
 *
 * Transmit: the DBC's transmit list for BMS at its cycle times
 * (common/node_sched.h), BMS_PackStatus with the packs and BMS_Energy with
 * regen and solar alternating. Values are clamped into their DBC ranges
 * (msg_tx_phys()); NaN is sent as the range's low end.
 *
 * Pure: no sockets or clocks, so the daemon and the in-process simulator
 * share it.
 */
#ifndef ECBS_BMS_IO_H
#define ECBS_BMS_IO_H

#include <stddef.h>
#include <stdint.h>

#include <linux/can.h>

#include "bms.h"
#include "msg_io.h"
#include "node_rx.h"
#include "node_sched.h"

/* A pack's half of PLANT_PackSense missing for this many of its frame cycles -> that pack RX_TIMEOUT. */
#define BMS_IO_PACK_TIMEOUT_CYCLES 8

/* What bms_io_rx() found (>= 0); negative -errno when the frame was refused. */
enum {
    BMS_IO_RX_OTHER = 0, /* not a frame the BMS reads, or nothing to do */
    BMS_IO_RX_SENSE = 1, /* a good PLANT_PackSense or PLANT_Solar */
};

typedef struct {
    node_rx_t rx;    /* the DBC's receiver list for BMS: frames, foreign, rejected, out_of_range */
    node_sched_t tx; /* the DBC's transmit list for BMS, indexed by ECBS_BMS_TX_<MSG> */
    bms_in_t in;     /* the latest inputs, statuses refreshed by bms_io_poll() */
    bms_out_t out;   /* the latest outputs, as bms_io_set_out() stored them */
    uint64_t pack_seen_us[BMS_PACKS];
    bool pack_seen[BMS_PACKS]; /* a good half arrived since the last loss */
    int status_next;           /* BMS_PackStatus multiplexor of the next send */
    int energy_next;           /* BMS_Energy multiplexor of the next send */
    uint32_t pack_timeouts;    /* a pack's half went stale (per pack, counted once per loss) */
} bms_io_t;

/*
 * bms_io_init() - receivers, senders and the schedule from @now_us; inputs start RX_TIMEOUT and the
 * stored outputs as "all open, limits zero, INIT". Return 0, or -errno (DBC mismatch).
 */
int bms_io_init(bms_io_t *io, uint64_t now_us);

/*
 * bms_io_rx() - one received frame at @now_us.
 * Return: BMS_IO_RX_OTHER or _SENSE; -EBADMSG or -EINVAL when msg_io refused it (counted; the
 * source's status shows it).
 */
int bms_io_rx(bms_io_t *io, const struct can_frame *f, uint64_t now_us);

/* bms_io_poll() - refresh every source's receive status (timeouts) into io->in; once per step. */
void bms_io_poll(bms_io_t *io, uint64_t now_us);

/* bms_io_set_out() - keep @out for the next sends (the heartbeat's fields too). */
void bms_io_set_out(bms_io_t *io, const bms_out_t *out);

/* bms_io_tx() - the frames due at @now_us into @frames[0..max-1]. Return: how many. */
int bms_io_tx(bms_io_t *io, uint64_t now_us, struct can_frame *frames, size_t max);

#endif /* ECBS_BMS_IO_H */
