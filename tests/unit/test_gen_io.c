/*
 * test_gen_io.c - the front generator's I/O layer (nodes/generator/gen_io.c).
 *
 * Golden frames were laid out by hand from dbc/ecbs.dbc (start bit, length,
 * scale of each signal, Intel order) and their CRC-8/SAE-J1850 computed with
 * a separate bit-serial script over data ID low, data ID high, bytes 1..n-1:
 *   EBC_BrakeCmd   counter 0, Mode 3, RegenTorqueReq 89.1 (raw 891), ForceTotal 540,
 *                  ForceHydraulicReq 243, RegenShare 0.55 (raw 110)
 *   PLANT_GenSense counter 0, PhaseCurrent 178.2 (raw 891 x 0.2), BusVoltage 72.0 (360),
 *                  BusCurrent 52.6 (263), RotorSpeed 530 (106 x 5), Temperature 25 (65 - 40)
 *   BMS_Limits     counter 0, ChargePack 1, DischargePack 2, ChargeCurrentLimit 60.0 (600),
 *                  DischargeCurrentLimit 200.0 (2000), ChargeVoltageMax 84.0 (840)
 *   GEN_PowerStageCmd counter 0 / 1, Enable 1, PhaseCurrentSetpoint 178.2 (1782)
 *   GEN_Status     counter 0, State 2, TorqueActual 89.1 (1782 x 0.05), TorqueAvailable 100 (2000),
 *                  Faults 0x04 (the DBC's bit2 OVERTEMP for the logic's OVERTEMP cause; this frame
 *                  carried the logic's own bit 0x20, CRC 0x30, before GEN_Status followed the DBC)
 *   GEN_BusStatus  counter 0, BusVoltage 72.00 (7200), BusCurrent 52.60 (5260), Power 3787 W
 */
#include <errno.h>
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "ecbs_msgs.h"
#include "nodes/generator/gen_io.h"
#include "node_rx.h"
#include "test_util.h"

static const uint8_t CMD_C0[8] = { 0x31, 0x30, 0x7B, 0xC3, 0x21, 0xE6, 0x81, 0x1B };
static const uint8_t CMD_C1[8] = { 0x6C, 0x31, 0x7B, 0xC3, 0x21, 0xE6, 0x81, 0x1B };
static const uint8_t SENSE_C0[8] = { 0x81, 0xB0, 0x37, 0xB4, 0x0E, 0x42, 0x0D, 0x41 };
/* counter 1, PhaseCurrent 0, BusCurrent -10.0 A (raw -50 as 12-bit two's complement 4046), rest as above */
static const uint8_t SENSE_C1_NEG[8] = { 0xF2, 0x01, 0x00, 0xB4, 0x9C, 0x5F, 0x0D, 0x41 };
static const uint8_t BMS_C0[7] = { 0x88, 0x90, 0x58, 0x02, 0x7D, 0x90, 0x06 };
static const uint8_t PS_C0[4] = { 0xDC, 0x10, 0xF6, 0x06 };
static const uint8_t PS_C1[4] = { 0x53, 0x11, 0xF6, 0x06 };
static const uint8_t STATUS_C0[6] = { 0xC3, 0x20, 0xF6, 0x06, 0x7D, 0x04 };
static const uint8_t BUS_C0[8] = { 0xBF, 0x00, 0x20, 0x1C, 0x23, 0xC5, 0xB2, 0x03 };

#define T0_us 1000000u

static void rx(gen_io_t *io, uint32_t id, const uint8_t *data, uint8_t len, uint64_t now_us)
{
    struct can_frame f = mk_frame(id, data, len);
    assert_int_equal(gen_io_rx(io, &f, now_us), 0);
}

/* An EBC_BrakeCmd from the generated packer, protected with the library's CRC (for non-golden cases). */
static struct can_frame brake_cmd(uint8_t mode_raw, double torque_Nm, uint8_t counter)
{
    ecbs_ebc_brake_cmd_t m;
    uint8_t d[8];
    ecbs_ebc_brake_cmd_init(&m);
    m.mode = mode_raw;
    m.regen_torque_req = ecbs_ebc_brake_cmd_regen_torque_req_encode(torque_Nm);
    assert_int_equal(ecbs_ebc_brake_cmd_pack(d, &m, sizeof(d)), 8);
    d[1] = (uint8_t)((d[1] & 0xF0) | counter);
    d[0] = e2e_crc(ECBS_EBC_BRAKE_CMD_E2E_DATA_ID, d, 8);
    return mk_frame(ECBS_EBC_BRAKE_CMD_FRAME_ID, d, 8);
}

