/*
 * ebc_node.c - the brake controller as a node_daemon_t client.
 *
 * The shell is common/node_daemon (options, configuration, socket, loop,
 * lockstep); ecbs-ebc (main.c) and ecbs-sim both run this descriptor. This
 * file wires the EBC into it: the receive filters (the DBC's list), the two
 * parameter tables ([vehicle] and [ebc]), and the callbacks - every frame
 * into the I/O layer, one logic step per tick. In lockstep a tick is a
 * PLANT_Sync; in real time PLANT_RiderInput is the node's event frame
 * (desc.event_ids): its arrival steps the node in the same wake-up, so a
 * lever change goes out at once, and the 10 ms timer only steps the node
 * when that frame is late (docs/EBC.md, "Event-triggered command";
 * docs/REALTIME.md).
 */
#include <errno.h>
#include <stdio.h>
#include <string.h>

#include "ecbs_msgs.h"
#include "log.h"
#include "nodes/ebc/ebc.h"
#include "nodes/ebc/ebc_io.h"
#include "nodes/ebc/ebc_node.h"
#include "node_daemon.h"
#include "node_filters.h"
#include "vehicle.h"

#define MAX_TX_FRAMES    4
#define EBC_EARLY_TOL_us 5000u /* half the 10 ms cycle */

typedef struct {
    ebc_cfg_t cfg, cfg_scratch;
    ebc_cfg_t cfg_good; /* the configuration in effect before a reload */
    ebc_t logic;
    ebc_io_t io;
    node_daemon_t *d;
    uint64_t last_now_us; /* never go back in time, whatever clock a frame stamp came from */
    bool grid_on_plant;   /* real time: the send grid restarted at the first lever-frame step */
} ebc_node_t;

static ebc_node_t node;

/* The DBC's receiver list for EBC (the lockstep's sync is added by the shell); ebc_node_desc() fills it. */
static struct can_filter filters[ECBS_EBC_RX_COUNT];

/* [vehicle] and [ebc]; the counts are link-time constants, so ebc_node_desc() fills the table. */
static node_params_t params[2];

static uint64_t monotonic(ebc_node_t *n, uint64_t t_us)
{
    if (t_us < n->last_now_us)
        t_us = n->last_now_us;
    n->last_now_us = t_us;
    return t_us;
}

static void step_and_send(ebc_node_t *n, uint64_t now_us, node_tx_t *tx)
{
    ebc_out_t out;
    struct can_frame frames[MAX_TX_FRAMES];

    ebc_io_poll(&n->io, now_us);
    ebc_step(&n->logic, &n->io.in, now_us, &out);
    ebc_io_set_out(&n->io, &out);
    /*
     * Real time: the node steps on the lever frame, at the plant's phase,
     * which jitters either way around this node's send grid; half a period
     * of early tolerance lets every step carry the cycle's frames (lockstep
     * steps on the grid itself and keeps the strict schedule).
     */
    if (!n->d->lockstep)
        (void)tx_sched_set_early_tol(&n->io.tx.sched, EBC_EARLY_TOL_us);
    int k = ebc_io_tx(&n->io, now_us, frames, MAX_TX_FRAMES);
    for (int i = 0; i < k; i++)
        (void)node_tx_send(tx, &frames[i]); /* counted by the shell; cyclic frames go again next tick */
    /* A lever change still waiting out EBC_BrakeCmd's minimum gap: be woken when it may go. */
    if (tx_sched_slot(&n->io.tx.sched, ECBS_EBC_TX_EBC_BRAKE_CMD)->event)
        node_daemon_rt_wake_at(n->d, tx_sched_next_us(&n->io.tx.sched, now_us));
}

static int on_start(void *ctx, node_daemon_t *d)
{
    ebc_node_t *n = ctx;
    int r;

    n->d = d;
    r = ebc_io_init(&n->io, 0);
    if (r < 0) {
        log_error("EBC frames do not match the DBC: %s", strerror(-r));
        return r;
    }
    n->cfg_good = n->cfg;
    ebc_init(&n->logic, &n->cfg);
    log_info("%s, regen share k*Wf/W with k = %.3g, decel at full lever %.3g m/s^2",
             n->cfg.single_motor_baseline ? "single-motor baseline (rear regen)" : "dual-motor (front regen)",
             n->cfg.alloc_margin_k, n->cfg.decel_max_mps2);
    return 0;
}

