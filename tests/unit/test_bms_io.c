/*
 * test_bms_io.c - the BMS's I/O layer (nodes/bms/bms_io.c): golden frames in -> inputs, outputs -> frames
 * decoded back.
 *
 * Golden bytes were worked out by hand from the DBC layouts (Intel order, bit positions and scalings in
 * build/gen/ecbs_msgs.h) and the E2E rule (byte 0 = CRC-8/SAE-J1850 over data-ID low, data-ID high, bytes
 * 1..DLC-1; poly 0x1D, init and xorout 0xFF), with a separate throw-away script for the CRC; each vector's
 * derivation is in its comment.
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
#include "msg_io.h"
#include "nodes/bms/bms_io.h"
#include "test_util.h"

/*
 * PLANT_PackSense, pack A, counter 0: V 76.80 V (raw 7680 at bit 16), I -25.00 A (raw -500 -> 15-bit
 * 0x7E0C at bit 30), T 25.0 degC (raw (25+40)/0.5 = 130 at bit 45), feedback DISCHARGE_BUS (1 at bit 54);
 * as a little-endian word 0x50_5F83_1E00_0000 -> bytes 00 00 00 1E 83 5F 50, CRC over B0 01 00 00 1E 83 5F 50
 * -> 0xBD.
 */
static const uint8_t sense_a[7] = { 0xBD, 0x00, 0x00, 0x1E, 0x83, 0x5F, 0x50 };
/*
 * Pack B, counter 1: V 80.52 (raw 8052 = 0x1F74), I +12.35 A (raw 247), T 31.5 degC (raw 143), feedback
 * CHARGE_BUS (2): bytes 11 74 DF 3D E0 91 after the CRC 0xB4.
 */
static const uint8_t sense_b[7] = { 0xB4, 0x11, 0x74, 0xDF, 0x3D, 0xE0, 0x91 };
/* PLANT_Solar (plain): 5.00 A (raw 500, bits 0..10), 90.00 V (raw 9000, bits 11..24), TRACKING (1 at 25). */
static const uint8_t solar[4] = { 0xF4, 0x41, 0x19, 0x03 };

/*
 * Cases: before any frame every source is RX_TIMEOUT; the golden A frame gives pack A's values and
 * feedback with RX_OK while B is still RX_TIMEOUT; the golden B frame (counter 1) gives B's; the solar
 * frame gives 5 A / 90 V; foreign ids are counted and ignored.
 */
static void test_golden_in(void **state)
{
    (void)state;
    bms_io_t io;
    struct can_frame f;

    assert_int_equal(bms_io_init(&io, 0), 0);
    bms_io_poll(&io, 0);
    assert_int_equal(io.in.pack[0].rx, RX_TIMEOUT);
    assert_int_equal(io.in.pack[1].rx, RX_TIMEOUT);
    assert_int_equal(io.in.solar_rx, RX_TIMEOUT);

    f = mk_frame(ECBS_PLANT_PACK_SENSE_FRAME_ID, sense_a, 7);
    assert_int_equal(bms_io_rx(&io, &f, 1000), BMS_IO_RX_SENSE);
    assert_int_equal(io.in.pack[0].rx, RX_OK);
    assert_int_equal(io.in.pack[1].rx, RX_TIMEOUT);
    assert_true(fabs(io.in.pack[0].voltage_V - 76.80) < 1e-9);
    assert_true(fabs(io.in.pack[0].current_A + 25.00) < 1e-9);
    assert_true(fabs(io.in.pack[0].temperature_C - 25.0) < 1e-9);
    assert_int_equal(io.in.pack[0].switch_fb, ECBS_BMS_PACK_SWITCH_CMD_PACK_A_SWITCH_DISCHARGE_BUS);

    f = mk_frame(ECBS_PLANT_PACK_SENSE_FRAME_ID, sense_b, 7);
    assert_int_equal(bms_io_rx(&io, &f, 11000), BMS_IO_RX_SENSE);
    assert_int_equal(io.in.pack[1].rx, RX_OK);
    assert_true(fabs(io.in.pack[1].voltage_V - 80.52) < 1e-9);
    assert_true(fabs(io.in.pack[1].current_A - 12.35) < 1e-9);
    assert_true(fabs(io.in.pack[1].temperature_C - 31.5) < 1e-9);
    assert_int_equal(io.in.pack[1].switch_fb, ECBS_BMS_PACK_SWITCH_CMD_PACK_A_SWITCH_CHARGE_BUS);

    f = mk_frame(ECBS_PLANT_SOLAR_FRAME_ID, solar, 4);
    assert_int_equal(bms_io_rx(&io, &f, 12000), BMS_IO_RX_SENSE);
    assert_int_equal(io.in.solar_rx, RX_OK);
    assert_true(fabs(io.in.solar_current_A - 5.00) < 1e-9);
    assert_true(fabs(io.in.solar_voltage_V - 90.00) < 1e-9);

    f = mk_frame(0x123, solar, 4);
    assert_int_equal(bms_io_rx(&io, &f, 13000), BMS_IO_RX_OTHER);
    assert_int_equal(io.rx.foreign, 1);
    assert_int_equal(io.rx.rejected, 0);
}