static struct can_frame gen_sense(double phase_A, uint8_t counter)
{
    ecbs_plant_gen_sense_t m;
    uint8_t d[8];
    ecbs_plant_gen_sense_init(&m);
    m.phase_current = ecbs_plant_gen_sense_phase_current_encode(phase_A);
    m.bus_voltage = ecbs_plant_gen_sense_bus_voltage_encode(72.0);
    m.bus_current = ecbs_plant_gen_sense_bus_current_encode(0.0);
    m.rotor_speed = ecbs_plant_gen_sense_rotor_speed_encode(530.0);
    m.temperature = ecbs_plant_gen_sense_temperature_encode(25.0);
    assert_int_equal(ecbs_plant_gen_sense_pack(d, &m, sizeof(d)), 8);
    d[1] = (uint8_t)((d[1] & 0xF0) | counter);
    d[0] = e2e_crc(ECBS_PLANT_GEN_SENSE_E2E_DATA_ID, d, 8);
    return mk_frame(ECBS_PLANT_GEN_SENSE_FRAME_ID, d, 8);
}

static struct can_frame bms_limits(double charge_A, uint8_t counter)
{
    ecbs_bms_limits_t m;
    uint8_t d[8];
    ecbs_bms_limits_init(&m);
    m.charge_current_limit = ecbs_bms_limits_charge_current_limit_encode(charge_A);
    m.charge_voltage_max = ecbs_bms_limits_charge_voltage_max_encode(84.0);
    assert_int_equal(ecbs_bms_limits_pack(d, &m, sizeof(d)), 7);
    d[1] = (uint8_t)((d[1] & 0xF0) | counter);
    d[0] = e2e_crc(ECBS_BMS_LIMITS_E2E_DATA_ID, d, 7);
    return mk_frame(ECBS_BMS_LIMITS_FRAME_ID, d, 7);
}

/* The logic with the default configuration, and the I/O layer started at @t0_us. */
static void gen_setup(gen_io_t *io, gen_t *g, uint64_t t0_us)
{
    gen_cfg_t cfg;

    gen_cfg_default(&cfg);
    gen_init(g, &cfg); /* copies cfg */
    assert_int_equal(gen_io_init(io, t0_us), 0);
}

/* Hand a built frame to the I/O layer at @now_us; it must take it. */
static void rx_frame(gen_io_t *io, struct can_frame f, uint64_t now_us)
{
    assert_int_equal(gen_io_rx(io, &f, now_us), 0);
}

/* One cycle at @t: inputs -> gen_step -> the frames due into @f (room for 8); returns how many. */
static int logic_tick(gen_io_t *io, gen_t *g, gen_in_t *in, gen_out_t *out, uint64_t t, struct can_frame *f)
{
    gen_io_inputs(io, t, in);
    gen_step(g, in, t, out);
    return gen_io_tx(io, g, out, t, f, 8);
}

/* The frames due at @t into @f (room for 8), their heartbeat unpacked into @hb. */
static void tx_heartbeat(gen_io_t *io, const gen_t *g, const gen_out_t *out, uint64_t t, struct can_frame *f,
                         ecbs_gen_heartbeat_t *hb)
{
    const int n = gen_io_tx(io, g, out, t, f, 8);

    assert_int_equal(ecbs_gen_heartbeat_unpack(hb, find(f, n, ECBS_GEN_HEARTBEAT_FRAME_ID)->data, 6), 0);
}

/*
 * Cases: the three golden input frames decode to the physical values of the
 * header comment, every source RX_OK at once (first frame is the reference),
 * before any frame all RX_TIMEOUT.
 */
static void test_rx_golden_frames(void **state)
{
    (void)state;
    gen_io_t io;
    gen_in_t in;
    assert_int_equal(gen_io_init(&io, T0_us), 0);
    gen_io_inputs(&io, T0_us, &in);
    assert_int_equal(in.cmd_rx, RX_TIMEOUT);
    assert_int_equal(in.sense_rx, RX_TIMEOUT);
    assert_int_equal(in.bms_rx, RX_TIMEOUT);

    rx(&io, ECBS_EBC_BRAKE_CMD_FRAME_ID, CMD_C0, 8, T0_us);
    rx(&io, ECBS_PLANT_GEN_SENSE_FRAME_ID, SENSE_C0, 8, T0_us);
    rx(&io, ECBS_BMS_LIMITS_FRAME_ID, BMS_C0, 7, T0_us);
    gen_io_inputs(&io, T0_us, &in);
    assert_int_equal(in.cmd_rx, RX_OK);
    assert_int_equal(in.sense_rx, RX_OK);
    assert_int_equal(in.bms_rx, RX_OK);
    assert_int_equal(in.mode, ECBS_EBC_BRAKE_CMD_MODE_MEDIUM_BRAKING);
    assert_float_equal(in.regen_torque_req_Nm, 89.1, 1e-9);
    assert_float_equal(in.phase_current_A, 178.2, 1e-9);
    assert_float_equal(in.bus_voltage_V, 72.0, 1e-9);
    assert_float_equal(in.bus_current_A, 52.6, 1e-9);
    assert_float_equal(in.rotor_speed_rpm, 530.0, 1e-9);
    assert_float_equal(in.temperature_C, 25.0, 1e-9);
    assert_float_equal(in.charge_current_limit_A, 60.0, 1e-9);
    assert_float_equal(in.charge_voltage_max_V, 84.0, 1e-9);
    assert_int_equal(io.rx.out_of_range, 0);
}

