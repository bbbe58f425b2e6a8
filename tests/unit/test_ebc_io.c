/*
 * test_ebc_io.c - the EBC's I/O layer (nodes/ebc/ebc_io.c): golden frames in
 * -> inputs, outputs -> frames (golden bytes, then decoded back), E2E
 * refusals, timeouts, out-of-range signals, the cyclic and event schedule,
 * the lockstep sync and ack.
 *
 * Golden bytes were worked out by hand from dbc/ecbs.dbc's layouts (Intel
 * order, signal start bits and lengths), with byte 1's low nibble the alive
 * counter and byte 0 the CRC-8/SAE-J1850 (poly 0x1D, init 0xFF, xorout 0xFF)
 * over the data ID low byte, high byte, then bytes 1..DLC-1.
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
#include "nodes/ebc/ebc_io.h"
#include "test_util.h"

/* PLANT_RiderInput, Lever1 400 (40.0 %), Lever2 405 (40.5 %), Throttle 0, counters 0 and 1. */
static const uint8_t RIDER_C0[6] = { 0x18, 0x00, 0x90, 0x55, 0x06, 0x00 };
static const uint8_t RIDER_C1[6] = { 0x72, 0x01, 0x90, 0x55, 0x06, 0x00 };
/* Same message, counter 2, Lever1 raw 1023 (102.3 %: outside the DBC's 0..100), Lever2 400. */
static const uint8_t RIDER_C2_RANGE[6] = { 0x67, 0x02, 0xFF, 0x43, 0x06, 0x00 };
/* PLANT_WheelSpeed: front 3600 (36.00 km/h), rear 4000 (40.00), accel -3000 (-3.000 m/s^2), counter 0. */
static const uint8_t WHEEL_C0[8] = { 0xD6, 0x00, 0x10, 0x0E, 0xD0, 0x07, 0x12, 0x3D };
/* GEN_Status: State 2, TorqueActual 600 (30.00 N*m), TorqueAvailable 3000 (150.00), Faults 0, counter 0. */
static const uint8_t GEN_C0[6] = { 0x6D, 0x20, 0x58, 0x82, 0xBB, 0x00 };
/* GEN_BusStatus: BusVoltage 7200 (72.00 V), current and power 0, counter 0. */
static const uint8_t GENBUS_C0[8] = { 0xD1, 0x00, 0x20, 0x1C, 0x00, 0x00, 0x00, 0x00 };
/* BMS_Limits: ChargePack 1 (A), DischargePack 2, ChargeCurrentLimit 1000 (100.0 A), rest 0, counter 0. */
static const uint8_t BMS_C0[7] = { 0xE7, 0x90, 0xE8, 0x03, 0x00, 0x00, 0x00 };
/* Out of range: GEN_Status State 5 (0..3), BMS_Limits ChargePack 3 (0..2), wheel speed raw 30000 (300 km/h).
 */
static const uint8_t GEN_STATE5_C0[6] = { 0xDD, 0x50, 0x58, 0x82, 0xBB, 0x00 };
static const uint8_t BMS_PACK3_C0[7] = { 0xCF, 0xB0, 0xE8, 0x03, 0x00, 0x00, 0x00 };
static const uint8_t WHEEL_300_C0[8] = { 0x60, 0x00, 0x30, 0x75, 0xD0, 0x07, 0x00, 0x00 };
/* PLANT_Sync: TickPeriod 10 ms, Tick 1234, counter 0. */
static const uint8_t SYNC_C0[7] = { 0x76, 0x00, 0x0A, 0xD2, 0x04, 0x00, 0x00 };
/* EBC_BrakeCmd: Mode 3, RegenTorqueReq 891 (89.1), ForceTotal 540, ForceHydraulicReq 243, RegenShare 110
 * (0.55). */
static const uint8_t BRAKE_C0[8] = { 0x31, 0x30, 0x7B, 0xC3, 0x21, 0xE6, 0x81, 0x1B };
static const uint8_t BRAKE_C1[8] = { 0x6C, 0x31, 0x7B, 0xC3, 0x21, 0xE6, 0x81, 0x1B };
/* EBC_RearMotorLimit: RearMode 2 (CUTOFF), limits 0, counter 0. */
static const uint8_t REAR_C0[5] = { 0x5A, 0x20, 0x00, 0x00, 0x00 };

