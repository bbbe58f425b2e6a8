/*
 * ebc_io.c - EBC frames <-> logic inputs and outputs. See ebc_io.h.
 */
#include "ebc_io.h"

#include <errno.h>
#include <math.h>
#include <string.h>

#include "ecbs_assert.h"
#include "ecbs_msgs.h"

/* A late cyclic send within this much of its grid point still counts as on time (one tick's jitter). */
#define TX_LATE_TOL_us 2000u

/* The physical values of EBC_BrakeCmd or EBC_RearMotorLimit from the stored outputs. */
static int fill(void *ctx, size_t index, void *phys)
{
    const ebc_out_t *o = &((ebc_io_t *)ctx)->out;
    ecbs_ebc_tx_phys_t *p = phys;

    switch (index) {
    case ECBS_EBC_TX_EBC_BRAKE_CMD:
        p->ebc_brake_cmd = (ecbs_ebc_brake_cmd_phys_t){
            .mode = o->mode,
            .regen_torque_req_Nm = o->regen_torque_req_Nm,
            .force_total_N = o->force_total_N,
            .force_hydraulic_req_N = o->force_hydraulic_req_N,
            .regen_share = o->regen_share,
        };
        return 0;
    case ECBS_EBC_TX_EBC_REAR_MOTOR_LIMIT:
        p->ebc_rear_motor_limit = (ecbs_ebc_rear_motor_limit_phys_t){
            .rear_mode = o->rear_mode,
            .rear_torque_limit_Nm = o->rear_torque_limit_Nm,
            .rear_regen_torque_req_Nm = o->rear_regen_torque_req_Nm,
        };
        return 0;
    default:
        return -EINVAL;
    }
}

int ebc_io_init(ebc_io_t *io, uint64_t now_us)
{
    int rc;

    ECBS_ASSERT(io != NULL);
    memset(io, 0, sizeof(*io));
    (void)now_us; /* the grid starts at the first ebc_io_tx(), as in every node */
    if ((rc = node_rx_init(&io->rx, ecbs_ebc_rx_ids, ECBS_EBC_RX_COUNT)) != 0 ||
        (rc = node_sched_init(&io->tx, ecbs_ebc_tx_ids, ECBS_EBC_TX_COUNT, fill, TX_LATE_TOL_us)) != 0 ||
        (rc = node_sched_heartbeat(&io->tx, ECBS_EBC_TX_EBC_HEARTBEAT, &io->rx)) != 0)
        return rc;
    io->in.rider_rx = io->in.wheel_rx = io->in.gen_rx = io->in.gen_bus_rx = io->in.bms_rx = RX_TIMEOUT;
    io->out.mode = ECBS_EBC_BRAKE_CMD_MODE_CRUISING;
    io->out.rear_mode =
        ECBS_EBC_REAR_MOTOR_LIMIT_REAR_MODE_CUTOFF; /* nothing decided yet: no traction permission */
    return 0;
}

int ebc_io_rx(ebc_io_t *io, const struct can_frame *f, uint64_t now_us)
{
    ECBS_ASSERT(io != NULL && f != NULL);
    ecbs_ebc_rx_phys_t p;
    int i = node_rx_frame(&io->rx, f, now_us, &p);

    if (i == -ENOENT)
        return EBC_IO_RX_OTHER;
    if (i < 0) { /* refused: the receive status (RX_ERROR) goes to the logic at once */
        ebc_io_poll(io, now_us);
        return i;
    }
    /* Values outside the DBC's range arrive as NaN (-1 for an enum): the logic's invalid-value reactions. */
    switch (i) {
    case ECBS_EBC_RX_PLANT_RIDER_INPUT:
        io->in.lever1_pct = p.plant_rider_input.lever1_pct;
        io->in.lever2_pct = p.plant_rider_input.lever2_pct;
        io->in.throttle_pct = p.plant_rider_input.throttle_pct;
        io->in.rider_rx = node_rx_status(&io->rx, (size_t)i);
        return EBC_IO_RX_RIDER;
    case ECBS_EBC_RX_PLANT_WHEEL_SPEED:
        io->in.front_speed_kmh = p.plant_wheel_speed.front_wheel_speed_kmph;
        io->in.rear_speed_kmh = p.plant_wheel_speed.rear_wheel_speed_kmph;
        io->in.accel_mps2 = p.plant_wheel_speed.vehicle_accel_mps2;
        io->in.wheel_rx = node_rx_status(&io->rx, (size_t)i);
        break;
    case ECBS_EBC_RX_GEN_STATUS:
        io->in.gen_torque_actual_Nm = p.gen_status.torque_actual_Nm;
        io->in.gen_torque_available_Nm = p.gen_status.torque_available_Nm;
        if ((int)p.gen_status.state < 0) /* an unknown state: as a lost generator */
            io->in.gen_torque_actual_Nm = io->in.gen_torque_available_Nm = NAN;
        else
            io->in.gen_state = p.gen_status.state;
        io->in.gen_rx = node_rx_status(&io->rx, (size_t)i);
        break;
    case ECBS_EBC_RX_GEN_BUS_STATUS:
        io->in.gen_bus_voltage_V = p.gen_bus_status.bus_voltage_V;
        io->in.gen_bus_rx = node_rx_status(&io->rx, (size_t)i);
        break;
    case ECBS_EBC_RX_BMS_LIMITS:
        io->in.bms_charge_current_limit_A = p.bms_limits.charge_current_limit_A;
        if ((int)p.bms_limits.charge_pack < 0) /* no known pack: no charge limit to trust */
            io->in.bms_charge_current_limit_A = NAN;
        else
            io->in.bms_charge_pack = p.bms_limits.charge_pack;
        io->in.bms_rx = node_rx_status(&io->rx, (size_t)i);
        break;
    default:
        break;
    }
    return EBC_IO_RX_OTHER;
}

void ebc_io_poll(ebc_io_t *io, uint64_t now_us)
{
    io->in.rider_rx = node_rx_poll(&io->rx, ECBS_EBC_RX_PLANT_RIDER_INPUT, now_us);
    io->in.wheel_rx = node_rx_poll(&io->rx, ECBS_EBC_RX_PLANT_WHEEL_SPEED, now_us);
    io->in.gen_rx = node_rx_poll(&io->rx, ECBS_EBC_RX_GEN_STATUS, now_us);
    io->in.gen_bus_rx = node_rx_poll(&io->rx, ECBS_EBC_RX_GEN_BUS_STATUS, now_us);
    io->in.bms_rx = node_rx_poll(&io->rx, ECBS_EBC_RX_BMS_LIMITS, now_us);
}

void ebc_io_set_out(ebc_io_t *io, const ebc_out_t *out)
{
    io->out = *out;
    io->tx.hb = (node_hb_t){ out->hb_state, out->fault_code, out->fault_count };
    if (out->brake_cmd_event)
        (void)tx_sched_trigger(&io->tx.sched, ECBS_EBC_TX_EBC_BRAKE_CMD);
}

int ebc_io_tx(ebc_io_t *io, uint64_t now_us, struct can_frame *frames, size_t max)
{
    return node_sched_frames(&io->tx, now_us, io, frames, max);
}