/*
 * Cases: a signed signal (BusCurrent -10.0 A) decodes negative; the next
 * counter is OK; a corrupted CRC (one data bit flipped) is tolerated once
 * (RX_OK, the last good values kept), twice in a row gives RX_ERROR and
 * leaves the last good values; RxErrorCount counts both, and the frames the
 * sockets lost that the daemon notes (saturating at 65535).
 */
static void test_rx_signed_and_bad_crc(void **state)
{
    (void)state;
    gen_io_t io;
    gen_in_t in;
    assert_int_equal(gen_io_init(&io, T0_us), 0);
    rx(&io, ECBS_PLANT_GEN_SENSE_FRAME_ID, SENSE_C0, 8, T0_us);
    rx(&io, ECBS_PLANT_GEN_SENSE_FRAME_ID, SENSE_C1_NEG, 8, T0_us + 10000);
    gen_io_inputs(&io, T0_us + 10000, &in);
    assert_int_equal(in.sense_rx, RX_OK);
    assert_float_equal(in.bus_current_A, -10.0, 1e-9);
    assert_float_equal(in.phase_current_A, 0.0, 1e-9);

    rx(&io, ECBS_EBC_BRAKE_CMD_FRAME_ID, CMD_C0, 8, T0_us);
    uint8_t bad[8];
    memcpy(bad, CMD_C1, 8);
    bad[2] ^= 0x01; /* torque raw 891 -> 890, CRC no longer matches */
    rx(&io, ECBS_EBC_BRAKE_CMD_FRAME_ID, bad, 8, T0_us + 10000);
    gen_io_inputs(&io, T0_us + 10000, &in);
    assert_int_equal(in.cmd_rx, RX_OK);
    assert_float_equal(in.regen_torque_req_Nm, 89.1, 1e-9);
    rx(&io, ECBS_EBC_BRAKE_CMD_FRAME_ID, bad, 8, T0_us + 20000);
    gen_io_inputs(&io, T0_us + 20000, &in);
    assert_int_equal(in.cmd_rx, RX_ERROR);
    assert_float_equal(in.regen_torque_req_Nm, 89.1, 1e-9);
    assert_int_equal(e2e_rx_counters(&io.rx.rx[ECBS_GEN_RX_EBC_BRAKE_CMD].e2e)->wrong_crc, 2);
    assert_int_equal(node_rx_errors(&io.rx), 2);
    /* frames the daemon's sockets lost (queue or controller overflow) count too */
    node_rx_note_bus_lost(5);
    assert_int_equal(node_rx_errors(&io.rx), 7);
    node_rx_note_bus_lost(70000);
    assert_int_equal(node_rx_errors(&io.rx), 65535);
    node_rx_note_bus_lost(0);
    assert_int_equal(node_rx_errors(&io.rx), 2);
}

/*
 * Cases: timeout = 3 cycles x 10 ms: 25 ms after the last good frame still
 * RX_OK, 35 ms after it RX_TIMEOUT (each source on its own).
 */
static void test_rx_timeout(void **state)
{
    (void)state;
    gen_io_t io;
    gen_in_t in;
    assert_int_equal(gen_io_init(&io, T0_us), 0);
    rx(&io, ECBS_EBC_BRAKE_CMD_FRAME_ID, CMD_C0, 8, T0_us);
    rx(&io, ECBS_BMS_LIMITS_FRAME_ID, BMS_C0, 7, T0_us + 20000);
    gen_io_inputs(&io, T0_us + 25000, &in);
    assert_int_equal(in.cmd_rx, RX_OK);
    gen_io_inputs(&io, T0_us + 35000, &in);
    assert_int_equal(in.cmd_rx, RX_TIMEOUT);
    assert_int_equal(in.bms_rx, RX_OK);
    gen_io_inputs(&io, T0_us + 55000, &in);
    assert_int_equal(in.bms_rx, RX_TIMEOUT);
}