/*
 * Cases: after the good golden A frame, the golden B frame with one payload bit flipped fails its CRC:
 * refused (-EBADMSG), counted, tolerated once (RX_OK), the second time in a row both packs RX_ERROR (the
 * frame is shared), B's values not taken, A's kept;
 * a wrong length is refused too.
 */
static void test_bad_frames(void **state)
{
    (void)state;
    bms_io_t io;
    uint8_t bad[7];
    struct can_frame f;

    assert_int_equal(bms_io_init(&io, 0), 0);
    f = mk_frame(ECBS_PLANT_PACK_SENSE_FRAME_ID, sense_a, 7);
    assert_int_equal(bms_io_rx(&io, &f, 1000), BMS_IO_RX_SENSE);
    memcpy(bad, sense_b, 7);
    bad[3] ^= 0x01;
    f = mk_frame(ECBS_PLANT_PACK_SENSE_FRAME_ID, bad, 7);
    assert_int_equal(bms_io_rx(&io, &f, 11000), -EBADMSG);
    assert_int_equal(io.rx.rejected, 1);
    assert_int_equal(io.in.pack[0].rx, RX_OK); /* one isolated error is tolerated */
    assert_int_equal(bms_io_rx(&io, &f, 21000), -EBADMSG);
    assert_int_equal(io.rx.rejected, 2);
    assert_int_equal(io.in.pack[0].rx, RX_ERROR);
    assert_int_equal(io.in.pack[1].rx, RX_ERROR);
    assert_true(isnan(io.in.pack[1].voltage_V));
    assert_true(fabs(io.in.pack[0].voltage_V - 76.80) < 1e-9);

    f = mk_frame(ECBS_PLANT_PACK_SENSE_FRAME_ID, sense_b, 6);
    assert_true(bms_io_rx(&io, &f, 31000) < 0);
    assert_int_equal(io.rx.rejected, 3);
    assert_true(node_rx_errors(&io.rx) >= 3);
}

/* A sender of PLANT_PackSense for the tests below (msg_io stamps counter and CRC). */
static struct can_frame sense_frame(msg_tx_t *tx, int pack, double v, double i, double t, int fb)
{
    ecbs_plant_pack_sense_t m;
    struct can_frame f;

