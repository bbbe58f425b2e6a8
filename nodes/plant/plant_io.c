/*
 * plant_io.c - frames <-> plant inputs, observations and sensor values. See plant_io.h.
 *
 * Receiving goes through the one dispatch of every node (common/node_rx.h)
 * over the DBC's receiver list for PLANT; the lockstep Acks, sent only in
 * lockstep, are the time master's and are read here before it. Sending goes
 * through common/msg_io with the generated physical structs, which clamp
 * every value into its DBC range.
 */
#include "plant_io.h"

#include <errno.h>
#include <string.h>

const char *const plant_node_names[PLANT_NODES] = { "EBC", "GEN", "BMS" };

static int fill(void *ctx, size_t which, void *phys);

int plant_io_init(plant_io_t *io, uint64_t now_us)
{
    int rc = 0;

    memset(io, 0, sizeof(*io));
    rc |= node_rx_init(&io->rx, ecbs_plant_rx_ids, ECBS_PLANT_RX_COUNT);
    /* Half a tick of tolerance: a grid point reached within the same tick is on time. */
    rc |= node_sched_init(&io->tx, ecbs_plant_tx_ids, ECBS_PLANT_TX_COUNT, fill, 5000);
    rc |= node_sched_heartbeat(&io->tx, ECBS_PLANT_TX_PLANT_HEARTBEAT, &io->rx);
    rc |= msg_tx_init(&io->sync, ECBS_PLANT_SYNC_FRAME_ID);
    if (rc != 0)
        return -EINVAL;
    io->in.brake_status = io->in.rear_status = io->in.gen_cmd_status = io->in.switch_status = RX_TIMEOUT;
    io->tx.hb.state = ECBS_PLANT_HEARTBEAT_STATE_RUNNING; /* the plant has no degraded states of its own */
    (void)now_us; /* the grid starts at the first plant_io_tx(), as in every node */
    return 0;
}

/* The trace's faults column: EBC code | GEN fault bits << 8 | BMS code << 16. */
static void set_fault_byte(plant_io_t *io, int shift, int code)
{
    io->obs.faults = (io->obs.faults & ~(0xffu << shift)) | (((uint32_t)code & 0xffu) << shift);
}

/* A lockstep Ack (no E2E): its node, or -1 when @f is no Ack; a short one is refused. */
static int take_ack(plant_io_t *io, const struct can_frame *f, uint32_t *ack_tick)
{
    static const uint32_t ack_ids[PLANT_NODES] = { ECBS_EBC_ACK_FRAME_ID, ECBS_GEN_ACK_FRAME_ID,
                                                   ECBS_BMS_ACK_FRAME_ID };
    ecbs_ebc_ack_t m;

    for (int n = 0; n < PLANT_NODES; n++) {
        if (f->can_id != ack_ids[n])
            continue;
        if (f->len != ECBS_EBC_ACK_LENGTH || ecbs_ebc_ack_unpack8(&m, f->data) != 0) {
            io->rx.rejected++;
            return -1;
        }
        *ack_tick = m.tick;
        return n;
    }
    return -1;
}

/* The four inputs whose statuses the plant's step reads, in the order they are polled. */
static const size_t polled_rx[4] = { ECBS_PLANT_RX_EBC_BRAKE_CMD, ECBS_PLANT_RX_EBC_REAR_MOTOR_LIMIT,
                                     ECBS_PLANT_RX_GEN_POWER_STAGE_CMD, ECBS_PLANT_RX_BMS_PACK_SWITCH_CMD };

static rx_status_t *polled_status(plant_in_t *in, size_t k)
{
    switch (k) {
    case 0:
        return &in->brake_status;
    case 1:
        return &in->rear_status;
    case 2:
        return &in->gen_cmd_status;
    default:
        return &in->switch_status;
    }
}

/*
 * The four inputs' statuses after a frame at @now_us that node_rx_frame() returned @index for. When all four
 * were polled at this very time already (the tick's poll, then the nodes' frames at its time), only the
 * frame's own input can have changed: a frame changes only its message's receiver (a refused frame's index
 * is not known: all four then), and a second poll at one time finds what the first left.
 */