/*
 * Cases: an id the node does not read and an extended-id frame -> -ENOENT and
 * counted; a frame of ours with the wrong length (7 instead of 8) is consumed
 * (0) but rejected by E2E (wrong_dlc) and never decoded; a CRC-correct command
 * with raw Mode 9 and torque 300 N*m is counted out of range and passed on as
 * -1 and NaN (the logic's CMD_INVALID).
 */
static void test_rx_rejects(void **state)
{
    (void)state;
    gen_io_t io;
    gen_in_t in;
    assert_int_equal(gen_io_init(&io, T0_us), 0);
    struct can_frame f = mk_frame(0x123, CMD_C0, 8);
    assert_int_equal(gen_io_rx(&io, &f, T0_us), -ENOENT);
    assert_int_equal(io.rx.foreign, 1);
    f = mk_frame(ECBS_EBC_BRAKE_CMD_FRAME_ID | CAN_EFF_FLAG, CMD_C0, 8);
    assert_int_equal(gen_io_rx(&io, &f, T0_us), -ENOENT);
    /* One counter for both now (node_rx's foreign): the extended frame is the second. */
    assert_int_equal(io.rx.foreign, 2);

    f = mk_frame(ECBS_EBC_BRAKE_CMD_FRAME_ID, CMD_C0, 7);
    assert_int_equal(gen_io_rx(&io, &f, T0_us), 0);
    assert_int_equal(e2e_rx_counters(&io.rx.rx[ECBS_GEN_RX_EBC_BRAKE_CMD].e2e)->wrong_dlc, 1);
    gen_io_inputs(&io, T0_us, &in);
    assert_int_not_equal(in.cmd_rx, RX_OK);
    assert_float_equal(in.regen_torque_req_Nm, 0.0, 1e-9);

    f = brake_cmd(9, 300.0, 0);
    assert_int_equal(gen_io_rx(&io, &f, T0_us + 1000), 0);
    gen_io_inputs(&io, T0_us + 1000, &in);
    assert_int_equal(in.cmd_rx, RX_OK);
    /* The one out-of-range policy of every node (node_rx): values outside the DBC's range arrive as -1 and
     * NaN, no longer as they were (9, 300); the logic's reaction (CMD_INVALID) is the same. */
    assert_int_equal(in.mode, -1);
    assert_true(isnan(in.regen_torque_req_Nm));
    assert_int_equal(io.rx.out_of_range, 1);
}

/*
 * Cases: at start every entry is due: PowerStageCmd, Status, BusStatus and
 * Heartbeat, with the golden bytes for counter 0 (values of the header);
 * 10 ms later the three 10 ms frames again (PowerStageCmd counter 1 golden),
 * no heartbeat; the heartbeat again 100 ms after the start.
 */
static void test_tx_golden_and_schedule(void **state)
{
    (void)state;
    gen_io_t io;
    gen_t g;
    gen_setup(&io, &g, T0_us);

    gen_out_t out = {
        .phase_current_setpoint_A = 178.2,
        .enable = true,
        .bus_voltage_V = 72.0,
        .bus_current_A = 52.6,
        .power_W = 3787.2,
        .torque_actual_Nm = 89.1,
        .torque_available_Nm = 100.0,
        .state = ECBS_GEN_STATUS_STATE_REGENERATING,
        .faults = GEN_FAULT_OVERTEMP,
    };
    struct can_frame f[8];
    int n = gen_io_tx(&io, &g, &out, T0_us, f, 8);
    assert_int_equal(n, 4);
    const struct can_frame *p = find(f, n, ECBS_GEN_POWER_STAGE_CMD_FRAME_ID);
    assert_non_null(p);
    assert_int_equal(p->len, 4);
    assert_memory_equal(p->data, PS_C0, 4);
    p = find(f, n, ECBS_GEN_STATUS_FRAME_ID);
    assert_non_null(p);
    assert_int_equal(p->len, 6);
    assert_memory_equal(p->data, STATUS_C0, 6);
    p = find(f, n, ECBS_GEN_BUS_STATUS_FRAME_ID);
    assert_non_null(p);
    assert_int_equal(p->len, 8);
    assert_memory_equal(p->data, BUS_C0, 8);
    assert_non_null(find(f, n, ECBS_GEN_HEARTBEAT_FRAME_ID));

    n = gen_io_tx(&io, &g, &out, T0_us + 10000, f, 8);
    assert_int_equal(n, 3);
    assert_null(find(f, n, ECBS_GEN_HEARTBEAT_FRAME_ID));
    p = find(f, n, ECBS_GEN_POWER_STAGE_CMD_FRAME_ID);
    assert_non_null(p);
    assert_memory_equal(p->data, PS_C1, 4);

    for (int k = 2; k < 10; k++)
        assert_null(find(f, gen_io_tx(&io, &g, &out, T0_us + (uint64_t)k * 10000, f, 8),
                         ECBS_GEN_HEARTBEAT_FRAME_ID));
    n = gen_io_tx(&io, &g, &out, T0_us + 100000, f, 8);
    assert_int_equal(n, 4);
    assert_non_null(find(f, n, ECBS_GEN_HEARTBEAT_FRAME_ID));
}