static void io_start(ebc_io_t *io)
{
    assert_int_equal(ebc_io_init(io, 0), 0);
}

/*
 * Cases: golden frames of all five inputs -> the decoded physical values and
 * RX_OK for each; a PLANT_RiderInput says "step now"; before any frame every
 * source is RX_TIMEOUT; a foreign id and an extended frame are counted as
 * foreign, nothing else changes.
 */
static void test_rx_golden(void **state)
{
    (void)state;
    ebc_io_t io;
    io_start(&io);
    assert_int_equal(io.in.rider_rx, RX_TIMEOUT);
    assert_int_equal(io.in.bms_rx, RX_TIMEOUT);

    struct can_frame f = mk_frame(0x100, RIDER_C0, 6);
    assert_int_equal(ebc_io_rx(&io, &f, 1000), EBC_IO_RX_RIDER);
    assert_int_equal(io.in.rider_rx, RX_OK);
    assert_float_equal(io.in.lever1_pct, 40.0, 1e-9);
    assert_float_equal(io.in.lever2_pct, 40.5, 1e-9);
    assert_float_equal(io.in.throttle_pct, 0.0, 0.0);

    f = mk_frame(0x110, WHEEL_C0, 8);
    assert_int_equal(ebc_io_rx(&io, &f, 1000), EBC_IO_RX_OTHER);
    assert_int_equal(io.in.wheel_rx, RX_OK);
    assert_float_equal(io.in.front_speed_kmh, 36.0, 1e-9);
    assert_float_equal(io.in.rear_speed_kmh, 40.0, 1e-9);
    assert_float_equal(io.in.accel_mps2, -3.0, 1e-9);

    f = mk_frame(0x0A0, GEN_C0, 6);
    assert_int_equal(ebc_io_rx(&io, &f, 1000), EBC_IO_RX_OTHER);
    assert_int_equal(io.in.gen_rx, RX_OK);
    assert_int_equal(io.in.gen_state, 2);
    assert_float_equal(io.in.gen_torque_actual_Nm, 30.0, 1e-9);
    assert_float_equal(io.in.gen_torque_available_Nm, 150.0, 1e-9);

    f = mk_frame(0x0A1, GENBUS_C0, 8);
    assert_int_equal(ebc_io_rx(&io, &f, 1000), EBC_IO_RX_OTHER);
    assert_int_equal(io.in.gen_bus_rx, RX_OK);
    assert_float_equal(io.in.gen_bus_voltage_V, 72.0, 1e-9);

    f = mk_frame(0x0B0, BMS_C0, 7);
    assert_int_equal(ebc_io_rx(&io, &f, 1000), EBC_IO_RX_OTHER);
    assert_int_equal(io.in.bms_rx, RX_OK);
    assert_int_equal(io.in.bms_charge_pack, 1);
    assert_float_equal(io.in.bms_charge_current_limit_A, 100.0, 1e-9);

    uint8_t junk[2] = { 1, 2 };
    f = mk_frame(0x555, junk, 2);
    assert_int_equal(ebc_io_rx(&io, &f, 1000), EBC_IO_RX_OTHER);
    f = mk_frame(0x100 | CAN_EFF_FLAG, RIDER_C1, 6);
    assert_int_equal(ebc_io_rx(&io, &f, 1000), EBC_IO_RX_OTHER);
    assert_int_equal(io.rx.foreign, 2);
    assert_int_equal(io.rx.rejected, 0);
    assert_int_equal(node_rx_errors(&io.rx), 0);
}

/*
 * Cases: E2E and length refusals - a flipped payload bit (CRC wrong) gives
 * -EBADMSG, the values stay, the status stays RX_OK (one isolated error is
 * tolerated) and the refusal counts towards RxErrorCount; the same counter
 * again (repeated), the second failure in a row, is refused and RX_ERROR; a short
 * frame gives -EINVAL; a timeout: nothing for 31 ms after the last good frame
 * (3 cycles of 10 ms) -> RX_TIMEOUT at the poll, and RxErrorCount counts the
 * timeout too.
 */