    ecbs_plant_pack_sense_init(&m);
    m.pack = (uint8_t)pack;
    if (pack == 0) {
        m.pack_a_voltage = ecbs_plant_pack_sense_pack_a_voltage_encode(v);
        m.pack_a_current = ecbs_plant_pack_sense_pack_a_current_encode(i);
        m.pack_a_temperature = ecbs_plant_pack_sense_pack_a_temperature_encode(t);
        m.pack_a_switch_feedback = (uint8_t)fb;
    } else {
        m.pack_b_voltage = ecbs_plant_pack_sense_pack_b_voltage_encode(v);
        m.pack_b_current = ecbs_plant_pack_sense_pack_b_current_encode(i);
        m.pack_b_temperature = ecbs_plant_pack_sense_pack_b_temperature_encode(t);
        m.pack_b_switch_feedback = (uint8_t)fb;
    }
    assert_int_equal(msg_tx_frame(tx, &m, &f), 0);
    return f;
}

/*
 * Per-pack freshness. Cases: both packs alternating every 10 ms for 100 ms: both RX_OK; then only A's half
 * for 200 ms: the frame is healthy (E2E OK) but B goes RX_TIMEOUT once its half is older than 8 x 10 ms,
 * counted once; A stays RX_OK; B's half again -> B RX_OK. A raw temperature of 511 (215.5 degC, outside
 * -40..120) is counted as out of range and makes that pack's voltage NaN.
 */
static void test_pack_timeout_and_range(void **state)
{
    (void)state;
    bms_io_t io;
    msg_tx_t tx;
    struct can_frame f;
    uint64_t t = 0;

    assert_int_equal(bms_io_init(&io, 0), 0);
    assert_int_equal(msg_tx_init(&tx, ECBS_PLANT_PACK_SENSE_FRAME_ID), 0);
    for (int k = 0; k < 10; k++, t += 10000) {
        f = sense_frame(&tx, k % 2, 76.0, 0.0, 25.0, 0);
        assert_int_equal(bms_io_rx(&io, &f, t), BMS_IO_RX_SENSE);
    }
    bms_io_poll(&io, t);
    assert_int_equal(io.in.pack[0].rx, RX_OK);
    assert_int_equal(io.in.pack[1].rx, RX_OK);
    const uint64_t last_b = t - 10000;

    for (; t <= last_b + 200000; t += 10000) {
        f = sense_frame(&tx, 0, 76.0, 0.0, 25.0, 0);
        assert_int_equal(bms_io_rx(&io, &f, t), BMS_IO_RX_SENSE);
        bms_io_poll(&io, t);
        assert_int_equal(io.in.pack[0].rx, RX_OK);
        assert_int_equal(io.in.pack[1].rx, t - last_b > 80000 ? RX_TIMEOUT : RX_OK);
    }
    assert_int_equal(io.pack_timeouts, 1);
    f = sense_frame(&tx, 1, 77.0, 0.0, 25.0, 0);
    assert_int_equal(bms_io_rx(&io, &f, t), BMS_IO_RX_SENSE);
    assert_int_equal(io.in.pack[1].rx, RX_OK);
    assert_true(fabs(io.in.pack[1].voltage_V - 77.0) < 1e-9);

    ecbs_plant_pack_sense_t m;

    ecbs_plant_pack_sense_init(&m);
    m.pack = 1;
    m.pack_b_voltage = 7700;
    m.pack_b_temperature = 511;
    assert_int_equal(msg_tx_frame(&tx, &m, &f), 0);
    assert_int_equal(bms_io_rx(&io, &f, t + 10000), BMS_IO_RX_SENSE);
    assert_int_equal(io.rx.out_of_range, 1);
    assert_true(isnan(io.in.pack[1].voltage_V));
}

/* Cases: PLANT_Solar is plain: RX_OK after a frame, RX_TIMEOUT after 3 x 100 ms without one. */
static void test_solar_timeout(void **state)
{
    (void)state;
    bms_io_t io;
    struct can_frame f = mk_frame(ECBS_PLANT_SOLAR_FRAME_ID, solar, 4);

    assert_int_equal(bms_io_init(&io, 0), 0);
    assert_int_equal(bms_io_rx(&io, &f, 100000), BMS_IO_RX_SENSE);
    bms_io_poll(&io, 390000);
    assert_int_equal(io.in.solar_rx, RX_OK);
    bms_io_poll(&io, 410000);
    assert_int_equal(io.in.solar_rx, RX_TIMEOUT);
}

