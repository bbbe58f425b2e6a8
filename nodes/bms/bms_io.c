/*
 * bms_io.c - BMS frames <-> logic inputs and outputs. See bms_io.h.
 */
#include "bms_io.h"

#include <errno.h>
#include <math.h>
#include <string.h>

#include "ecbs_assert.h"
#include "ecbs_msgs.h"

/* A late cyclic send within this much of its grid point still counts as on time (one tick's jitter). */
#define TX_LATE_TOL_us 2000u

static int fill(void *ctx, size_t index, void *phys);

static uint64_t pack_timeout_us(void)
{
    return (uint64_t)BMS_IO_PACK_TIMEOUT_CYCLES * ECBS_PLANT_PACK_SENSE_CYCLE_TIME_MS * 1000u;
}

int bms_io_init(bms_io_t *io, uint64_t now_us)
{
    int rc;

    ECBS_ASSERT(io != NULL);
    memset(io, 0, sizeof(*io));
    if ((rc = node_rx_init(&io->rx, ecbs_bms_rx_ids, ECBS_BMS_RX_COUNT)) != 0 ||
        (rc = node_sched_init(&io->tx, ecbs_bms_tx_ids, ECBS_BMS_TX_COUNT, fill, TX_LATE_TOL_us)) != 0 ||
        (rc = node_sched_heartbeat(&io->tx, ECBS_BMS_TX_BMS_HEARTBEAT, &io->rx)) != 0)
        return rc;
    (void)now_us; /* the grid starts at the first bms_io_tx(), as in every node */
    for (int p = 0; p < BMS_PACKS; p++) {
        io->in.pack[p].rx = RX_TIMEOUT;
        io->in.pack[p].voltage_V = io->in.pack[p].current_A = io->in.pack[p].temperature_C = NAN;
        io->in.pack[p].switch_fb = ECBS_BMS_PACK_SWITCH_CMD_PACK_A_SWITCH_OPEN;
        io->out.pack[p].switch_cmd = ECBS_BMS_PACK_SWITCH_CMD_PACK_A_SWITCH_OPEN;
        io->out.pack[p].role = ECBS_BMS_PACK_STATUS_PACK_A_ROLE_STANDBY;
    }
    io->in.solar_rx = RX_TIMEOUT;
    io->out.charge_pack = io->out.discharge_pack = BMS_NONE;
    io->out.hb_state = io->tx.hb.state = ECBS_BMS_HEARTBEAT_STATE_INIT;
    return 0;
}

/* One pack's half of PLANT_PackSense: one value outside its DBC range and the frame is not a measurement. */
static void rx_sense(bms_io_t *io, const ecbs_plant_pack_sense_phys_t *m, uint64_t now_us)
{
    const int p = m->pack == ECBS_PLANT_PACK_SENSE_PACK_B ? 1 : 0;
    bms_pack_in_t *in = &io->in.pack[p];
    const int fb = p == 0 ? (int)m->pack_a_switch_feedback : (int)m->pack_b_switch_feedback;

    in->voltage_V = p == 0 ? m->pack_a_voltage_V : m->pack_b_voltage_V;
    in->current_A = p == 0 ? m->pack_a_current_A : m->pack_b_current_A;
    in->temperature_C = p == 0 ? m->pack_a_temperature_C : m->pack_b_temperature_C;
    if (isfinite(in->voltage_V) && isfinite(in->current_A) && isfinite(in->temperature_C) && fb >= 0)
        in->switch_fb = (bms_switch_t)fb;
    else
        in->voltage_V = NAN;
    io->pack_seen[p] = true;
    io->pack_seen_us[p] = now_us;
}

int bms_io_rx(bms_io_t *io, const struct can_frame *f, uint64_t now_us)
{
    ECBS_ASSERT(io != NULL && f != NULL);
    ecbs_bms_rx_phys_t p;
    int i = node_rx_frame(&io->rx, f, now_us, &p);

    if (i == -ENOENT)
        return BMS_IO_RX_OTHER;
    if (i < 0) { /* refused: the receive status (RX_ERROR) says so to the logic */
        bms_io_poll(io, now_us);
        return i;
    }
    switch (i) {
    case ECBS_BMS_RX_PLANT_PACK_SENSE:
        rx_sense(io, &p.plant_pack_sense, now_us);
        bms_io_poll(io, now_us);
        return BMS_IO_RX_SENSE;
    case ECBS_BMS_RX_PLANT_SOLAR:
        io->in.solar_current_A = p.plant_solar.solar_current_A;
        io->in.solar_voltage_V = p.plant_solar.solar_voltage_V;
        if (!isfinite(io->in.solar_voltage_V))
            io->in.solar_current_A = NAN;
        io->in.solar_rx = node_rx_status(&io->rx, (size_t)i);
        return BMS_IO_RX_SENSE;
    default:
        return BMS_IO_RX_OTHER;
    }
}

void bms_io_poll(bms_io_t *io, uint64_t now_us)
{
    const rx_status_t frame = node_rx_poll(&io->rx, ECBS_BMS_RX_PLANT_PACK_SENSE, now_us);

    for (int p = 0; p < BMS_PACKS; p++) {
        rx_status_t st = frame;

        if (io->pack_seen[p] && now_us - io->pack_seen_us[p] > pack_timeout_us()) {
            io->pack_seen[p] = false;
            io->pack_timeouts++;
        }
        if (st == RX_OK && !io->pack_seen[p])
            st = RX_TIMEOUT;
        io->in.pack[p].rx = st;
    }
    io->in.solar_rx = node_rx_poll(&io->rx, ECBS_BMS_RX_PLANT_SOLAR, now_us);
}

