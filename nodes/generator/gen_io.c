/*
 * gen_io.c - frames <-> generator inputs/outputs. See gen_io.h.
 *
 * Every frame's layout, range and timing is the DBC's: receiving goes through
 * the node's generated receive list (common/node_rx.h), sending through
 * common/msg_io with the generated physical structs, which clamp each value
 * into its DBC range (NaN to its low end). This file only says which signal
 * feeds which field.
 */
#include "gen_io.h"

#include <errno.h>
#include <string.h>

#include "ecbs_assert.h"
#include "ecbs_msgs.h"

/* A tick's jitter of half a cycle still counts as on time. */
#define TX_LATE_TOL_us 5000u

/* ---- transmit ---------------------------------------------------------- */

static int fill(void *ctx, size_t index, void *phys)
{
    const gen_io_t *io = ctx;
    ecbs_gen_tx_phys_t *p = phys;

    switch (index) {
    case ECBS_GEN_TX_GEN_POWER_STAGE_CMD:
        p->gen_power_stage_cmd = (ecbs_gen_power_stage_cmd_phys_t){
            .enable =
                io->out.enable ? ECBS_GEN_POWER_STAGE_CMD_ENABLE_ON : ECBS_GEN_POWER_STAGE_CMD_ENABLE_OFF,
            .phase_current_setpoint_A = io->out.phase_current_setpoint_A,
        };
        return 0;
    case ECBS_GEN_TX_GEN_STATUS:
        p->gen_status = (ecbs_gen_status_phys_t){
            .state = io->out.state,
            .torque_actual_Nm = io->out.torque_actual_Nm,
            .torque_available_Nm = io->out.torque_available_Nm,
            .faults =
                (ecbs_gen_status_faults_t)gen_io_status_faults(io, io->out.faults | io->out.held_faults),
        };
        return 0;
    case ECBS_GEN_TX_GEN_BUS_STATUS: /* a motoring (negative) power goes out as the range's low end */
        p->gen_bus_status = (ecbs_gen_bus_status_phys_t){
            .bus_voltage_V = io->out.bus_voltage_V,
            .bus_current_A = io->out.bus_current_A,
            .power_W = io->out.power_W,
        };
        return 0;
    default:
        return -EINVAL;
    }
}

/* The sources' receive statuses now: the fault reports tell a silent source from a failing one. */
static gen_sources_t sources(const gen_io_t *io)
{
    return (gen_sources_t){ node_rx_status(&io->rx, ECBS_GEN_RX_EBC_BRAKE_CMD),
                            node_rx_status(&io->rx, ECBS_GEN_RX_PLANT_GEN_SENSE),
                            node_rx_status(&io->rx, ECBS_GEN_RX_BMS_LIMITS) };
}

/* Keep @out (and the fault count of @g, when given) for the frames built next, the heartbeat's fields too. */
static void set_out(gen_io_t *io, const gen_t *g, const gen_out_t *out)
{
    io->out = *out;
    if (g != NULL)
        io->fault_count = g->fault_count;
    io->tx.hb =
        (node_hb_t){ gen_heartbeat_state(io->seen_cmd && io->seen_sense, out->state, out->faults),
                     gen_io_heartbeat_fault_code(io, out->faults | out->held_faults), io->fault_count };
}

uint8_t gen_io_status_faults(const gen_io_t *io, uint8_t faults)
{
    return gen_status_faults(faults, sources(io));
}

ecbs_gen_heartbeat_fault_code_t gen_io_heartbeat_fault_code(const gen_io_t *io, uint8_t faults)
{
    return gen_heartbeat_fault_code(faults, sources(io));
}

int gen_io_tx(gen_io_t *io, const gen_t *g, const gen_out_t *out, uint64_t now_us, struct can_frame *frames,
              size_t max)
{
    ECBS_ASSERT(io != NULL && g != NULL && out != NULL && (frames != NULL || max == 0));

    set_out(io, g, out);
    return node_sched_frames(&io->tx, now_us, io, frames, max);
}

int gen_io_build(gen_io_t *io, int index, const gen_out_t *out, struct can_frame *frame)
{
    ECBS_ASSERT(io != NULL && out != NULL && frame != NULL);
    set_out(io, NULL, out);
    return index < 0 ? -EINVAL : node_sched_build(&io->tx, (size_t)index, io, frame);
}

/* ---- receive ----------------------------------------------------------- */

int gen_io_rx(gen_io_t *io, const struct can_frame *frame, uint64_t now_us)
{
    ECBS_ASSERT(io != NULL && frame != NULL);
    ecbs_gen_rx_phys_t p;
    int i = node_rx_frame(&io->rx, frame, now_us, &p);

    /* Values outside the DBC's range arrive as NaN (mode -1): the logic's implausible-input reactions. */
    switch (i) {
    case ECBS_GEN_RX_EBC_BRAKE_CMD:
        io->in.mode = p.ebc_brake_cmd.mode;
        io->in.regen_torque_req_Nm = p.ebc_brake_cmd.regen_torque_req_Nm;
        io->seen_cmd = true;
        break;
    case ECBS_GEN_RX_PLANT_GEN_SENSE:
        io->in.phase_current_A = p.plant_gen_sense.phase_current_A;
        io->in.bus_voltage_V = p.plant_gen_sense.bus_voltage_V;
        io->in.bus_current_A = p.plant_gen_sense.bus_current_A;
        io->in.rotor_speed_rpm = p.plant_gen_sense.rotor_speed_rpm;
        io->in.temperature_C = p.plant_gen_sense.temperature_C;
        io->seen_sense = true;
        break;
    case ECBS_GEN_RX_BMS_LIMITS:
        io->in.charge_current_limit_A = p.bms_limits.charge_current_limit_A;
        io->in.charge_voltage_max_V = p.bms_limits.charge_voltage_max_V;
        break;
    default:
        break;
    }
    return i == -ENOENT ? -ENOENT : 0;
}

void gen_io_inputs(gen_io_t *io, uint64_t now_us, gen_in_t *in)
{
    ECBS_ASSERT(io != NULL && in != NULL);
    io->in.cmd_rx = node_rx_poll(&io->rx, ECBS_GEN_RX_EBC_BRAKE_CMD, now_us);
    io->in.sense_rx = node_rx_poll(&io->rx, ECBS_GEN_RX_PLANT_GEN_SENSE, now_us);
    io->in.bms_rx = node_rx_poll(&io->rx, ECBS_GEN_RX_BMS_LIMITS, now_us);
    *in = io->in;
}

/* ---- set-up ------------------------------------------------------------ */

int gen_io_init(gen_io_t *io, uint64_t now_us)
{
    ECBS_ASSERT(io != NULL);
    memset(io, 0, sizeof(*io));
    int rc;

    if ((rc = node_rx_init(&io->rx, ecbs_gen_rx_ids, ECBS_GEN_RX_COUNT)) != 0 ||
        (rc = node_sched_init(&io->tx, ecbs_gen_tx_ids, ECBS_GEN_TX_COUNT, fill, TX_LATE_TOL_us)) != 0 ||
        (rc = node_sched_heartbeat(&io->tx, ECBS_GEN_TX_GEN_HEARTBEAT, &io->rx)) != 0)
        return rc;
    /* Inputs start as "never received": the logic sees RX_TIMEOUT and reacts. */
    io->in.cmd_rx = io->in.sense_rx = io->in.bms_rx = RX_TIMEOUT;
    (void)now_us; /* the grid starts at the first gen_io_tx(), as in every node */
    return 0;
}
