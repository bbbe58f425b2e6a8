/*
 * bms_node.c - the BMS's node descriptor for common/node_daemon.h: the shell
 * around bms.c, bms_io.c and bms_state.c (options, configuration, lockstep
 * callbacks). ecbs-bms (main.c) and the in-process simulator (ecbs-sim) both
 * run it. This shell, not the logic, logs and touches the state file.
 *
 * SOC survives restarts through the state file (--state-file, default
 * $STATE_DIRECTORY/bms.state under systemd): read at start (missing, corrupt
 * or wrong version -> a warning naming the file and the reason, then OCV
 * initialisation), written atomically whenever the logic asks
 * (persist_interval_ms) and on SIGTERM/SIGINT.
 */
#include <errno.h>
#include <getopt.h>
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <linux/can.h>

#include "bms.h"
#include "bms_io.h"
#include "bms_node.h"
#include "bms_state.h"
#include "ecbs_msgs.h"
#include "log.h"
#include "node_daemon.h"
#include "node_filters.h"
#include "vehicle.h"

#define BMS_PERIOD_ms  10u
#define OPT_STATE_FILE 0x2001 /* node_daemon uses 0x1001.. for its own long options */

typedef struct {
    bms_cfg_t cfg;
    bms_t s;
    bms_io_t io;
    bms_out_t out;
    char state_path[PATH_MAX];
    bool state_write_failing; /* log a failing write once, and its recovery */
    /* what was last logged, to log changes only */
    unsigned last_faults[BMS_PACKS];
    ecbs_bms_heartbeat_state_t last_hb;
    int last_dsg, last_chg;
    bool last_fallback;
} bms_node_t;

static bms_node_t node;

/* The DBC's receiver list for BMS (the lockstep's sync and EBC_Ack are added by the shell). */
static struct can_filter filters[ECBS_BMS_RX_COUNT];

static const struct option ext_options[] = {
    { "state-file", required_argument, NULL, OPT_STATE_FILE },
    { NULL, 0, NULL, 0 },
};

static int on_option(void *ctx, int opt, const char *arg, char *err, size_t err_len)
{
    bms_node_t *n = ctx;

    if (opt != OPT_STATE_FILE)
        return -EINVAL;
    if (arg[0] == '\0') {
        snprintf(err, err_len, "--state-file: empty file name");
        return -EINVAL;
    }
    if (strlen(arg) + sizeof(BMS_STATE_PREV_SUFFIX) > sizeof(n->state_path)) {
        snprintf(err, err_len, "--state-file '%s': want a file name shorter than %zu bytes", arg,
                 sizeof(n->state_path) - sizeof(BMS_STATE_PREV_SUFFIX));
        return -EINVAL;
    }
    snprintf(n->state_path, sizeof(n->state_path), "%s", arg);
    return 0;
}

static char pack_letter(int p)
{
    return p == 0 ? 'A' : (p == 1 ? 'B' : '-');
}

static void fault_names(unsigned f, char *buf, size_t len)
{
    static const char *const names[BMS_FAULT_KINDS] = { "OV", "UV", "OC_CHG", "OC_DSG",
                                                        "OT", "UT", "SENSE",  "SWITCH" };
    size_t pos = 0;

    buf[0] = '\0';
    for (int k = 0; k < BMS_FAULT_KINDS && pos < len; k++)
        if (f & (1u << k))
            pos += (size_t)snprintf(buf + pos, len - pos, "%s%s", pos ? "," : "", names[k]);
    if (pos == 0)
        snprintf(buf, len, "none");
}

static void persist(bms_node_t *n, const char *why)
{
    bms_snapshot_t snap;
    char err[PATH_MAX + 128];

    if (n->state_path[0] == '\0' || !bms_snapshot(&n->s, &snap))
        return;
    if (bms_state_write(n->state_path, &snap, err, sizeof(err)) != 0) {
        if (!n->state_write_failing)
            log_warn("state file not written (%s): %s", why, err);
        n->state_write_failing = true;
        return;
    }
    if (n->state_write_failing)
        log_info("state file %s written again", n->state_path);
    n->state_write_failing = false;
    log_debug("state %s: seq %llu, SOC A %.3f %%, B %.3f %%", why, (unsigned long long)snap.seq,
              snap.soc[0] * 100.0, snap.soc[1] * 100.0);
}

/* Where SOC comes from without a valid state. */
static const char *init_source(const bms_node_t *n)
{
    static char buf[64];

    if (n->cfg.soc_init_pct < 0)
        return "the packs' rest voltage (OCV)";
    snprintf(buf, sizeof(buf), "[bms] soc_init_pct = %g %%", n->cfg.soc_init_pct);
    return buf;
}