static void test_rx_refused_and_timeout(void **state)
{
    (void)state;
    ebc_io_t io;
    io_start(&io);

    struct can_frame f = mk_frame(0x100, RIDER_C0, 6);
    assert_int_equal(ebc_io_rx(&io, &f, 0), EBC_IO_RX_RIDER);
    uint8_t bad[6];
    memcpy(bad, RIDER_C1, 6);
    bad[2] ^= 0x01; /* Lever1 400 -> 401 without a new CRC */
    f = mk_frame(0x100, bad, 6);
    assert_int_equal(ebc_io_rx(&io, &f, 10000), -EBADMSG);
    assert_float_equal(io.in.lever1_pct, 40.0, 1e-9);
    assert_int_equal(io.in.rider_rx, RX_OK);
    assert_int_equal(io.rx.rejected, 1);
    assert_int_equal(node_rx_errors(&io.rx), 1);

    f = mk_frame(0x100, RIDER_C0, 6); /* counter 0 again: stale */
    assert_int_equal(ebc_io_rx(&io, &f, 10000), -EBADMSG);
    assert_int_equal(io.in.rider_rx, RX_ERROR);
    f = mk_frame(0x100, RIDER_C1, 5);
    assert_int_equal(ebc_io_rx(&io, &f, 10000), -EINVAL);
    assert_int_equal(io.rx.rejected, 3);

    io_start(&io);
    f = mk_frame(0x0B0, BMS_C0, 7);
    assert_int_equal(ebc_io_rx(&io, &f, 0), EBC_IO_RX_OTHER);
    ebc_io_poll(&io, 30000);
    assert_int_equal(io.in.bms_rx, RX_OK);
    ebc_io_poll(&io, 31000);
    assert_int_equal(io.in.bms_rx, RX_TIMEOUT);
    assert_int_equal(node_rx_errors(&io.rx), 1);
}

/*
 * Cases: a signal outside its DBC range (Lever1 raw 1023 = 102.3 %) is
 * accepted by E2E but counted as out_of_range and decoded to NaN, so the
 * logic refuses it: one step of ebc_step() on those inputs gives mode FAULT
 * with LEVER_MISMATCH.
 */
static void test_rx_out_of_range(void **state)
{
    (void)state;
    ebc_io_t io;
    io_start(&io);
    struct can_frame f = mk_frame(0x100, RIDER_C0, 6);
    assert_int_equal(ebc_io_rx(&io, &f, 0), EBC_IO_RX_RIDER);
    f = mk_frame(0x100, RIDER_C1, 6);
    assert_int_equal(ebc_io_rx(&io, &f, 10000), EBC_IO_RX_RIDER);
    f = mk_frame(0x100, RIDER_C2_RANGE, 6);
    assert_int_equal(ebc_io_rx(&io, &f, 20000), EBC_IO_RX_RIDER);
    assert_int_equal(io.rx.out_of_range, 1);
    assert_true(isnan(io.in.lever1_pct));
    assert_float_equal(io.in.lever2_pct, 40.0, 1e-9);

    ebc_cfg_t cfg;
    ebc_t s;
    ebc_out_t out;
    ebc_cfg_default(&cfg);
    ebc_init(&s, &cfg);
    ebc_step(&s, &io.in, 20000, &out);
    assert_int_equal(out.mode, ECBS_EBC_BRAKE_CMD_MODE_FAULT);
    assert_int_equal(out.fault_code, ECBS_EBC_HEARTBEAT_FAULT_CODE_LEVER_MISMATCH);
}

/*
 * Cases: the other sources' out-of-range signals - GEN_Status State 5 makes
 * both torques NaN (an unknown state is a lost generator), BMS_Limits
 * ChargePack 3 makes the charge limit NaN, a 300 km/h front wheel speed
 * (DBC range 0..250) NaN; each is counted once; the logic then reacts with
 * GEN_TIMEOUT / BMS_TIMEOUT / SENSOR_TIMEOUT (worked with the grace over, all
 * three latched: fault count 3, code SENSOR_TIMEOUT first by priority).
 */
