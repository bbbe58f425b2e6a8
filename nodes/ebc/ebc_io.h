/*
 * ebc_io.h - the EBC's frames: received frames -> ebc_in_t, ebc_out_t -> frames.
 *
 * Receive: the DBC's receiver list for EBC through the one dispatch
 * (common/node_rx.h); a signal outside its DBC range arrives as NaN, so the
 * logic takes its "invalid value" safe reaction; timeouts come from
 * ebc_io_poll(). Transmit: the DBC's transmit list for EBC at its cycle
 * times (common/node_sched.h); brake_cmd_event asks for an early
 * EBC_BrakeCmd.
 *
 * Pure: no sockets or clocks (frames and now_us come in), so the daemon and
 * the in-process simulator share it.
 */
#ifndef ECBS_EBC_IO_H
#define ECBS_EBC_IO_H

#include <stdint.h>

#include <linux/can.h>

#include "ebc.h"
#include "msg_io.h"
#include "node_rx.h"
#include "node_sched.h"

/* What ebc_io_rx() found (>= 0); negative -errno when the frame was refused. */
enum {
    EBC_IO_RX_OTHER = 0, /* not a frame the EBC reads, or one that needs no action */
    EBC_IO_RX_RIDER = 1, /* a good PLANT_RiderInput: in real time, step now (event-triggered command) */
};

typedef struct {
    node_rx_t rx;    /* the DBC's receiver list for EBC: frames, foreign, rejected, out_of_range */
    node_sched_t tx; /* the DBC's transmit list for EBC, indexed by ECBS_EBC_TX_<MSG> */
    ebc_in_t in;     /* the latest inputs, statuses refreshed by ebc_io_poll() */
    ebc_out_t out;   /* the latest outputs, as ebc_io_set_out() stored them */
} ebc_io_t;

/* ebc_io_init() - receivers, senders and the schedule from @now_us. Return 0, or -errno (DBC mismatch). */
int ebc_io_init(ebc_io_t *io, uint64_t now_us);

/*
 * ebc_io_rx() - one received frame at @now_us.
 * Return: EBC_IO_RX_OTHER or EBC_IO_RX_RIDER; -EBADMSG or
 * -EINVAL when msg_io refused it (counted; the source's status shows it).
 */
int ebc_io_rx(ebc_io_t *io, const struct can_frame *f, uint64_t now_us);

/* ebc_io_poll() - refresh every source's receive status (timeouts) into io->in; once per step. */
void ebc_io_poll(ebc_io_t *io, uint64_t now_us);

/*
 * ebc_io_set_out() - keep @out for the next sends (the heartbeat's fields too); brake_cmd_event requests an
 * EBC_BrakeCmd now, or once the DBC's GenMsgDelayTime since its last send has passed.
 */
void ebc_io_set_out(ebc_io_t *io, const ebc_out_t *out);

/*
 * ebc_io_tx() - the frames due at @now_us (cyclic and event), built from the
 * stored outputs, into @frames[0..max-1]. The first call starts the grid at
 * its @now_us (whatever clock the caller uses) and sends every frame.
 * Return: how many.
 */
int ebc_io_tx(ebc_io_t *io, uint64_t now_us, struct can_frame *frames, size_t max);

#endif /* ECBS_EBC_IO_H */
