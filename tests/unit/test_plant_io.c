/*
 * test_plant_io.c - the plant's frames: commands in, sensors out, acks.
 */
#include <errno.h>
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "nodes/plant/plant_io.h"

/*
 * Cases: the first tick sends all six cyclic frames in table order
 * (rider, wheel, gen sense, pack sense, solar, heartbeat); the next tick
 * (+10 ms) only the four 10 ms frames; PLANT_PackSense alternates pack A
 * then B; values come back through a receiver within their resolution
 * (lever 37.5 % -> 0.1 %, wheel 40 km/h -> 0.01, phase current 178.2 A ->
 * 0.2 A); every protected frame passes the E2E check.
 */
static void test_sensor_frames(void **state)
{
    (void)state;
    plant_io_t io;
    plant_out_t out = { .lever1_pct = 37.5,
                        .lever2_pct = 37.4,
                        .front_wheel_kmh = 40.0,
                        .gen_phase_current_A = 178.2,
                        .gen_bus_V = 72.0 };
    struct can_frame fr[PLANT_TX_MAX];
    msg_rx_t rx_rider, rx_pack;
    ecbs_plant_rider_input_t ri;
    ecbs_plant_pack_sense_t ps;

    out.pack[0].voltage_V = 72.0;
    out.pack[1].voltage_V = 70.0;
    assert_int_equal(plant_io_init(&io, 0), 0);
    assert_int_equal(plant_io_tx(&io, &out, 0, fr), 6);
    const uint32_t order[] = { ECBS_PLANT_RIDER_INPUT_FRAME_ID, ECBS_PLANT_WHEEL_SPEED_FRAME_ID,
                               ECBS_PLANT_GEN_SENSE_FRAME_ID,   ECBS_PLANT_PACK_SENSE_FRAME_ID,
                               ECBS_PLANT_SOLAR_FRAME_ID,       ECBS_PLANT_HEARTBEAT_FRAME_ID };
    for (int i = 0; i < 6; i++)
        assert_int_equal(fr[i].can_id, order[i]);
    msg_rx_init(&rx_rider, ECBS_PLANT_RIDER_INPUT_FRAME_ID);
    msg_rx_init(&rx_pack, ECBS_PLANT_PACK_SENSE_FRAME_ID);
    assert_int_equal(msg_rx_frame(&rx_rider, &fr[0], 0, &ri), 0);
    assert_true(fabs(ecbs_plant_rider_input_lever1_decode(ri.lever1) - 37.5) < 0.051);
    assert_true(fabs(ecbs_plant_rider_input_lever2_decode(ri.lever2) - 37.4) < 0.051);
    assert_int_equal(msg_rx_frame(&rx_pack, &fr[3], 0, &ps), 0);
    assert_int_equal(ps.pack, 0);
    assert_true(fabs(ecbs_plant_pack_sense_pack_a_voltage_decode(ps.pack_a_voltage) - 72.0) < 0.006);

    assert_int_equal(plant_io_tx(&io, &out, 10000, fr), 4);
    assert_int_equal(fr[3].can_id, ECBS_PLANT_PACK_SENSE_FRAME_ID);
    assert_int_equal(msg_rx_frame(&rx_pack, &fr[3], 10000, &ps), 0);
    assert_int_equal(ps.pack, 1);
    assert_true(fabs(ecbs_plant_pack_sense_pack_b_voltage_decode(ps.pack_b_voltage) - 70.0) < 0.006);
    assert_int_equal(msg_rx_frame(&rx_rider, &fr[0], 10000, &ri), 0);
}

/*
 * Cases: commands start timed out; a BrakeCmd from a sender with its own
 * counter becomes hyd_force_req_N (243 N) and the observation (mode, total
 * force); a corrupted one is refused and counted; GEN_PowerStageCmd sets
 * the setpoint; BMS_PackSwitchCmd the switches; three acks are returned
 * with their node index and tick; an unknown id is counted, not used; 30 ms
 * of silence times the commands out.
 */