static void sample_out(bms_out_t *o)
{
    memset(o, 0, sizeof(*o));
    o->charge_current_limit_A = 52.3;
    o->discharge_current_limit_A = 150.0;
    o->charge_voltage_max_V = 84.0;
    o->charge_pack = 1;
    o->discharge_pack = 0;
    o->pack[0].switch_cmd = ECBS_BMS_PACK_SWITCH_CMD_PACK_A_SWITCH_DISCHARGE_BUS;
    o->pack[1].switch_cmd = ECBS_BMS_PACK_SWITCH_CMD_PACK_A_SWITCH_CHARGE_BUS;
    o->pack[0].voltage_V = 76.80;
    o->pack[0].current_A = -25.0;
    o->pack[0].soc_pct = 61.23;
    o->pack[0].temperature_C = 25.0;
    o->pack[0].faults = 0;
    o->pack[0].role = ECBS_BMS_PACK_STATUS_PACK_A_ROLE_DISCHARGING;
    o->pack[1].voltage_V = 80.52;
    o->pack[1].current_A = 12.35;
    o->pack[1].soc_pct = 80.0;
    o->pack[1].temperature_C = 31.5;
    o->pack[1].faults = BMS_F_OT | BMS_F_SENSE; /* SENSE does not fit the 6-bit field: dropped */
    o->pack[1].role = ECBS_BMS_PACK_STATUS_PACK_A_ROLE_ISOLATED;
    o->regen_Ah = 1.234;
    o->regen_Wh = 92.55;
    o->solar_Ah = 0.5;
    o->solar_Wh = 38.0;
    o->hb_state = ECBS_BMS_HEARTBEAT_STATE_DEGRADED;
    o->fault_code = ECBS_BMS_HEARTBEAT_FAULT_CODE_PACK_B_FAULT;
    o->fault_count = 3;
}

/*
 * Outputs -> frames. Cases at t = 0 (everything due):
 *  - BMS_PackSwitchCmd with A DISCHARGE_BUS, B CHARGE_BUS, counter 0 is exactly the golden 7D 90
 *    (byte 1 = counter | 1 << 4 | 2 << 6 = 0x90; CRC over B1 00 90 = 0x7D);
 *  - BMS_Limits is exactly 1A 60 0B C2 5D 90 06: ChargePack B (2 at bit 12), DischargePack A (1 at 14),
 *    52.3 A (raw 523 at bit 16), 150.0 A (raw 1500 at 28), 84.0 V (raw 840 at 41), not degraded;
 *  - a BMS_Limits receiver (E2E) accepts both the frame at t = 0 and the next one at 10 ms;
 *  - BMS_PackStatus pack A decodes back to 76.80 V, -25.00 A, 61.23 %, 25.0 degC, DISCHARGING; the next
 *    one (t = 50 ms) is pack B with faults 0x10 (OT; SENSE dropped), ISOLATED;
 *  - BMS_Energy regen 1.234 Ah / 92.55 Wh, then (500 ms) solar 0.5 Ah / 38.00 Wh;
 *  - BMS_Heartbeat DEGRADED, code 2, count 3;
 *  - cadence over one second: 100 Limits, 100 switch commands, 20 statuses, 2 energies, 10 heartbeats.
 */