/*
 * Cases: outputs outside the DBC's ranges are clamped, not wrapped, and read
 * back through the generated unpack: TorqueAvailable 250 -> 200, a negative
 * (motoring) power -500 W -> 0, setpoint NaN -> 0 with enable 0, bus current
 * -400 A -> -300, TorqueActual -1 -> 0.
 */
static void test_tx_clamps_decode_back(void **state)
{
    (void)state;
    gen_io_t io;
    gen_t g;
    gen_setup(&io, &g, T0_us);
    gen_out_t out = {
        .phase_current_setpoint_A = NAN,
        .enable = false,
        .bus_voltage_V = 80.0,
        .bus_current_A = -400.0,
        .power_W = -500.0,
        .torque_actual_Nm = -1.0,
        .torque_available_Nm = 250.0,
        .state = ECBS_GEN_STATUS_STATE_FAULT,
        .faults = GEN_FAULT_SENSE_LOST,
    };
    struct can_frame f[8];
    int n = gen_io_tx(&io, &g, &out, T0_us, f, 8);
    assert_int_equal(n, 4);

    ecbs_gen_power_stage_cmd_t ps;
    assert_int_equal(
        ecbs_gen_power_stage_cmd_unpack(&ps, find(f, n, ECBS_GEN_POWER_STAGE_CMD_FRAME_ID)->data, 4), 0);
    assert_int_equal(ps.enable, 0);
    assert_float_equal(ecbs_gen_power_stage_cmd_phase_current_setpoint_decode(ps.phase_current_setpoint), 0.0,
                       1e-9);

    ecbs_gen_status_t st;
    assert_int_equal(ecbs_gen_status_unpack(&st, find(f, n, ECBS_GEN_STATUS_FRAME_ID)->data, 6), 0);
    assert_float_equal(ecbs_gen_status_torque_available_decode(st.torque_available), 200.0, 1e-9);
    assert_float_equal(ecbs_gen_status_torque_actual_decode(st.torque_actual), 0.0, 1e-9);
    assert_int_equal(st.state, ECBS_GEN_STATUS_STATE_FAULT);
    /* The wire carries the DBC's bit for the cause: sensing never arrived, so SENSE_TIMEOUT (it was the
     * logic's SENSE_LOST bit before GEN_Status followed the DBC). */
    assert_int_equal(st.faults, ECBS_GEN_STATUS_FAULTS_SENSE_TIMEOUT);

    ecbs_gen_bus_status_t bs;
    assert_int_equal(ecbs_gen_bus_status_unpack(&bs, find(f, n, ECBS_GEN_BUS_STATUS_FRAME_ID)->data, 8), 0);
    assert_float_equal(ecbs_gen_bus_status_bus_voltage_decode(bs.bus_voltage), 80.0, 1e-9);
    assert_float_equal(ecbs_gen_bus_status_bus_current_decode(bs.bus_current), -300.0, 1e-9);
    assert_float_equal(ecbs_gen_bus_status_power_decode(bs.power), 0.0, 1e-9);
}

/*
 * Cases: gen_io_build() gives the golden PowerStageCmd (counter 0) outside
 * the schedule and rejects an unknown index; after node_sched_start() at a
 * later clock every entry is due at once again, then the 10 ms ones 10 ms
 * later (the grid moved with the restart).
 */
static void test_build_and_restart(void **state)
{
    (void)state;
    gen_io_t io;
    gen_t g;
    gen_setup(&io, &g, 0);
    gen_out_t out = { .phase_current_setpoint_A = 178.2, .enable = true };
    struct can_frame f[8];
    assert_int_equal(gen_io_build(&io, ECBS_GEN_TX_GEN_POWER_STAGE_CMD, &out, &f[0]), 0);
    assert_int_equal(f[0].can_id, ECBS_GEN_POWER_STAGE_CMD_FRAME_ID);
    assert_int_equal(f[0].len, 4);
    assert_memory_equal(f[0].data, PS_C0, 4);
    assert_int_equal(gen_io_build(&io, ECBS_GEN_TX_COUNT, &out, &f[0]), -EINVAL);

    assert_int_equal(node_sched_start(&io.tx, T0_us + 5000), 0);
    assert_int_equal(gen_io_tx(&io, &g, &out, T0_us + 5000, f, 8), 4);
    assert_int_equal(gen_io_tx(&io, &g, &out, T0_us + 14000, f, 8), 0);
    assert_int_equal(gen_io_tx(&io, &g, &out, T0_us + 15000, f, 8), 3);
    assert_int_equal(io.tx.sched.skipped, 0);
}

