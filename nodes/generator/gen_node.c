/*
 * gen_node.c - the front-generator node as a node_daemon_t client: its
 * configuration tables, receive filters and callbacks around gen.c and
 * gen_io.c. ecbs-gen (main.c) hands it to node_daemon_main(); ecbs-sim runs
 * the very same descriptor over its in-memory bus. Only this file and
 * main.c log.
 */
#include <errno.h>
#include <stdio.h>
#include <string.h>

#include <linux/can.h>

#include "ecbs_msgs.h"
#include "gen.h"
#include "gen_io.h"
#include "gen_node.h"
#include "log.h"
#include "node_daemon.h"
#include "node_filters.h"
#include "vehicle.h"

#define GEN_PERIOD_ms 10u

typedef struct {
    gen_cfg_t cfg;
    gen_cfg_t scratch; /* SIGHUP reloads into this first (node_daemon) */
    gen_t g;
    gen_io_t io;
    gen_out_t out;
    ecbs_gen_status_state_t last_state;
    uint8_t last_faults;
} gen_node_t;

static gen_node_t node;

/* The DBC's receiver list for GEN (the lockstep's sync and the Acks it steps after come from the shell). */
static struct can_filter filters[ECBS_GEN_RX_COUNT];

static const char *state_name(ecbs_gen_status_state_t s)
{
    switch (s) {
    case ECBS_GEN_STATUS_STATE_IDLE:
        return "IDLE";
    case ECBS_GEN_STATUS_STATE_STANDBY:
        return "STANDBY";
    case ECBS_GEN_STATUS_STATE_REGENERATING:
        return "REGENERATING";
    case ECBS_GEN_STATUS_STATE_FAULT:
        return "FAULT";
    }
    return "?";
}

/* Cross-row rules: cfgs[1] is the gen_cfg_t being checked (live at start, scratch on reload), .veh included.
 */
static int check_config(void *ctx, void *const *cfgs, char *err, size_t err_len)
{
    (void)ctx;
    return gen_cfg_check(cfgs[1], err, err_len);
}

/* A SIGHUP reload that passed every check: the running logic takes the new limits, its state is kept. */
static int on_reload(void *ctx)
{
    gen_node_t *n = ctx;

    n->g.cfg = n->cfg;
    log_info("configuration reloaded: phase limit %.1f A, power limit %.0f W", n->cfg.phase_current_max_A,
             n->cfg.power_max_W);
    return 0;
}

static int on_start(void *ctx, node_daemon_t *d)
{
    gen_node_t *n = ctx;
    (void)d;

    gen_init(&n->g, &n->cfg);
    /* The schedule is restarted at the first tick, whose clock is not known here. */
    int rc = gen_io_init(&n->io, 0);
    if (rc != 0) {
        log_error("generator I/O set-up failed: %s", strerror(-rc));
        return rc;
    }
    n->last_state = n->g.state;
    log_info("phase limit %.1f A, power limit %.0f W, loss ramp %.0f ms, Kt %.3f N*m/A",
             n->cfg.phase_current_max_A, n->cfg.power_max_W, n->cfg.cmd_loss_ramp_ms, n->cfg.veh.kt_Nm_per_A);
    return 0;
}

static void on_frame(void *ctx, const struct can_frame *f, uint64_t t_us)
{
    gen_node_t *n = ctx;
    (void)gen_io_rx(&n->io, f, t_us);
}

/* Real time: the node woke that late; its inputs' timeouts do not count the time (docs/REALTIME.md). */
static void on_stall(void *ctx, uint64_t from_us, uint64_t to_us)
{
    gen_node_t *n = ctx;

    node_rx_note_stall(&n->io.rx, from_us, to_us);
}