static void test_rx_out_of_range_sources(void **state)
{
    (void)state;
    ebc_io_t io;
    io_start(&io);
    struct can_frame f = mk_frame(0x0A0, GEN_STATE5_C0, 6);
    assert_int_equal(ebc_io_rx(&io, &f, 0), EBC_IO_RX_OTHER);
    assert_true(isnan(io.in.gen_torque_actual_Nm));
    assert_true(isnan(io.in.gen_torque_available_Nm));
    f = mk_frame(0x0B0, BMS_PACK3_C0, 7);
    assert_int_equal(ebc_io_rx(&io, &f, 0), EBC_IO_RX_OTHER);
    assert_true(isnan(io.in.bms_charge_current_limit_A));
    f = mk_frame(0x110, WHEEL_300_C0, 8);
    assert_int_equal(ebc_io_rx(&io, &f, 0), EBC_IO_RX_OTHER);
    assert_true(isnan(io.in.front_speed_kmh));
    assert_float_equal(io.in.rear_speed_kmh, 40.0, 1e-9);
    assert_int_equal(io.rx.out_of_range, 3);
    assert_int_equal(io.in.gen_rx, RX_OK);

    f = mk_frame(0x100, RIDER_C0, 6);
    assert_int_equal(ebc_io_rx(&io, &f, 0), EBC_IO_RX_RIDER);
    ebc_cfg_t cfg;
    ebc_t s;
    ebc_out_t out;
    ebc_cfg_default(&cfg);
    ebc_init(&s, &cfg);
    ebc_step(&s, &io.in, 0, &out);
    assert_int_equal(out.fault_count, 3);
    assert_int_equal(out.fault_code, ECBS_EBC_HEARTBEAT_FAULT_CODE_SENSOR_TIMEOUT);
    assert_true(s.latch[ECBS_EBC_HEARTBEAT_FAULT_CODE_GEN_TIMEOUT].latched);
    assert_true(s.latch[ECBS_EBC_HEARTBEAT_FAULT_CODE_BMS_TIMEOUT].latched);
    assert_float_equal(out.regen_torque_req_Nm, 0.0, 0.0);
}

/*
 * Cases: outputs -> frames - EBC_BrakeCmd for MEDIUM, 89.1 N*m, 540 N, 243 N,
 * share 0.55 equals the golden bytes with counter 0, then counter 1 ten
 * milliseconds later; decoded back with the generated unpack it gives the
 * same physical values; EBC_RearMotorLimit before any output is CUTOFF with
 * 0 N*m (no traction permission yet); a too-large request is clamped to the
 * DBC range (250 N*m regen -> 200.0, -5 N -> 0).
 */