static void test_out_frames(void **state)
{
    (void)state;
    bms_io_t io;
    bms_out_t o;
    struct can_frame fs[8];
    static const uint8_t golden_sw[2] = { 0x7D, 0x90 };
    static const uint8_t golden_limits[7] = { 0x1A, 0x60, 0x0B, 0xC2, 0x5D, 0x90, 0x06 };

    assert_int_equal(bms_io_init(&io, 0), 0);
    sample_out(&o);
    bms_io_set_out(&io, &o);
    const int n = bms_io_tx(&io, 0, fs, 8);

    assert_int_equal(n, 5);
    const struct can_frame *sw = find(fs, n, ECBS_BMS_PACK_SWITCH_CMD_FRAME_ID);
    const struct can_frame *lim = find(fs, n, ECBS_BMS_LIMITS_FRAME_ID);
    const struct can_frame *st = find(fs, n, ECBS_BMS_PACK_STATUS_FRAME_ID);
    const struct can_frame *en = find(fs, n, ECBS_BMS_ENERGY_FRAME_ID);
    const struct can_frame *hb = find(fs, n, ECBS_BMS_HEARTBEAT_FRAME_ID);

    assert_non_null(sw);
    assert_non_null(lim);
    assert_non_null(st);
    assert_non_null(en);
    assert_non_null(hb);
    assert_int_equal(sw->len, 2);
    assert_memory_equal(sw->data, golden_sw, 2);
    assert_int_equal(lim->len, 7);
    assert_memory_equal(lim->data, golden_limits, 7);

    msg_rx_t rx;
    ecbs_bms_limits_t lm;

    assert_int_equal(msg_rx_init(&rx, ECBS_BMS_LIMITS_FRAME_ID), 0);
    assert_int_equal(msg_rx_frame(&rx, lim, 0, &lm), 0);

    ecbs_bms_pack_status_t sm;

    assert_int_equal(ecbs_bms_pack_status_unpack(&sm, st->data, st->len), 0);
    assert_int_equal(sm.pack, 0);
    assert_true(fabs(ecbs_bms_pack_status_pack_a_voltage_decode(sm.pack_a_voltage) - 76.80) < 1e-9);
    assert_true(fabs(ecbs_bms_pack_status_pack_a_current_decode(sm.pack_a_current) + 25.0) < 1e-9);
    assert_true(fabs(ecbs_bms_pack_status_pack_a_soc_decode(sm.pack_a_soc) - 61.23) < 1e-9);
    assert_true(fabs(ecbs_bms_pack_status_pack_a_temperature_decode(sm.pack_a_temperature) - 25.0) < 1e-9);
    assert_int_equal(sm.pack_a_role, ECBS_BMS_PACK_STATUS_PACK_A_ROLE_DISCHARGING);
    assert_int_equal(sm.pack_a_switch, ECBS_BMS_PACK_STATUS_PACK_A_SWITCH_DISCHARGE_BUS);

    ecbs_bms_energy_t em;

    assert_int_equal(ecbs_bms_energy_unpack(&em, en->data, en->len), 0);
    assert_int_equal(em.source, ECBS_BMS_ENERGY_SOURCE_REGEN);
    assert_true(fabs(ecbs_bms_energy_regen_charge_decode(em.regen_charge) - 1.234) < 1e-9);
    assert_true(fabs(ecbs_bms_energy_regen_energy_decode(em.regen_energy) - 92.55) < 1e-9);

    ecbs_bms_heartbeat_t hm;

    assert_int_equal(ecbs_bms_heartbeat_unpack(&hm, hb->data, hb->len), 0);
    assert_int_equal(hm.state, ECBS_BMS_HEARTBEAT_STATE_DEGRADED);
    assert_int_equal(hm.fault_code, ECBS_BMS_HEARTBEAT_FAULT_CODE_PACK_B_FAULT);
    assert_int_equal(hm.fault_count, 3);

    /* One second of 10 ms ticks after t = 0. */
    int count[5] = { 0 };
    bool saw_b = false, saw_solar = false;

    for (uint64_t t = 10000; t <= 1000000; t += 10000) {
        const int k = bms_io_tx(&io, t, fs, 8);

        for (int i = 0; i < k; i++) {
            switch (fs[i].can_id) {
            case ECBS_BMS_LIMITS_FRAME_ID:
                count[0]++;
                if (t == 10000)
                    assert_int_equal(msg_rx_frame(&rx, &fs[i], t, &lm), 0); /* counter 1, CRC good */
                break;
            case ECBS_BMS_PACK_SWITCH_CMD_FRAME_ID:
                count[1]++;
                break;
            case ECBS_BMS_PACK_STATUS_FRAME_ID:
                count[2]++;
                if (t == 50000) {
                    assert_int_equal(ecbs_bms_pack_status_unpack(&sm, fs[i].data, fs[i].len), 0);
                    assert_int_equal(sm.pack, 1);
                    assert_int_equal(sm.pack_b_faults, BMS_F_OT);
                    assert_int_equal(sm.pack_b_role, ECBS_BMS_PACK_STATUS_PACK_B_ROLE_ISOLATED);
                    assert_true(fabs(ecbs_bms_pack_status_pack_b_soc_decode(sm.pack_b_soc) - 80.0) < 1e-9);
                    saw_b = true;
                }
                break;
            case ECBS_BMS_ENERGY_FRAME_ID:
                count[3]++;
                if (t == 500000) {
                    assert_int_equal(ecbs_bms_energy_unpack(&em, fs[i].data, fs[i].len), 0);
                    assert_int_equal(em.source, ECBS_BMS_ENERGY_SOURCE_SOLAR);
                    assert_true(fabs(ecbs_bms_energy_solar_charge_decode(em.solar_charge) - 0.5) < 1e-9);
                    assert_true(fabs(ecbs_bms_energy_solar_energy_decode(em.solar_energy) - 38.0) < 1e-9);
                    saw_solar = true;
                }
                break;
            case ECBS_BMS_HEARTBEAT_FRAME_ID:
                count[4]++;
                break;
            default:
                fail_msg("unexpected id 0x%x", fs[i].can_id);
            }
        }
    }
    assert_true(saw_b && saw_solar);
    assert_int_equal(count[0], 100);
    assert_int_equal(count[1], 100);
    assert_int_equal(count[2], 20);
    assert_int_equal(count[3], 2);
    assert_int_equal(count[4], 10);
}