static void on_tick(void *ctx, uint64_t now_us, node_tx_t *tx)
{
    gen_node_t *n = ctx;
    gen_in_t in;
    struct can_frame frames[ECBS_GEN_TX_COUNT];

    gen_io_inputs(&n->io, now_us, &in);
    gen_step(&n->g, &in, now_us, &n->out);
    int k = gen_io_tx(&n->io, &n->g, &n->out, now_us, frames, ECBS_GEN_TX_COUNT);
    for (int i = 0; i < k; i++)
        (void)node_tx_send(tx, &frames[i]);

    if (n->out.state != n->last_state || n->out.faults != n->last_faults) {
        enum log_level lvl = n->out.state == ECBS_GEN_STATUS_STATE_FAULT ? LOG_LEVEL_WARN : LOG_LEVEL_INFO;
        log_msg(lvl, "state %s -> %s, faults 0x%02x (setpoint %.1f A, available %.1f N*m)",
                state_name(n->last_state), state_name(n->out.state), n->out.faults,
                n->out.phase_current_setpoint_A, n->out.torque_available_Nm);
        n->last_state = n->out.state;
        n->last_faults = n->out.faults;
    }
}

/* On the way out, tell the power stage to stop: zero current, disabled. */
static void on_stop(void *ctx, node_tx_t *tx)
{
    gen_node_t *n = ctx;
    struct can_frame f;
    gen_out_t off = n->out;

    off.phase_current_setpoint_A = 0.0;
    off.enable = false;
    if (gen_io_build(&n->io, ECBS_GEN_TX_GEN_POWER_STAGE_CMD, &off, &f) == 0)
        (void)node_tx_send(tx, &f);
    log_info("stopping: %.3f Wh delivered, %u fault events, %u rx errors", n->out.energy_Wh,
             (unsigned)n->g.fault_count, (unsigned)node_rx_errors(&n->io.rx));
    /* Every E2E-protected source of the node's receive list (the lockstep's are the shell's). */
    for (size_t i = 0; i < n->io.rx.n; i++) {
        if (n->io.rx.ids[i].if_active || !n->io.rx.rx[i].info->e2e)
            continue;
        const e2e_counters_t *c = e2e_rx_counters(&n->io.rx.rx[i].e2e);
        log_info(
            "%s: ok %u, ok_lost %u, initial %u, repeated %u, wrong_sequence %u, wrong_crc %u, wrong_dlc %u, "
            "timeouts %u",
            n->io.rx.rx[i].info->name, (unsigned)c->ok, (unsigned)c->ok_lost, (unsigned)c->initial,
            (unsigned)c->repeated, (unsigned)c->wrong_sequence, (unsigned)c->wrong_crc,
            (unsigned)c->wrong_dlc, (unsigned)c->timeouts);
    }
}

const node_desc_t *gen_node_desc(void)
{
    static node_params_t p[2];

    /* [vehicle] fills .veh, [generator] the rest of the same struct */
    p[0] = (node_params_t){ vehicle_param_defs, vehicle_param_count, &node.cfg.veh, &node.scratch.veh,
                            sizeof(vehicle_params_t) };
    p[1] = (node_params_t){ gen_param_defs, gen_param_count, &node.cfg, &node.scratch, sizeof(gen_cfg_t) };

    int n = node_filters_from_rx(ecbs_gen_rx_ids, ECBS_GEN_RX_COUNT, false, filters, ECBS_GEN_RX_COUNT);

    static node_desc_t desc;

    desc = (node_desc_t){
        .name = "ecbs-gen",
        .summary = "ECBS front-generator node: torque request -> phase-current setpoint, limits, status",
        .period_ms = GEN_PERIOD_ms,
        .filters = filters,
        .n_filters = n < 0 ? 0 : (size_t)n, /* cannot fail: the array has a slot per entry */
        .sync_id = ECBS_PLANT_SYNC_FRAME_ID,
        .ack_id = ECBS_GEN_ACK_FRAME_ID,
        /* In lockstep the generator answers the EBC's command of the same tick, as it would within a
           millisecond on the bus (stepping on the sync alone adds a tick of latency), and waits for the
           BMS too, so it always reads that tick's limits. The BMS steps after the EBC, so BMS_Ack, listed
           last, is the one that wakes it (node_daemon.h). */
        .step_after = { ECBS_EBC_ACK_FRAME_ID, ECBS_BMS_ACK_FRAME_ID },
        .params = p,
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

    return &desc;
}