void bms_io_set_out(bms_io_t *io, const bms_out_t *out)
{
    io->out = *out;
    io->tx.hb = (node_hb_t){ out->hb_state, out->fault_code, out->fault_count };
}

/* BMS_NONE / 0 / 1 -> the DBC's NONE / A / B. */
static ecbs_bms_limits_charge_pack_t pack_enum(int p)
{
    return p == 0 ? ECBS_BMS_LIMITS_CHARGE_PACK_A
                  : (p == 1 ? ECBS_BMS_LIMITS_CHARGE_PACK_B : ECBS_BMS_LIMITS_CHARGE_PACK_NONE);
}

/* A switch command the logic should never give goes out as OPEN. */
static int switch_raw(bms_switch_t s)
{
    return (s == ECBS_BMS_PACK_SWITCH_CMD_PACK_A_SWITCH_DISCHARGE_BUS ||
            s == ECBS_BMS_PACK_SWITCH_CMD_PACK_A_SWITCH_CHARGE_BUS)
               ? (int)s
               : (int)ECBS_BMS_PACK_SWITCH_CMD_PACK_A_SWITCH_OPEN;
}

/*
 * Pack X's signals of BMS_PackStatus (X = a or b) from one pack's outputs: the DBC gives each pack
 * signals and enum types of its own (pack_a_*, pack_b_*), so the copy is written once for both names.
 * A role beyond ISOLATED is clamped to it by the codec.
 */
#define PACK_STATUS_SET(m, X, o, faults, sw)                                        \
    do {                                                                            \
        (m)->pack_##X##_voltage_V = (o)->voltage_V;                                 \
        (m)->pack_##X##_current_A = (o)->current_A;                                 \
        (m)->pack_##X##_soc_pct = (o)->soc_pct;                                     \
        (m)->pack_##X##_temperature_C = (o)->temperature_C;                         \
        (m)->pack_##X##_faults = (faults);                                          \
        (m)->pack_##X##_switch = (ecbs_bms_pack_status_pack_##X##_switch_t)(sw);    \
        (m)->pack_##X##_role = (ecbs_bms_pack_status_pack_##X##_role_t)((o)->role); \
    } while (0)

/* BMS_PackStatus of the pack whose turn it is (they alternate). */
static void fill_status(bms_io_t *io, ecbs_bms_pack_status_phys_t *m)
{
    const int p = io->status_next;
    const bms_pack_out_t *o = &io->out.pack[p];
    /* The DBC carries the protocol plan's six bits; SENSE and SWITCH show as role ISOLATED with these 0. */
    const unsigned faults = o->faults & (((unsigned)BMS_F_UT << 1) - 1u);
    const int sw = switch_raw(o->switch_cmd);

    *m = (ecbs_bms_pack_status_phys_t){ .pack = p };
    if (p == 0)
        PACK_STATUS_SET(m, a, o, faults, sw);
    else
        PACK_STATUS_SET(m, b, o, faults, sw);
    io->status_next = 1 - p;
}

/* The physical values of transmit entry @index from the stored outputs (the heartbeat is node_sched's). */
static int fill(void *ctx, size_t index, void *phys)
{
    bms_io_t *io = ctx;
    const bms_out_t *o = &io->out;
    ecbs_bms_tx_phys_t *m = phys;
    const bool regen = io->energy_next == ECBS_BMS_ENERGY_SOURCE_REGEN;

    switch (index) {
    case ECBS_BMS_TX_BMS_LIMITS:
        m->bms_limits = (ecbs_bms_limits_phys_t){
            .charge_pack = pack_enum(o->charge_pack),
            .discharge_pack = (ecbs_bms_limits_discharge_pack_t)pack_enum(o->discharge_pack),
            .charge_current_limit_A = o->charge_current_limit_A,
            .discharge_current_limit_A = o->discharge_current_limit_A,
            .charge_voltage_max_V = o->charge_voltage_max_V,
            .degraded = o->degraded ? ECBS_BMS_LIMITS_DEGRADED_YES : ECBS_BMS_LIMITS_DEGRADED_NO,
        };
        return 0;
    case ECBS_BMS_TX_BMS_PACK_SWITCH_CMD:
        m->bms_pack_switch_cmd = (ecbs_bms_pack_switch_cmd_phys_t){
            .pack_a_switch = (ecbs_bms_pack_switch_cmd_pack_a_switch_t)switch_raw(o->pack[0].switch_cmd),
            .pack_b_switch = (ecbs_bms_pack_switch_cmd_pack_b_switch_t)switch_raw(o->pack[1].switch_cmd),
        };
        return 0;
    case ECBS_BMS_TX_BMS_PACK_STATUS:
        fill_status(io, &m->bms_pack_status);
        return 0;
    case ECBS_BMS_TX_BMS_ENERGY: /* regen and solar alternate */
        m->bms_energy = (ecbs_bms_energy_phys_t){
            .source = regen ? ECBS_BMS_ENERGY_SOURCE_REGEN : ECBS_BMS_ENERGY_SOURCE_SOLAR,
            .regen_charge_Ah = regen ? o->regen_Ah : 0.0,
            .regen_energy_Wh = regen ? o->regen_Wh : 0.0,
            .solar_charge_Ah = regen ? 0.0 : o->solar_Ah,
            .solar_energy_Wh = regen ? 0.0 : o->solar_Wh,
        };
        io->energy_next = 1 - io->energy_next;
        return 0;
    default:
        return -EINVAL;
    }
}

int bms_io_tx(bms_io_t *io, uint64_t now_us, struct can_frame *frames, size_t max)
{
    return node_sched_frames(&io->tx, now_us, io, frames, max);
}