/*
 * Clamping. Cases: NaN charge limit -> 0; a discharge limit of 900 A -> 500 A (range end); a voltage of
 * -5 V -> 0; BMS_NONE packs -> NONE; an unknown switch command -> OPEN.
 */
static void test_clamping(void **state)
{
    (void)state;
    bms_io_t io;
    bms_out_t o;
    struct can_frame fs[8];
    ecbs_bms_limits_t lm;
    ecbs_bms_pack_switch_cmd_t sm;
    ecbs_bms_pack_status_t st;

    assert_int_equal(bms_io_init(&io, 0), 0);
    sample_out(&o);
    o.charge_current_limit_A = NAN;
    o.discharge_current_limit_A = 900.0;
    o.charge_pack = o.discharge_pack = BMS_NONE;
    o.pack[0].switch_cmd = (bms_switch_t)7;
    o.pack[0].voltage_V = -5.0;
    bms_io_set_out(&io, &o);
    const int n = bms_io_tx(&io, 0, fs, 8);
    const struct can_frame *lim = find(fs, n, ECBS_BMS_LIMITS_FRAME_ID);
    const struct can_frame *sw = find(fs, n, ECBS_BMS_PACK_SWITCH_CMD_FRAME_ID);
    const struct can_frame *s = find(fs, n, ECBS_BMS_PACK_STATUS_FRAME_ID);

    assert_non_null(lim);
    assert_non_null(sw);
    assert_non_null(s);
    assert_int_equal(ecbs_bms_limits_unpack(&lm, lim->data, lim->len), 0);
    assert_int_equal(lm.charge_current_limit, 0);
    assert_true(fabs(ecbs_bms_limits_discharge_current_limit_decode(lm.discharge_current_limit) - 500.0) <
                1e-9);
    assert_int_equal(lm.charge_pack, ECBS_BMS_LIMITS_CHARGE_PACK_NONE);
    assert_int_equal(lm.discharge_pack, ECBS_BMS_LIMITS_DISCHARGE_PACK_NONE);
    assert_int_equal(ecbs_bms_pack_switch_cmd_unpack(&sm, sw->data, sw->len), 0);
    assert_int_equal(sm.pack_a_switch, ECBS_BMS_PACK_SWITCH_CMD_PACK_A_SWITCH_OPEN);
    assert_int_equal(ecbs_bms_pack_status_unpack(&st, s->data, s->len), 0);
    assert_int_equal(st.pack_a_voltage, 0);
}