/*
 * Cases: heartbeat State INIT before the command and sensing have both
 * arrived; RUNNING with no faults; DEGRADED with OVERVOLT (code 2
 * OVERVOLTAGE); FAULT with SENSE_LOST while sensing is silent (code 5
 * SENSE_TIMEOUT) or failing checks (code 7 E2E_ERROR); OVERCURRENT outranks
 * everything (code 1). Golden bytes for RUNNING, code 0, FaultCount 3,
 * RxErrorCount 1: 01 00 03 00 01 00.
 */
static void test_heartbeat(void **state)
{
    (void)state;
    gen_io_t io;
    gen_t g;
    gen_setup(&io, &g, T0_us);
    gen_out_t out = { .state = ECBS_GEN_STATUS_STATE_STANDBY };
    struct can_frame f[8];
    ecbs_gen_heartbeat_t hb;

    tx_heartbeat(&io, &g, &out, T0_us, f, &hb);
    assert_int_equal(hb.state, ECBS_GEN_HEARTBEAT_STATE_INIT);

    rx(&io, ECBS_EBC_BRAKE_CMD_FRAME_ID, CMD_C0, 8, T0_us);
    rx(&io, ECBS_PLANT_GEN_SENSE_FRAME_ID, SENSE_C0, 8, T0_us);
    uint8_t bad[8];
    memcpy(bad, SENSE_C1_NEG, 8);
    bad[0] ^= 0xFF;
    rx(&io, ECBS_PLANT_GEN_SENSE_FRAME_ID, bad, 8, T0_us + 1000); /* two CRC errors in a row */
    rx(&io, ECBS_PLANT_GEN_SENSE_FRAME_ID, bad, 8, T0_us + 2000);
    g.fault_count = 3;
    int n = gen_io_tx(&io, &g, &out, T0_us + 100000, f, 8);
    const struct can_frame *p = find(f, n, ECBS_GEN_HEARTBEAT_FRAME_ID);
    assert_non_null(p);
    assert_int_equal(p->len, 6);
    const uint8_t golden[6] = { 0x01, 0x00, 0x03, 0x00, 0x02, 0x00 }; /* RxErrorCount 2 */
    assert_memory_equal(p->data, golden, 6);

    assert_int_equal(gen_io_heartbeat_fault_code(&io, GEN_FAULT_OVERVOLT),
                     ECBS_GEN_HEARTBEAT_FAULT_CODE_OVERVOLTAGE);
    out.faults = GEN_FAULT_OVERVOLT;
    tx_heartbeat(&io, &g, &out, T0_us + 200000, f, &hb);
    assert_int_equal(hb.state, ECBS_GEN_HEARTBEAT_STATE_DEGRADED);
    assert_int_equal(hb.fault_code, ECBS_GEN_HEARTBEAT_FAULT_CODE_OVERVOLTAGE);

    /* sensing is in RX_ERROR now (the bad frames) */
    assert_int_equal(gen_io_heartbeat_fault_code(&io, GEN_FAULT_SENSE_LOST),
                     ECBS_GEN_HEARTBEAT_FAULT_CODE_E2_E_ERROR);
    gen_in_t in;
    gen_io_inputs(&io, T0_us + 300000, &in); /* silent for 300 ms: timed out */
    assert_int_equal(gen_io_heartbeat_fault_code(&io, GEN_FAULT_SENSE_LOST | GEN_FAULT_CMD_LOST),
                     ECBS_GEN_HEARTBEAT_FAULT_CODE_SENSE_TIMEOUT);
    out.state = ECBS_GEN_STATUS_STATE_FAULT;
    out.faults = GEN_FAULT_SENSE_LOST;
    tx_heartbeat(&io, &g, &out, T0_us + 300000, f, &hb);
    assert_int_equal(hb.state, ECBS_GEN_HEARTBEAT_STATE_FAULT);
    assert_int_equal(gen_io_heartbeat_fault_code(&io, 0xFF), ECBS_GEN_HEARTBEAT_FAULT_CODE_OVERCURRENT);
    assert_int_equal(gen_io_heartbeat_fault_code(&io, 0), ECBS_GEN_HEARTBEAT_FAULT_CODE_NONE);
}