static void on_frame(void *ctx, const struct can_frame *f, uint64_t t_us)
{
    ebc_node_t *n = ctx;
    /* The step comes from the shell: on this frame's wake-up for a rider frame in real time. */
    (void)ebc_io_rx(&n->io, f, monotonic(n, t_us));
}

/* Real time: the node woke that late; its inputs' timeouts do not count the time (docs/REALTIME.md). */
static void on_stall(void *ctx, uint64_t from_us, uint64_t to_us)
{
    ebc_node_t *n = ctx;

    node_rx_note_stall(&n->io.rx, from_us, to_us);
}

static void on_tick(void *ctx, uint64_t now_us, node_tx_t *tx)
{
    ebc_node_t *n = ctx;

    /*
     * Real time: the first step on a lever frame starts the send grid at the
     * plant's phase (the steps before it came from the fallback timer, at
     * this node's own start-up phase); later late frames do not move it.
     */
    if (!n->d->lockstep && !n->grid_on_plant && n->d->rt.event_steps > 0) {
        (void)node_sched_start(&n->io.tx, now_us);
        n->grid_on_plant = true;
    }
    step_and_send(n, monotonic(n, now_us), tx);
}

static int on_reload(void *ctx)
{
    ebc_node_t *n = ctx;
    char err[256];

    /*
     * The shell has copied a table-valid file over cfg; the cross-key rules
     * decide whether it is usable, else the previous configuration comes back.
     */
    if (ebc_cfg_check(&n->cfg, err, sizeof(err)) < 0) {
        log_error("reload: %s; keeping the configuration in effect", err);
        n->cfg = n->cfg_good;
        return -EINVAL;
    }
    n->cfg_good = n->cfg;
    return 0;
}

static void on_stop(void *ctx, node_tx_t *tx)
{
    ebc_node_t *n = ctx;
    (void)tx;

    const tx_sched_slot_t *cmd = tx_sched_slot(&n->io.tx.sched, ECBS_EBC_TX_EBC_BRAKE_CMD);

    log_info("EBC: %u frames in, %u refused, %u out of range, %llu event steps, %u faults, %u slip cuts",
             n->io.rx.frames, n->io.rx.rejected, n->io.rx.out_of_range,
             (unsigned long long)(n->d->rt.event_steps + n->d->rt.extra_steps), n->logic.fault_total,
             n->logic.slip_events);
    /* The event path, counted where it happens: bus frame counts are blurred by late ticks. */
    log_info(
        "EBC_BrakeCmd: %u sent, %u early (event-triggered), %u events merged into a cyclic send, %u late, "
        "%u grid points skipped",
        cmd->sent, cmd->early, cmd->merged, cmd->late, cmd->skipped);
}

/* Cross-key rules (thresholds in order): cfgs[1] is the ebc_cfg_t being checked, .veh included. */
static int check_config(void *ctx, void *const *cfgs, char *err, size_t err_len)
{
    (void)ctx;
    return ebc_cfg_check(cfgs[1], err, err_len) < 0 ? -EINVAL : 0;
}

static node_desc_t desc = {
    .name = "ecbs-ebc",
    .summary = "ECBS brake controller: lever -> regen torque, Table II modes, hydraulic blending",
    .period_ms = 10,
    .filters = filters,
    .sync_id = ECBS_PLANT_SYNC_FRAME_ID,
    .ack_id = ECBS_EBC_ACK_FRAME_ID,
    .event_ids = { ECBS_PLANT_RIDER_INPUT_FRAME_ID },
    .params = params,
    .n_params = 2,
    .default_config = NULL,
    .on_start = on_start,
    .on_frame = on_frame,
    .on_tick = on_tick,
    .on_reload = on_reload,
    .on_stop = on_stop,
    .on_stall = on_stall,
    .ctx = &node,
    .check_config = check_config,
};

const node_desc_t *ebc_node_desc(void)
{
    int n = node_filters_from_rx(ecbs_ebc_rx_ids, ECBS_EBC_RX_COUNT, false, filters, ECBS_EBC_RX_COUNT);

    desc.n_filters = n < 0 ? 0 : (size_t)n; /* cannot fail: the array has a slot per entry */
    params[0] = (node_params_t){ vehicle_param_defs, vehicle_param_count, &node.cfg.veh,
                                 &node.cfg_scratch.veh, sizeof(vehicle_params_t) };
    params[1] =
        (node_params_t){ ebc_param_defs, ebc_param_count, &node.cfg, &node.cfg_scratch, sizeof(ebc_cfg_t) };
    return &desc;
}