static void test_tx_golden_and_back(void **state)
{
    (void)state;
    ebc_io_t io;
    struct can_frame fr[4];
    io_start(&io);

    int n = ebc_io_tx(&io, 0, fr, 4);
    assert_int_equal(n, 3);
    assert_int_equal(fr[1].can_id, 0x081);
    assert_int_equal(fr[1].len, 5);
    assert_memory_equal(fr[1].data, REAR_C0, 5);

    ebc_out_t o;
    memset(&o, 0, sizeof(o));
    o.mode = ECBS_EBC_BRAKE_CMD_MODE_MEDIUM_BRAKING;
    o.regen_torque_req_Nm = 89.1;
    o.force_total_N = 540.0;
    o.force_hydraulic_req_N = 243.0;
    o.regen_share = 0.55;
    o.rear_mode = ECBS_EBC_REAR_MOTOR_LIMIT_REAR_MODE_CUTOFF;
    ebc_io_set_out(&io, &o);
    io_start(&io); /* fresh counters: the first brake command carries counter 0 */
    ebc_io_set_out(&io, &o);
    n = ebc_io_tx(&io, 0, fr, 4);
    assert_int_equal(n, 3);
    assert_int_equal(fr[0].can_id, 0x080);
    assert_int_equal(fr[0].len, 8);
    assert_memory_equal(fr[0].data, BRAKE_C0, 8);
    n = ebc_io_tx(&io, 10000, fr, 4);
    assert_int_equal(n, 2);
    assert_memory_equal(fr[0].data, BRAKE_C1, 8);

    ecbs_ebc_brake_cmd_t m;
    assert_int_equal(ecbs_ebc_brake_cmd_unpack(&m, fr[0].data, fr[0].len), 0);
    assert_int_equal(m.mode, 3);
    assert_float_equal(ecbs_ebc_brake_cmd_regen_torque_req_decode(m.regen_torque_req), 89.1, 1e-9);
    assert_float_equal(ecbs_ebc_brake_cmd_force_total_decode(m.force_total), 540.0, 1e-9);
    assert_float_equal(ecbs_ebc_brake_cmd_force_hydraulic_req_decode(m.force_hydraulic_req), 243.0, 1e-9);
    assert_float_equal(ecbs_ebc_brake_cmd_regen_share_decode(m.regen_share), 0.55, 1e-9);

    o.regen_torque_req_Nm = 250.0;
    o.force_hydraulic_req_N = -5.0;
    o.rear_mode = ECBS_EBC_REAR_MOTOR_LIMIT_REAR_MODE_REDUCED;
    o.rear_torque_limit_Nm = 125.0;
    ebc_io_set_out(&io, &o);
    n = ebc_io_tx(&io, 20000, fr, 4);
    assert_int_equal(n, 2);
    assert_int_equal(ecbs_ebc_brake_cmd_unpack(&m, fr[0].data, fr[0].len), 0);
    assert_float_equal(ecbs_ebc_brake_cmd_regen_torque_req_decode(m.regen_torque_req), 200.0, 1e-9);
    assert_int_equal(m.force_hydraulic_req, 0);
    ecbs_ebc_rear_motor_limit_t r;
    assert_int_equal(ecbs_ebc_rear_motor_limit_unpack(&r, fr[1].data, fr[1].len), 0);
    assert_int_equal(r.rear_mode, 1);
    assert_float_equal(ecbs_ebc_rear_motor_limit_rear_torque_limit_decode(r.rear_torque_limit), 125.0, 1e-9);
}

/*
 * Cases: the schedule - at 0 all three frames (brake, rear, heartbeat); at
 * 5 ms nothing; at 10 ms brake and rear; a lever event at 13 ms waits out
 * EBC_BrakeCmd's GenMsgDelayTime from the 10 ms send: the DBC says 5 ms, so
 * at 13 ms nothing (this case once sent at 13 ms, when the gap was the EBC's
 * own setting and the schedule kept none), at 10 ms + GenMsgDelayTime one
 * extra EBC_BrakeCmd (only it, counted early); one at 20 ms rides on the
 * cyclic send (counted merged); at 100 ms the heartbeat again, with State,
 * FaultCode, FaultCount and RxErrorCount from the outputs and the refusal
 * counters.
 */