/*
 * Cases: GEN_Status.Faults carries the DBC's bits (its VAL_ table): each
 * logic cause maps to its bit, derating and cut both to OVERTEMP, an
 * implausible command to E2E_ERROR; a lost source that is silent reads its
 * *_TIMEOUT bit, one failing its checks E2E_ERROR. During the recovery hold
 * after a sensing loss the frame still says FAULT with SENSE_TIMEOUT set and
 * the heartbeat names SENSE_TIMEOUT (it said NONE before).
 */
static void test_status_fault_bits(void **state)
{
    (void)state;
    gen_io_t io;
    gen_t g;
    gen_setup(&io, &g, T0_us);

    assert_int_equal(gen_io_status_faults(&io, 0), ECBS_GEN_STATUS_FAULTS_NONE);
    assert_int_equal(gen_io_status_faults(&io, GEN_FAULT_OVERCURRENT), ECBS_GEN_STATUS_FAULTS_OVERCURRENT);
    assert_int_equal(gen_io_status_faults(&io, GEN_FAULT_OVERVOLT), ECBS_GEN_STATUS_FAULTS_OVERVOLTAGE);
    assert_int_equal(gen_io_status_faults(&io, GEN_FAULT_OVERTEMP), ECBS_GEN_STATUS_FAULTS_OVERTEMP);
    assert_int_equal(gen_io_status_faults(&io, GEN_FAULT_TEMP_CUT), ECBS_GEN_STATUS_FAULTS_OVERTEMP);
    assert_int_equal(gen_io_status_faults(&io, GEN_FAULT_CMD_LOST), ECBS_GEN_STATUS_FAULTS_CMD_TIMEOUT);
    assert_int_equal(gen_io_status_faults(&io, GEN_FAULT_CMD_INVALID), ECBS_GEN_STATUS_FAULTS_E2_E_ERROR);
    assert_int_equal(gen_io_status_faults(&io, GEN_FAULT_SENSE_LOST), ECBS_GEN_STATUS_FAULTS_SENSE_TIMEOUT);
    assert_int_equal(gen_io_status_faults(&io, GEN_FAULT_BMS_LOST), ECBS_GEN_STATUS_FAULTS_BMS_TIMEOUT);
    assert_int_equal(gen_io_status_faults(&io, 0xFF),
                     ECBS_GEN_STATUS_FAULTS_OVERCURRENT | ECBS_GEN_STATUS_FAULTS_OVERVOLTAGE |
                         ECBS_GEN_STATUS_FAULTS_OVERTEMP | ECBS_GEN_STATUS_FAULTS_CMD_TIMEOUT |
                         ECBS_GEN_STATUS_FAULTS_E2_E_ERROR | ECBS_GEN_STATUS_FAULTS_SENSE_TIMEOUT |
                         ECBS_GEN_STATUS_FAULTS_BMS_TIMEOUT);

    /* A good command, then two with a bad CRC (one is tolerated): the command source fails its checks. */
    rx_frame(&io, brake_cmd(ECBS_EBC_BRAKE_CMD_MODE_MEDIUM_BRAKING, 50.0, 0), T0_us);
    struct can_frame bad = brake_cmd(ECBS_EBC_BRAKE_CMD_MODE_MEDIUM_BRAKING, 50.0, 1);
    bad.data[0] ^= 0xFF;
    rx_frame(&io, bad, T0_us + 1000);
    gen_in_t in;
    gen_io_inputs(&io, T0_us + 1000, &in);
    assert_int_equal(in.cmd_rx, RX_OK);
    rx_frame(&io, bad, T0_us + 2000);
    gen_io_inputs(&io, T0_us + 2000, &in);
    assert_int_equal(in.cmd_rx, RX_ERROR);
    assert_int_equal(gen_io_status_faults(&io, GEN_FAULT_CMD_LOST), ECBS_GEN_STATUS_FAULTS_E2_E_ERROR);

    /* The hold after a sensing loss, through frames. */
    gen_setup(&io, &g, T0_us);
    gen_out_t out;
    struct can_frame f[8];
    uint64_t t = T0_us;
    uint8_t k = 0;
    g.cfg.startup_grace_ms = 0.0;    /* no start-up grace: sensing never received is lost */
    for (; k < 3; k++, t += 10000) { /* sensing lost from the start: FAULT */
        rx_frame(&io, brake_cmd(ECBS_EBC_BRAKE_CMD_MODE_MEDIUM_BRAKING, 50.0, k), t);
        rx_frame(&io, bms_limits(60.0, k), t);
        logic_tick(&io, &g, &in, &out, t, f);
    }
    rx_frame(&io, brake_cmd(ECBS_EBC_BRAKE_CMD_MODE_MEDIUM_BRAKING, 50.0, k), t);
    rx_frame(&io, gen_sense(0.0, k), t);
    rx_frame(&io, bms_limits(60.0, k), t);
    int n = logic_tick(&io, &g, &in, &out, t, f); /* sensing back: the hold begins */
    assert_int_equal(in.sense_rx, RX_OK);
    ecbs_gen_status_t st;
    assert_int_equal(ecbs_gen_status_unpack(&st, find(f, n, ECBS_GEN_STATUS_FRAME_ID)->data, 6), 0);
    assert_int_equal(st.state, ECBS_GEN_STATUS_STATE_FAULT);
    assert_int_equal(st.faults, ECBS_GEN_STATUS_FAULTS_SENSE_TIMEOUT);
    assert_int_equal(out.faults, 0);
    assert_int_equal(gen_io_heartbeat_fault_code(&io, out.held_faults),
                     ECBS_GEN_HEARTBEAT_FAULT_CODE_SENSE_TIMEOUT);
}