static void poll_after_frame(plant_io_t *io, int index, uint64_t now_us)
{
    if (!io->polled || io->polled_us != now_us || index < 0) {
        plant_io_poll(io, now_us);
        return;
    }
    for (size_t k = 0; k < 4; k++)
        if (polled_rx[k] == (size_t)index)
            *polled_status(&io->in, k) = node_rx_poll(&io->rx, polled_rx[k], now_us);
}

int plant_io_rx(plant_io_t *io, const struct can_frame *f, uint64_t now_us, uint32_t *ack_tick)
{
    ecbs_plant_rx_phys_t p;
    int node = take_ack(io, f, ack_tick);

    if (node >= 0 || f->can_id == ECBS_EBC_ACK_FRAME_ID || f->can_id == ECBS_GEN_ACK_FRAME_ID ||
        f->can_id == ECBS_BMS_ACK_FRAME_ID)
        return node;
    const int index = node_rx_frame(&io->rx, f, now_us, &p);

    switch (index) {
    case ECBS_PLANT_RX_EBC_BRAKE_CMD:
        io->in.hyd_force_req_N = p.ebc_brake_cmd.force_hydraulic_req_N;
        io->in.brake_fault = p.ebc_brake_cmd.mode == ECBS_EBC_BRAKE_CMD_MODE_FAULT;
        io->obs.mode = p.ebc_brake_cmd.mode;
        io->obs.f_total_N = p.ebc_brake_cmd.force_total_N;
        io->obs.f_hyd_req_N = io->in.hyd_force_req_N;
        io->obs.regen_torque_req_Nm = p.ebc_brake_cmd.regen_torque_req_Nm;
        break;
    case ECBS_PLANT_RX_EBC_REAR_MOTOR_LIMIT:
        io->in.rear_mode = p.ebc_rear_motor_limit.rear_mode;
        io->in.rear_torque_limit_Nm = p.ebc_rear_motor_limit.rear_torque_limit_Nm;
        io->in.rear_regen_torque_req_Nm = p.ebc_rear_motor_limit.rear_regen_torque_req_Nm;
        break;
    case ECBS_PLANT_RX_GEN_POWER_STAGE_CMD:
        io->in.gen_enable = p.gen_power_stage_cmd.enable == ECBS_GEN_POWER_STAGE_CMD_ENABLE_ON;
        io->in.gen_phase_current_setpoint_A = p.gen_power_stage_cmd.phase_current_setpoint_A;
        break;
    case ECBS_PLANT_RX_GEN_STATUS:
        io->obs.gen_torque_Nm = p.gen_status.torque_actual_Nm;
        set_fault_byte(io, 8, p.gen_status.faults);
        break;
    case ECBS_PLANT_RX_GEN_BUS_STATUS:
        io->obs.gen_bus_V = p.gen_bus_status.bus_voltage_V;
        io->obs.gen_bus_A = p.gen_bus_status.bus_current_A;
        io->obs.gen_power_W = p.gen_bus_status.power_W;
        break;
    case ECBS_PLANT_RX_BMS_LIMITS:
        io->obs.charge_pack = p.bms_limits.charge_pack;
        break;
    case ECBS_PLANT_RX_BMS_PACK_SWITCH_CMD:
        io->in.switch_cmd[0] = p.bms_pack_switch_cmd.pack_a_switch;
        io->in.switch_cmd[1] = (plant_switch_t)p.bms_pack_switch_cmd.pack_b_switch;
        break;
    case ECBS_PLANT_RX_BMS_PACK_STATUS:
        if (p.bms_pack_status.pack == ECBS_BMS_PACK_STATUS_PACK_A)
            io->obs.soc_pct[0] = p.bms_pack_status.pack_a_soc_pct;
        else
            io->obs.soc_pct[1] = p.bms_pack_status.pack_b_soc_pct;
        break;
    case ECBS_PLANT_RX_EBC_HEARTBEAT:
        set_fault_byte(io, 0, p.ebc_heartbeat.fault_code);
        break;
    case ECBS_PLANT_RX_BMS_HEARTBEAT:
        set_fault_byte(io, 16, p.bms_heartbeat.fault_code);
        break;
    default: /* not ours, refused (counted in io->rx), or nothing the plant needs */
        break;
    }
    poll_after_frame(io, index, now_us);
    return -1;
}