/* The persisted state, or a clear reason why not; the logic then initialises from OCV (or soc_init_pct). */
static void restore(bms_node_t *n)
{
    bms_snapshot_t snap;
    char err[PATH_MAX + 256];

    if (n->state_path[0] == '\0') {
        log_warn("no --state-file: SOC is taken from %s at every start and not kept", init_source(n));
        return;
    }
    bool from_prev;
    const int rc = bms_state_load(n->state_path, &snap, &from_prev, err, sizeof(err));

    if (rc == 0 && from_prev)
        log_warn("state file unusable: %s", err);
    if (rc == -ENOENT) {
        log_warn("%s; SOC from %s", err, init_source(n));
        return;
    }
    if (rc != 0) {
        log_warn("state file unusable: %s; SOC from %s", err, init_source(n));
        return;
    }
    if (bms_restore(&n->s, &snap) != 0) {
        log_warn("state file %s: values out of range (SOC A %g, B %g, discharge pack %d); SOC from %s",
                 n->state_path, snap.soc[0], snap.soc[1], snap.discharge_pack, init_source(n));
        return;
    }
    log_info("state restored from %s: seq %llu, SOC A %.2f %%, B %.2f %%, pack %c discharging, %u swaps",
             n->state_path, (unsigned long long)snap.seq, snap.soc[0] * 100.0, snap.soc[1] * 100.0,
             pack_letter(snap.discharge_pack), snap.swaps);
}

static int on_start(void *ctx, node_daemon_t *d)
{
    bms_node_t *n = ctx;
    char err[256];
    (void)d;

    if (bms_cfg_check(&n->cfg, err, sizeof(err)) != 0) {
        log_error("%s", err);
        return -EINVAL;
    }
    bms_init(&n->s, &n->cfg);
    const int rc = bms_io_init(&n->io, 0); /* the schedule restarts at the first tick */

    if (rc != 0) {
        log_error("BMS I/O set-up failed: %s", strerror(-rc));
        return rc;
    }
    restore(n);
    n->last_hb = ECBS_BMS_HEARTBEAT_STATE_INIT;
    n->last_dsg = n->last_chg = BMS_NONE;
    log_info("packs %.1f Ah / %.1f Ah, swap band %.1f %%, dwell %.0f s, persist every %.0f ms",
             bms_capacity_Ah(&n->cfg, 0), bms_capacity_Ah(&n->cfg, 1), n->cfg.swap_band_pct,
             n->cfg.swap_dwell_s, n->cfg.persist_interval_ms);
    return 0;
}

static void on_frame(void *ctx, const struct can_frame *f, uint64_t t_us)
{
    bms_node_t *n = ctx;

    (void)bms_io_rx(&n->io, f, t_us);
}

/* Real time: the node woke that late; its inputs' timeouts do not count the time (docs/REALTIME.md). */
static void on_stall(void *ctx, uint64_t from_us, uint64_t to_us)
{
    bms_node_t *n = ctx;

    node_rx_note_stall(&n->io.rx, from_us, to_us);
}

static void report(bms_node_t *n)
{
    const bms_out_t *o = &n->out;
    char names[64];

    for (int p = 0; p < BMS_PACKS; p++)
        if (o->pack[p].faults != n->last_faults[p]) {
            fault_names(o->pack[p].faults, names, sizeof(names));
            if (o->pack[p].faults & BMS_F_SENSE) /* the values would be stale */
                log_warn("pack %c faults: %s (no valid PLANT_PackSense)", pack_letter(p), names);
            else
                log_msg(o->pack[p].faults ? LOG_LEVEL_WARN : LOG_LEVEL_INFO,
                        "pack %c faults: %s (%.2f V, %.2f A, %.1f degC)", pack_letter(p), names,
                        o->pack[p].voltage_V, o->pack[p].current_A, o->pack[p].temperature_C);
            n->last_faults[p] = o->pack[p].faults;
        }
    if (o->swap_event)
        log_info("swap %u: pack %c discharging (SOC %.2f %%), pack %c charging (SOC %.2f %%)", o->swaps,
                 pack_letter(o->discharge_pack),
                 o->discharge_pack >= 0 ? o->pack[o->discharge_pack].soc_pct : 0.0,
                 pack_letter(o->charge_pack), o->charge_pack >= 0 ? o->pack[o->charge_pack].soc_pct : 0.0);
    if (o->discharge_pack != n->last_dsg || o->charge_pack != n->last_chg ||
        o->fallback != n->last_fallback) {
        log_debug("discharge pack %c, charge pack %c%s", pack_letter(o->discharge_pack),
                  pack_letter(o->charge_pack), o->fallback ? " (fallback)" : "");
        n->last_dsg = o->discharge_pack;
        n->last_chg = o->charge_pack;
        n->last_fallback = o->fallback;
    }
    if (o->hb_state != n->last_hb) {
        static const char *const hb[] = { "INIT", "RUNNING", "DEGRADED", "FAULT" };

        log_msg(o->hb_state >= ECBS_BMS_HEARTBEAT_STATE_DEGRADED ? LOG_LEVEL_WARN : LOG_LEVEL_INFO,
                "state %s -> %s", hb[n->last_hb], hb[o->hb_state]);
        n->last_hb = o->hb_state;
    }
}