/*
 * Cases: frames -> inputs -> gen_step -> frames: a medium-braking request of
 * 89.1 N*m at 530 rpm with the BMS accepting 60 A gives PowerStageCmd
 * setpoints 0, 100, 178.2 A (slew 100 A per 10 ms), enable 1, Status State
 * REGENERATING; then the command stops: no CMD_LOST up to 20 ms after the
 * last one, CMD_LOST from 40 ms (the timeout is "more than 3 x 10 ms"), and
 * 50 ms after that (90 ms) the setpoint is 0 and the state STANDBY.
 */
static void test_frames_through_logic(void **state)
{
    (void)state;
    gen_io_t io;
    gen_t g;
    gen_in_t in;
    gen_out_t out;
    struct can_frame f[8];
    gen_setup(&io, &g, T0_us);

    const double expect[] = { 0.0, 100.0, 178.2 };
    uint64_t t = T0_us;
    for (int k = 0; k < 3; k++, t += 10000) {
        rx_frame(&io, brake_cmd(ECBS_EBC_BRAKE_CMD_MODE_MEDIUM_BRAKING, 89.1, (uint8_t)k), t);
        rx_frame(&io, gen_sense(0.0, (uint8_t)k), t);
        rx_frame(&io, bms_limits(60.0, (uint8_t)k), t);
        int n = logic_tick(&io, &g, &in, &out, t, f);
        ecbs_gen_power_stage_cmd_t ps;
        assert_int_equal(
            ecbs_gen_power_stage_cmd_unpack(&ps, find(f, n, ECBS_GEN_POWER_STAGE_CMD_FRAME_ID)->data, 4), 0);
        assert_float_equal(ecbs_gen_power_stage_cmd_phase_current_setpoint_decode(ps.phase_current_setpoint),
                           expect[k], 1e-9);
        assert_int_equal(ps.enable, 1);
        ecbs_gen_status_t st;
        assert_int_equal(ecbs_gen_status_unpack(&st, find(f, n, ECBS_GEN_STATUS_FRAME_ID)->data, 6), 0);
        assert_int_equal(st.state, ECBS_GEN_STATUS_STATE_REGENERATING);
    }

    /* Only sensing and BMS from now on; the last command was at t - 10 ms. */
    uint8_t k = 3;
    uint64_t last_cmd = t - 10000;
    for (; t <= last_cmd + 40000 + 50000; t += 10000, k = (uint8_t)((k + 1) % 15)) {
        rx_frame(&io, gen_sense(178.2, k), t);
        rx_frame(&io, bms_limits(60.0, k), t);
        logic_tick(&io, &g, &in, &out, t, f);
        if (t - last_cmd < 30000)
            assert_int_equal(out.faults & GEN_FAULT_CMD_LOST, 0);
        if (t - last_cmd > 30000)
            assert_true(out.faults & GEN_FAULT_CMD_LOST);
    }
    assert_float_equal(out.phase_current_setpoint_A, 0.0, 1e-9);
    assert_int_equal(out.state, ECBS_GEN_STATUS_STATE_STANDBY);
    assert_float_equal(out.torque_actual_Nm, 89.1, 1e-9); /* the plant's sensed 178.2 A, still */
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_rx_golden_frames),
        cmocka_unit_test(test_rx_signed_and_bad_crc),
        cmocka_unit_test(test_rx_timeout),
        cmocka_unit_test(test_rx_rejects),
        cmocka_unit_test(test_tx_golden_and_schedule),
        cmocka_unit_test(test_tx_clamps_decode_back),
        cmocka_unit_test(test_build_and_restart),
        cmocka_unit_test(test_heartbeat),
        cmocka_unit_test(test_frames_through_logic),
        cmocka_unit_test(test_status_fault_bits),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