void plant_io_poll(plant_io_t *io, uint64_t now_us)
{
    io->polled = true;
    io->polled_us = now_us;
    for (size_t k = 0; k < 4; k++)
        *polled_status(&io->in, k) = node_rx_poll(&io->rx, polled_rx[k], now_us);
}

/* The physical values of sensor frame @which from the outputs of plant_io_tx(). */
static int fill(void *ctx, size_t which, void *phys)
{
    plant_io_t *io = ctx;
    const plant_out_t *o = io->cur_out;
    ecbs_plant_tx_phys_t *m = phys;

    switch (which) {
    case ECBS_PLANT_TX_PLANT_RIDER_INPUT:
        m->plant_rider_input = (ecbs_plant_rider_input_phys_t){ .lever1_pct = o->lever1_pct,
                                                                .lever2_pct = o->lever2_pct,
                                                                .throttle_pct = o->throttle_pct };
        break;
    case ECBS_PLANT_TX_PLANT_WHEEL_SPEED:
        m->plant_wheel_speed = (ecbs_plant_wheel_speed_phys_t){
            .front_wheel_speed_kmph = o->front_wheel_kmh,
            .rear_wheel_speed_kmph = o->rear_wheel_kmh,
            .vehicle_accel_mps2 = o->accel_mps2,
        };
        break;
    case ECBS_PLANT_TX_PLANT_GEN_SENSE:
        m->plant_gen_sense = (ecbs_plant_gen_sense_phys_t){
            .phase_current_A = o->gen_phase_current_A,
            .bus_voltage_V = o->gen_bus_V,
            .bus_current_A = o->gen_bus_A,
            .rotor_speed_rpm = o->gen_rotor_rpm,
            .temperature_C = o->gen_temp_C,
        };
        break;
    case ECBS_PLANT_TX_PLANT_PACK_SENSE: {
        ecbs_plant_pack_sense_phys_t *ps = &m->plant_pack_sense;
        const int k = io->next_pack;

        *ps = (ecbs_plant_pack_sense_phys_t){ .pack = k == 0 ? ECBS_PLANT_PACK_SENSE_PACK_A
                                                             : ECBS_PLANT_PACK_SENSE_PACK_B };
        if (k == 0) {
            ps->pack_a_voltage_V = o->pack[0].voltage_V;
            ps->pack_a_current_A = o->pack[0].current_A;
            ps->pack_a_temperature_C = o->pack[0].temp_C;
            ps->pack_a_switch_feedback = (ecbs_plant_pack_sense_pack_a_switch_feedback_t)o->pack[0].switch_fb;
        } else {
            ps->pack_b_voltage_V = o->pack[1].voltage_V;
            ps->pack_b_current_A = o->pack[1].current_A;
            ps->pack_b_temperature_C = o->pack[1].temp_C;
            ps->pack_b_switch_feedback = (ecbs_plant_pack_sense_pack_b_switch_feedback_t)o->pack[1].switch_fb;
        }
        io->next_pack = 1 - k;
        break;
    }
    case ECBS_PLANT_TX_PLANT_SOLAR:
        m->plant_solar = (ecbs_plant_solar_phys_t){
            .solar_current_A = o->solar_A,
            .solar_voltage_V = o->solar_V,
            .mppt_state = (ecbs_plant_solar_mppt_state_t)o->mppt_state,
        };
        break;
    default:
        return -EINVAL;
    }
    return 0;
}

int plant_io_tx(plant_io_t *io, const plant_out_t *out, uint64_t now_us, struct can_frame *frames)
{
    io->cur_out = out;
    return node_sched_frames(&io->tx, now_us, io, frames, PLANT_TX_MAX);
}

int plant_io_sync(plant_io_t *io, uint32_t tick, uint32_t period_ms, struct can_frame *f)
{
    const ecbs_plant_sync_phys_t m = { .tick_period_ms = period_ms, .tick = tick };

    memset(f, 0, sizeof(*f));
    f->can_id = ECBS_PLANT_SYNC_FRAME_ID;
    return msg_tx_phys(&io->sync, &m, f->data, &f->len);
}