static void test_tx_schedule_and_event(void **state)
{
    (void)state;
    ebc_io_t io;
    struct can_frame fr[4];
    io_start(&io);

    assert_int_equal(ebc_io_tx(&io, 0, fr, 4), 3);
    assert_int_equal(fr[2].can_id, 0x701);
    assert_int_equal(ebc_io_tx(&io, 5000, fr, 4), 0);
    assert_int_equal(ebc_io_tx(&io, 10000, fr, 4), 2);
    assert_int_equal(fr[0].can_id, 0x080);
    assert_int_equal(fr[1].can_id, 0x081);

    ebc_out_t o;
    memset(&o, 0, sizeof(o));
    o.mode = ECBS_EBC_BRAKE_CMD_MODE_LIGHT_BRAKING;
    o.brake_cmd_event = true;
    o.hb_state = ECBS_EBC_HEARTBEAT_STATE_DEGRADED;
    o.fault_code = ECBS_EBC_HEARTBEAT_FAULT_CODE_BMS_TIMEOUT;
    o.fault_count = 7;
    ebc_io_set_out(&io, &o);
    /* The case needs a gap of more than 3 ms and less than the 10 ms cycle, as the DBC's is. */
    assert_true(ECBS_EBC_BRAKE_CMD_DELAY_TIME_MS > 3 && ECBS_EBC_BRAKE_CMD_DELAY_TIME_MS < 10);
    assert_int_equal(ebc_io_tx(&io, 13000, fr, 4), 0);
    assert_int_equal(ebc_io_tx(&io, 10000 + ECBS_EBC_BRAKE_CMD_DELAY_TIME_MS * 1000u, fr, 4), 1);
    assert_int_equal(fr[0].can_id, 0x080);
    ecbs_ebc_brake_cmd_t m;
    assert_int_equal(ecbs_ebc_brake_cmd_unpack(&m, fr[0].data, fr[0].len), 0);
    assert_int_equal(m.mode, 2);
    assert_int_equal(tx_sched_slot(&io.tx.sched, ECBS_EBC_TX_EBC_BRAKE_CMD)->early, 1);

    /* An event at a due cyclic send rides on it: one frame, counted merged. */
    ebc_io_set_out(&io, &o);
    assert_int_equal(ebc_io_tx(&io, 20000, fr, 4), 2);
    assert_int_equal(tx_sched_slot(&io.tx.sched, ECBS_EBC_TX_EBC_BRAKE_CMD)->merged, 1);

    uint8_t bad[6] = { 0 };
    struct can_frame f = mk_frame(0x100, bad, 6); /* CRC wrong: one refusal */
    assert_true(ebc_io_rx(&io, &f, 14000) < 0);

    for (uint64_t t = 30000; t < 100000; t += 10000)
        assert_int_equal(ebc_io_tx(&io, t, fr, 4), 2);
    assert_int_equal(ebc_io_tx(&io, 100000, fr, 4), 3);
    assert_int_equal(fr[2].can_id, 0x701);
    ecbs_ebc_heartbeat_t hb;
    assert_int_equal(ecbs_ebc_heartbeat_unpack(&hb, fr[2].data, fr[2].len), 0);
    assert_int_equal(hb.state, 2);
    assert_int_equal(hb.fault_code, 3);
    assert_int_equal(hb.fault_count, 7);
    assert_int_equal(hb.rx_error_count, 1);
}

/*
 * Cases: the grid starts at the first send, not at 0: with a monotonic clock
 * at 5 s, the first call sends all three frames and counts nothing skipped or
 * late; 10 ms later brake and rear again.
 */
static void test_tx_grid_from_first_send(void **state)
{
    (void)state;
    ebc_io_t io;
    struct can_frame fr[4];
    io_start(&io);
    assert_int_equal(ebc_io_tx(&io, 5000000, fr, 4), 3);
    assert_int_equal(io.tx.sched.skipped, 0);
    assert_int_equal(io.tx.sched.late, 0);
    assert_int_equal(ebc_io_tx(&io, 5005000, fr, 4), 0);
    assert_int_equal(ebc_io_tx(&io, 5010000, fr, 4), 2);
    assert_int_equal(io.tx.sched.skipped, 0);
}

/*
 * Cases: PLANT_Sync is the node shell's (common/node_daemon decodes it and
 * sends the Ack): the I/O layer takes a golden one as not its own, counted
 * in foreign, with no change to the inputs.
 */
static void test_sync_is_the_shells(void **state)
{
    (void)state;
    ebc_io_t io;
    io_start(&io);
    struct can_frame f = mk_frame(0x010, SYNC_C0, 7);
    assert_int_equal(ebc_io_rx(&io, &f, 0), EBC_IO_RX_OTHER);
    assert_int_equal(io.rx.foreign, 1);
    assert_int_equal(io.rx.rejected, 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_rx_golden),
        cmocka_unit_test(test_sync_is_the_shells),
        cmocka_unit_test(test_rx_refused_and_timeout),
        cmocka_unit_test(test_rx_out_of_range),
        cmocka_unit_test(test_rx_out_of_range_sources),
        cmocka_unit_test(test_tx_golden_and_back),
        cmocka_unit_test(test_tx_schedule_and_event),
        cmocka_unit_test(test_tx_grid_from_first_send),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