static void on_tick(void *ctx, uint64_t now_us, node_tx_t *tx)
{
    bms_node_t *n = ctx;
    struct can_frame frames[ECBS_BMS_TX_COUNT];

    bms_io_poll(&n->io, now_us);
    bms_step(&n->s, &n->io.in, now_us, &n->out);
    bms_io_set_out(&n->io, &n->out);
    const int k = bms_io_tx(&n->io, now_us, frames, ECBS_BMS_TX_COUNT);

    for (int i = 0; i < k; i++)
        (void)node_tx_send(tx, &frames[i]);
    report(n);
    if (n->out.persist_now)
        persist(n, "periodic");
}

/* On the way out: keep the count, and leave the packs the way the plant's watchdog would (it opens them). */
static void on_stop(void *ctx, node_tx_t *tx)
{
    bms_node_t *n = ctx;
    (void)tx;

    persist(n, "at stop");
    log_info(
        "stopping: SOC A %.2f %%, B %.2f %%, %u swaps (%u aborted), regen %.3f Ah / %.2f Wh, solar %.3f Ah / "
        "%.2f Wh, %u fault events, %u rx errors",
        n->out.pack[0].soc_pct, n->out.pack[1].soc_pct, n->out.swaps, n->out.swap_aborts, n->out.regen_Ah,
        n->out.regen_Wh, n->out.solar_Ah, n->out.solar_Wh, (unsigned)n->out.fault_count,
        (unsigned)node_rx_errors(&n->io.rx));
}

static int check_config(void *ctx, void *const *cfgs, char *err, size_t err_len)
{
    (void)ctx;
    /* Table 1 is the [bms] struct; table 0 ([vehicle]) lives inside it, so the check sees both. */
    return bms_cfg_check((const bms_cfg_t *)cfgs[1], err, err_len);
}

/* SIGHUP: node_daemon re-reads into scratch (the [vehicle] table into scratch's own veh, as for the live
 * one), checks it, and only then copies it over the live configuration the logic points to. */
static bms_cfg_t scratch;

static const node_params_t params[] = {
    { vehicle_param_defs, 0, &node.cfg.veh, &scratch.veh, sizeof(vehicle_params_t) },
    { bms_param_defs, 0, &node.cfg, &scratch, sizeof(bms_cfg_t) },
};

static int on_reload(void *ctx)
{
    const bms_node_t *n = ctx;

    log_info("reloaded: swap band %.1f %%, dwell %.0f s, persist every %.0f ms; SOC and roles kept",
             n->cfg.swap_band_pct, n->cfg.swap_dwell_s, n->cfg.persist_interval_ms);
    return 0;
}
static node_params_t params_rt[2];

static node_desc_t desc = {
    .name = "ecbs-bms",
    .summary =
        "ECBS dual-pack BMS node: pack roles and swaps, SOC that survives restarts, protection, limits",
    .period_ms = BMS_PERIOD_ms,
    .filters = filters,
    .sync_id = ECBS_PLANT_SYNC_FRAME_ID,
    .ack_id = ECBS_BMS_ACK_FRAME_ID,
    /* Lockstep chain Sync -> EBC -> BMS -> GEN -> plant: the BMS reads only the plant's frames, so stepping
       after the EBC changes none of its inputs, and with one node stepping at a time each wakes once a tick.
     */
    .step_after = { ECBS_EBC_ACK_FRAME_ID },
    .params = params_rt,
    .n_params = 2,
    .default_config = NULL,
    .ext_options = ext_options,
    .ext_shortopts = "",
    .ext_help =
        "  --state-file FILE  SOC and counters kept across restarts (default $STATE_DIRECTORY/bms.state)\n",
    .on_option = on_option,
    .on_start = on_start,
    .on_frame = on_frame,
    .on_tick = on_tick,
    .on_stop = on_stop,
    .on_stall = on_stall,
    .on_reload = on_reload,
    .ctx = &node,
    .check_config = check_config,
};

const node_desc_t *bms_node_desc(void)
{
    int n = node_filters_from_rx(ecbs_bms_rx_ids, ECBS_BMS_RX_COUNT, false, filters, ECBS_BMS_RX_COUNT);

    desc.n_filters = n < 0 ? 0 : (size_t)n; /* cannot fail: the array has a slot per entry */
    /* The table sizes are not constant expressions in C; fill them in here. */
    params_rt[0] = params[0];
    params_rt[0].n = vehicle_param_count;
    params_rt[1] = params[1];
    params_rt[1].n = bms_param_count;
    return &desc;
}

void bms_node_default_state_file(const char *path)
{
    if (path != NULL && node.state_path[0] == '\0')
        snprintf(node.state_path, sizeof(node.state_path), "%s", path);
}

const bms_out_t *bms_node_out(void)
{
    return &node.out;
}