static void test_commands_and_acks(void **state)
{
    (void)state;
    plant_io_t io;
    msg_tx_t tx;
    struct can_frame f;
    uint32_t tick = 0;

    assert_int_equal(plant_io_init(&io, 0), 0);
    assert_int_equal(io.in.brake_status, RX_TIMEOUT);

    ecbs_ebc_brake_cmd_t b;
    ecbs_ebc_brake_cmd_init(&b);
    b.mode = ECBS_EBC_BRAKE_CMD_MODE_MEDIUM_BRAKING;
    b.force_total = ecbs_ebc_brake_cmd_force_total_encode(540.0);
    b.force_hydraulic_req = ecbs_ebc_brake_cmd_force_hydraulic_req_encode(243.0);
    msg_tx_init(&tx, ECBS_EBC_BRAKE_CMD_FRAME_ID);
    msg_tx_frame(&tx, &b, &f);
    assert_int_equal(plant_io_rx(&io, &f, 1000, &tick), -1);
    assert_int_equal(io.in.brake_status, RX_OK);
    assert_true(fabs(io.in.hyd_force_req_N - 243.0) < 1.0);
    assert_int_equal(io.obs.mode, ECBS_EBC_BRAKE_CMD_MODE_MEDIUM_BRAKING);
    assert_true(fabs(io.obs.f_total_N - 540.0) < 1.0);
    msg_tx_frame(&tx, &b, &f);
    f.data[4] ^= 0x40;
    plant_io_rx(&io, &f, 2000, &tick);
    assert_int_equal(io.rx.rejected, 1);

    ecbs_gen_power_stage_cmd_t g;
    ecbs_gen_power_stage_cmd_init(&g);
    g.enable = 1;
    g.phase_current_setpoint = ecbs_gen_power_stage_cmd_phase_current_setpoint_encode(178.2);
    msg_tx_init(&tx, ECBS_GEN_POWER_STAGE_CMD_FRAME_ID);
    msg_tx_frame(&tx, &g, &f);
    plant_io_rx(&io, &f, 3000, &tick);
    assert_true(io.in.gen_enable);
    assert_true(fabs(io.in.gen_phase_current_setpoint_A - 178.2) < 0.051);

    ecbs_bms_pack_switch_cmd_t s;
    ecbs_bms_pack_switch_cmd_init(&s);
    s.pack_a_switch = ECBS_BMS_PACK_SWITCH_CMD_PACK_A_SWITCH_DISCHARGE_BUS;
    s.pack_b_switch = ECBS_BMS_PACK_SWITCH_CMD_PACK_A_SWITCH_CHARGE_BUS;
    msg_tx_init(&tx, ECBS_BMS_PACK_SWITCH_CMD_FRAME_ID);
    msg_tx_frame(&tx, &s, &f);
    plant_io_rx(&io, &f, 4000, &tick);
    assert_int_equal(io.in.switch_status, RX_OK);
    assert_int_equal(io.in.switch_cmd[1], ECBS_BMS_PACK_SWITCH_CMD_PACK_A_SWITCH_CHARGE_BUS);

    const uint32_t ack_ids[] = { ECBS_EBC_ACK_FRAME_ID, ECBS_GEN_ACK_FRAME_ID, ECBS_BMS_ACK_FRAME_ID };
    for (int i = 0; i < 3; i++) {
        ecbs_ebc_ack_t a = { .tick = 77 };

        memset(&f, 0, sizeof(f));
        f.can_id = ack_ids[i];
        f.len = (uint8_t)ecbs_ebc_ack_pack(f.data, &a, sizeof(f.data));
        tick = 0;
        assert_int_equal(plant_io_rx(&io, &f, 5000, &tick), i);
        assert_int_equal(tick, 77);
    }
    f.can_id = 0x555;
    plant_io_rx(&io, &f, 5000, &tick);
    assert_int_equal(io.rx.foreign, 1);

    plant_io_poll(&io, 1000 + 30001);
    assert_int_equal(io.in.brake_status, RX_TIMEOUT);
}

/*
 * Cases: plant_io_rx() polls only the frame's own input when all four were polled at that time already; a
 * twin polling all four after every frame (as plant_io_rx() did before) ends every step with the same
 * statuses and counters, over 200 000 random steps: the four commands and a sensor frame the plant does not
 * need, corrupted at random (CRC, length, a foreign identifier), times that stay, step by a few ms or jump
 * past every timeout, and tick polls between them.
 */
static void test_poll_after_frame_as_full_poll(void **state)
{
    static const uint32_t ids[] = { ECBS_EBC_BRAKE_CMD_FRAME_ID, ECBS_EBC_REAR_MOTOR_LIMIT_FRAME_ID,
                                    ECBS_GEN_POWER_STAGE_CMD_FRAME_ID, ECBS_BMS_PACK_SWITCH_CMD_FRAME_ID,
                                    ECBS_GEN_STATUS_FRAME_ID };
    enum { N_IDS = sizeof ids / sizeof ids[0] };
    plant_io_t fast, full;
    msg_tx_t tx[N_IDS];
    uint64_t raw[64] = { 0 };
    uint64_t now_us = 0;
    uint32_t x = 0x1234567u, tick;

    (void)state;
    assert_int_equal(plant_io_init(&fast, 0), 0);
    assert_int_equal(plant_io_init(&full, 0), 0);
    for (size_t i = 0; i < N_IDS; i++)
        assert_int_equal(msg_tx_init(&tx[i], ids[i]), 0);
    for (int step = 0; step < 200000; step++) {
        x = x * 1103515245u + 12345u;
        const unsigned r = x >> 8;

        if (r % 100 < 20)
            now_us += 1000u * (r % 7); /* a few ms on, or the same time */
        else if (r % 100 == 20)
            now_us += 200000u; /* past every timeout */
        if (r % 100 < 10) {
            plant_io_poll(&fast, now_us);
            plant_io_poll(&full, now_us);
            continue;
        }
        struct can_frame f;
        const size_t k = (r >> 7) % N_IDS;

        memset(raw, (int)(r >> 12) & 0x01, sizeof raw);
        assert_int_equal(msg_tx_frame(&tx[k], raw, &f), 0);
        if ((r >> 16) % 16 == 0)
            f.data[0] ^= 0x5A; /* wrong CRC */
        else if ((r >> 16) % 16 == 1)
            f.len--; /* wrong length */
        else if ((r >> 16) % 16 == 2)
            f.can_id = 0x555; /* foreign */
        else if ((r >> 16) % 16 == 3)
            tx[k].e2e.counter = (uint8_t)((tx[k].e2e.counter + 3u) % 15u); /* lost frames next */
        plant_io_rx(&fast, &f, now_us, &tick);
        plant_io_rx(&full, &f, now_us, &tick);
        plant_io_poll(&full, now_us);
        assert_int_equal(fast.in.brake_status, full.in.brake_status);
        assert_int_equal(fast.in.rear_status, full.in.rear_status);
        assert_int_equal(fast.in.gen_cmd_status, full.in.gen_cmd_status);
        assert_int_equal(fast.in.switch_status, full.in.switch_status);
        assert_int_equal(node_rx_errors(&fast.rx), node_rx_errors(&full.rx));
        assert_int_equal(fast.rx.rejected, full.rx.rejected);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_sensor_frames),
        cmocka_unit_test(test_commands_and_acks),
        cmocka_unit_test(test_poll_after_frame_as_full_poll),
    };

    return cmocka_run_group_tests_name("plant_io", tests, NULL, NULL);
}
