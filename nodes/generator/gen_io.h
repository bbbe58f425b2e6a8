/*
 * gen_io.h - the front generator's I/O layer: CAN frames <-> gen_in_t / gen_out_t.
 *
 * Receive: the DBC's receiver list for GEN through the one dispatch
 * (common/node_rx.h: E2E check, unpack, physical values, a value outside its
 * DBC range NaN and counted). Send: the DBC's transmit list for GEN at its
 * cycle times (common/node_sched.h).
 *
 * Pure: no sockets, clocks, files, malloc or logs. The daemon (main.c) and
 * the in-process simulator both drive it with struct can_frame and now_us.
 */
#ifndef ECBS_GEN_IO_H
#define ECBS_GEN_IO_H

#include <stddef.h>
#include <stdint.h>

#include <linux/can.h>

#include "gen.h"
#include "msg_io.h"
#include "node_rx.h"
#include "node_sched.h"

typedef struct {
    node_rx_t rx;              /* EBC_BrakeCmd, PLANT_GenSense, BMS_Limits: the DBC's receiver list for GEN */
    node_sched_t tx;           /* the DBC's transmit list for GEN, indexed by ECBS_GEN_TX_<MSG> */
    gen_in_t in;               /* values of the last good frame of each source (statuses: gen_io_inputs()) */
    gen_out_t out;             /* what the frames being built carry */
    uint32_t fault_count;      /* copied from gen_t for the heartbeat */
    bool seen_cmd, seen_sense; /* heartbeat INIT until both have arrived once */
} gen_io_t;

/*
 * gen_io_init() - E2E receivers (all RX_TIMEOUT) and senders (counter 0) from
 * the DBC's attributes; the TX schedule starts at @now_us.
 * Return: 0, or -EINVAL if a generated attribute is unusable.
 */
int gen_io_init(gen_io_t *io, uint64_t now_us);

/*
 * gen_io_rx() - one received frame at @now_us.
 * Return: 0 if the frame is one this node reads (good or not: the E2E
 * counters tell), -ENOENT if not (counted in rx.foreign).
 */
int gen_io_rx(gen_io_t *io, const struct can_frame *frame, uint64_t now_us);

/* gen_io_inputs() - apply the timeouts at @now_us and write the inputs for gen_step() into @in. */
void gen_io_inputs(gen_io_t *io, uint64_t now_us, gen_in_t *in);

/*
 * gen_io_tx() - the frames due at @now_us carrying @out (and the fault count
 * of @g for the heartbeat), built, E2E-protected, written to @frames.
 * Return: the number of frames written (0..@max).
 */
int gen_io_tx(gen_io_t *io, const gen_t *g, const gen_out_t *out, uint64_t now_us, struct can_frame *frames,
              size_t max);

/*
 * gen_io_build() - one frame of entry @index (ECBS_GEN_TX_*) carrying @out, now,
 * outside the schedule (e.g. a last "power stage off" on exit). E2E frames
 * take the next counter. Return: 0, or -EINVAL (bad index, build failure).
 */
int gen_io_build(gen_io_t *io, int index, const gen_out_t *out, struct can_frame *frame);

/* gen_io_status_faults(), gen_io_heartbeat_fault_code() - gen_status_faults() and gen_heartbeat_fault_code()
 * of the fault causes @faults with the sources' receive statuses now. */
uint8_t gen_io_status_faults(const gen_io_t *io, uint8_t faults);
ecbs_gen_heartbeat_fault_code_t gen_io_heartbeat_fault_code(const gen_io_t *io, uint8_t faults);

#endif /* ECBS_GEN_IO_H */