/*
 * Cases: PLANT_Sync is the node shell's (common/node_daemon decodes it and sends the BMS_Ack): the I/O layer
 * takes one as not its own, counted in foreign. Pack B's switch and role signals have pack A's VAL_ tables
 * (bms.h uses pack A's enums for both packs).
 */
static void test_sync_is_the_shells(void **state)
{
    (void)state;
    bms_io_t io;
    struct can_frame f;
    msg_tx_t tx;
    ecbs_plant_sync_t m;

    assert_int_equal(bms_io_init(&io, 0), 0);
    assert_int_equal(msg_tx_init(&tx, ECBS_PLANT_SYNC_FRAME_ID), 0);
    ecbs_plant_sync_init(&m);
    m.tick = 42;
    m.tick_period = 10;
    assert_int_equal(msg_tx_frame(&tx, &m, &f), 0);
    assert_int_equal(bms_io_rx(&io, &f, 0), BMS_IO_RX_OTHER);
    assert_int_equal(io.rx.foreign, 1);

    assert_int_equal(ECBS_BMS_PACK_SWITCH_CMD_PACK_B_SWITCH_OPEN,
                     ECBS_BMS_PACK_SWITCH_CMD_PACK_A_SWITCH_OPEN);
    assert_int_equal(ECBS_BMS_PACK_SWITCH_CMD_PACK_B_SWITCH_DISCHARGE_BUS,
                     ECBS_BMS_PACK_SWITCH_CMD_PACK_A_SWITCH_DISCHARGE_BUS);
    assert_int_equal(ECBS_BMS_PACK_SWITCH_CMD_PACK_B_SWITCH_CHARGE_BUS,
                     ECBS_BMS_PACK_SWITCH_CMD_PACK_A_SWITCH_CHARGE_BUS);
    assert_int_equal(ECBS_BMS_PACK_STATUS_PACK_B_ROLE_STANDBY, ECBS_BMS_PACK_STATUS_PACK_A_ROLE_STANDBY);
    assert_int_equal(ECBS_BMS_PACK_STATUS_PACK_B_ROLE_DISCHARGING,
                     ECBS_BMS_PACK_STATUS_PACK_A_ROLE_DISCHARGING);
    assert_int_equal(ECBS_BMS_PACK_STATUS_PACK_B_ROLE_CHARGING, ECBS_BMS_PACK_STATUS_PACK_A_ROLE_CHARGING);
    assert_int_equal(ECBS_BMS_PACK_STATUS_PACK_B_ROLE_ISOLATED, ECBS_BMS_PACK_STATUS_PACK_A_ROLE_ISOLATED);
    assert_int_equal(ECBS_PLANT_PACK_SENSE_PACK_B_SWITCH_FEEDBACK_CHARGE_BUS,
                     ECBS_BMS_PACK_SWITCH_CMD_PACK_A_SWITCH_CHARGE_BUS);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_golden_in),
        cmocka_unit_test(test_bad_frames),
        cmocka_unit_test(test_pack_timeout_and_range),
        cmocka_unit_test(test_solar_timeout),
        cmocka_unit_test(test_out_frames),
        cmocka_unit_test(test_clamping),
        cmocka_unit_test(test_sync_is_the_shells),
    };

    return cmocka_run_group_tests(tests, NULL, NULL);
}
