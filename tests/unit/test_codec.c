/*
 * test_codec.c - the C that dbc2c generates: build/gen/ecbs_msgs.c (from
 * dbc/ecbs.dbc, in libecbs.a) and build/gen/tl_msgs.c (from
 * tests/dbc/test_layouts.dbc: Motorola, signed, 64-bit, multiplexed, extended).
 *
 * Golden byte vectors are worked out by hand from the bit layout (the work is
 * in each comment); the generic tests walk the generated signal table, and
 * the cross-check compares the generated code with the run-time parser
 * (common/dbc_codec.c), an independent implementation of the same bit numbering.
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "dbc.h"
#include "ecbs_msgs.h"
#include "tl_msgs.h"

/* A deterministic generator (xorshift64), so failures reproduce. */
static uint64_t rng_state = 0x9E3779B97F4A7C15ull;

static uint64_t rng(void)
{
    rng_state ^= rng_state << 13;
    rng_state ^= rng_state >> 7;
    rng_state ^= rng_state << 17;
    return rng_state;
}

/* Field access through the generated table: the value sign-extended to 64 bits. */
static uint64_t field_get(const void *msg, uint8_t size, bool is_signed, size_t offset)
{
    const unsigned char *p = (const unsigned char *)msg + offset;
    switch (size) {
    case 1: {
        uint8_t v;
        memcpy(&v, p, 1);
        return is_signed ? (uint64_t)(int64_t)(int8_t)v : v;
    }
    case 2: {
        uint16_t v;
        memcpy(&v, p, 2);
        return is_signed ? (uint64_t)(int64_t)(int16_t)v : v;
    }
    case 4: {
        uint32_t v;
        memcpy(&v, p, 4);
        return is_signed ? (uint64_t)(int64_t)(int32_t)v : v;
    }
    default: {
        uint64_t v;
        memcpy(&v, p, 8);
        return v;
    }
    }
}

static void field_set(void *msg, uint8_t size, size_t offset, uint64_t v)
{
    unsigned char *p = (unsigned char *)msg + offset;
    uint8_t v8 = (uint8_t)v;
    uint16_t v16 = (uint16_t)v;
    uint32_t v32 = (uint32_t)v;
    switch (size) {
    case 1:
        memcpy(p, &v8, 1);
        break;
    case 2:
        memcpy(p, &v16, 2);
        break;
    case 4:
        memcpy(p, &v32, 4);
        break;
    default:
        memcpy(p, &v, 8);
        break;
    }
}

/* The raw range of a signal, from its length and sign only. */
static void raw_limits(uint16_t length, bool is_signed, int64_t *lo, uint64_t *hi)
{
    if (is_signed) {
        *lo = length == 64 ? INT64_MIN : -((int64_t)1 << (length - 1));
        *hi = length == 64 ? (uint64_t)INT64_MAX : ((uint64_t)1 << (length - 1)) - 1u;
    } else {
        *lo = 0;
        *hi = length == 64 ? UINT64_MAX : ((uint64_t)1 << length) - 1u;
    }
}

/* Both modules' info structs have identical layouts (same generator), but are distinct types: copy out. */
typedef struct {
    uint8_t length;
    size_t struct_size;
    int (*pack)(uint8_t *dst_p, const void *src_p, size_t size);
    int (*unpack)(void *dst_p, const uint8_t *src_p, size_t size);
    int (*pack8)(uint8_t dst_p[static 8], const void *src_p);
    int (*unpack8)(void *dst_p, const uint8_t src_p[static 8]);
    size_t first_signal, signal_count;
    uint32_t frame_id;
    bool is_extended;
    const char *name;
} msg_view_t;

typedef struct {
    const char *name;
    size_t msg_index, field_offset;
    uint8_t field_size;
    bool is_signed;
    uint16_t length;
    double factor, offset, minimum, maximum;
    int mux;
    uint32_t mux_value;
    uint64_t (*encode)(double value);
    double (*decode)(uint64_t raw);
    bool (*is_in_range)(uint64_t raw);
} sig_view_t;

#define VIEW_MSG(dst, src)                         \
    do {                                           \
        (dst)->length = (src)->length;             \
        (dst)->struct_size = (src)->struct_size;   \
        (dst)->pack = (src)->pack;                 \
        (dst)->unpack = (src)->unpack;             \
        (dst)->pack8 = (src)->pack8;               \
        (dst)->unpack8 = (src)->unpack8;           \
        (dst)->first_signal = (src)->first_signal; \
        (dst)->signal_count = (src)->signal_count; \
        (dst)->frame_id = (src)->frame_id;         \
        (dst)->is_extended = (src)->is_extended;   \
        (dst)->name = (src)->name;                 \
    } while (0)

#define VIEW_SIG(dst, src)                         \
    do {                                           \
        (dst)->name = (src)->name;                 \
        (dst)->msg_index = (src)->msg_index;       \
        (dst)->field_offset = (src)->field_offset; \
        (dst)->field_size = (src)->field_size;     \
        (dst)->is_signed = (src)->is_signed;       \
        (dst)->length = (src)->length;             \
        (dst)->factor = (src)->factor;             \
        (dst)->offset = (src)->offset;             \
        (dst)->minimum = (src)->minimum;           \
        (dst)->maximum = (src)->maximum;           \
        (dst)->mux = (src)->mux;                   \
        (dst)->mux_value = (src)->mux_value;       \
        (dst)->encode = (src)->encode;             \
        (dst)->decode = (src)->decode;             \
        (dst)->is_in_range = (src)->is_in_range;   \
    } while (0)

static void get_msg(bool tl, size_t i, msg_view_t *v)
{
    if (tl)
        VIEW_MSG(v, &tl_msg_table[i]);
    else
        VIEW_MSG(v, &ecbs_msg_table[i]);
}

static void get_sig(bool tl, size_t i, sig_view_t *v)
{
    if (tl)
        VIEW_SIG(v, &tl_sig_table[i]);
    else
        VIEW_SIG(v, &ecbs_sig_table[i]);
}

/* The multiplexor of message m, or -1. */
static long multiplexor_of(bool tl, const msg_view_t *m)
{
    for (size_t j = 0; j < m->signal_count; j++) {
        sig_view_t s;
        get_sig(tl, m->first_signal + j, &s);
        if (s.mux == 1)
            return (long)(m->first_signal + j);
    }
    return -1;
}

/* Packs a struct holding only `raw` in signal s (and its mux value), unpacks it, and reads the field back. */
static uint64_t roundtrip(bool tl, const sig_view_t *s, uint64_t raw)
{
    msg_view_t m;
    get_msg(tl, s->msg_index, &m);
    unsigned char a[256], b[256];
    uint8_t frame[8] = { 0 };
    assert_true(m.struct_size <= sizeof(a));
    memset(a, 0, sizeof(a));
    memset(b, 0xA5, sizeof(b));
    if (s->mux == 2) {
        sig_view_t mx;
        get_sig(tl, (size_t)multiplexor_of(tl, &m), &mx);
        field_set(a, mx.field_size, mx.field_offset, s->mux_value);
    }
    field_set(a, s->field_size, s->field_offset, raw);
    if (m.pack(frame, a, sizeof(frame)) != (int)m.length)
        fail_msg("%s.%s: pack failed", m.name, s->name);
    if (m.unpack(b, frame, m.length) != 0)
        fail_msg("%s.%s: unpack failed", m.name, s->name);
    return field_get(b, s->field_size, s->is_signed, s->field_offset);
}

/*
 * Every signal of every message, both modules. Cases: the physical minimum
 * and maximum encode to raw values that are in range, survive pack/unpack and
 * decode back within half a step; the raw extremes of the bit length survive
 * pack/unpack unchanged; 40 random raw values do too; encode clamps far
 * outside values to the raw extremes; a value one step past the physical
 * maximum is out of range when it is still a representable raw value.
 */
static void check_module_signals(bool tl)
{
    size_t count = tl ? tl_sig_count : ecbs_sig_count;
    size_t checked = 0;
    for (size_t i = 0; i < count; i++) {
        sig_view_t s;
        get_sig(tl, i, &s);
        int64_t lo;
        uint64_t hi;
        raw_limits(s.length, s.is_signed, &lo, &hi);
        uint64_t ulo = (uint64_t)lo;
        double step = fabs(s.factor);
        bool has_range = !(s.minimum == 0.0 && s.maximum == 0.0);
        if (has_range) {
            const double ends[2] = { s.minimum, s.maximum };
            for (int e = 0; e < 2; e++) {
                uint64_t raw = s.encode(ends[e]);
                if (!s.is_in_range(raw))
                    fail_msg("%s: encode(%g) = %llu is not in range", s.name, ends[e],
                             (unsigned long long)raw);
                uint64_t back = roundtrip(tl, &s, raw);
                assert_int_equal(back, raw);
                double phys = s.decode(back);
                if (fabs(phys - ends[e]) > step / 2 + 1e-9 * fabs(ends[e]))
                    fail_msg("%s: %g decodes back as %g", s.name, ends[e], phys);
            }
            /* One step past the maximum, if the raw field can still hold it. */
            uint64_t past = s.encode(s.maximum + step);
            bool representable =
                s.is_signed ? (int64_t)past > (int64_t)s.encode(s.maximum) : past > s.encode(s.maximum);
            if (representable)
                assert_false(s.is_in_range(past));
        }
        if (s.mux == 1) {
            /* A multiplexor packs only the values its message defines: try each one. */
            msg_view_t m;
            get_msg(tl, s.msg_index, &m);
            for (size_t j = 0; j < m.signal_count; j++) {
                sig_view_t o;
                get_sig(tl, m.first_signal + j, &o);
                if (o.mux == 2)
                    assert_int_equal(roundtrip(tl, &s, o.mux_value), o.mux_value);
            }
            checked++;
            continue;
        }
        assert_int_equal(roundtrip(tl, &s, ulo), ulo);
        assert_int_equal(roundtrip(tl, &s, hi), hi);
        for (int r = 0; r < 40; r++) {
            uint64_t raw = rng();
            if (s.length < 64) {
                raw &= ((uint64_t)1 << s.length) - 1u;
                if (s.is_signed && (raw >> (s.length - 1)) & 1u)
                    raw |= ~(((uint64_t)1 << s.length) - 1u); /* sign-extend, as the struct holds it */
            }
            assert_int_equal(roundtrip(tl, &s, raw), raw);
        }
        /* Clamping: 1e30 steps past either end. */
        assert_int_equal(s.encode(s.offset + 1e30 * s.factor), hi);
        assert_int_equal(s.encode(s.offset - 1e30 * s.factor), ulo);
        assert_int_equal(s.encode(NAN), 0);
        checked++;
    }
    assert_int_equal(checked, count);
}

static void test_ecbs_signals_roundtrip(void **state)
{
    (void)state;
    assert_true(ecbs_sig_count > 100);
    check_module_signals(false);
}

static void test_tl_signals_roundtrip(void **state)
{
    (void)state;
    check_module_signals(true);
}

/*
 * EBC_BrakeCmd golden vector, by hand (Intel):
 *   CRC 0xA7 -> byte 0. Counter 5 (bits 8..11), Mode 4 (bits 12..15) -> byte 1 = 0x45
 *   RegenTorqueReq 123.4 Nm / 0.1 = 1234 = 0x4D2 at 16|12 -> byte 2 = D2, byte 3 bits 0..3 = 4
 *   ForceTotal 4000 = 0xFA0 at 28|13: bits 0..3 = 0 -> byte 3 high nibble 0;
 *       bits 4..11 = 0xFA -> byte 4; bit 12 = 0 -> byte 5 bit 0
 *   ForceHydraulicReq 2500 = 0x9C4 at 41|13: bits 0..6 = 0x44 -> byte 5 bits 1..7 = 0x88;
 *       bits 7..12 = 2500 >> 7 = 19 = 0x13 -> byte 6 bits 0..5
 *   RegenShare 0.375 / 0.005 = 75 = 0x4B at 54|8: bits 0..1 = 3 -> byte 6 bits 6..7 = 0xC0;
 *       bits 2..7 = 75 >> 2 = 18 = 0x12 -> byte 7
 * frame A7 45 D2 04 FA 88 D3 12.
 */
static void test_golden_brake_cmd(void **state)
{
    (void)state;
    const uint8_t want[8] = { 0xA7, 0x45, 0xD2, 0x04, 0xFA, 0x88, 0xD3, 0x12 };
    ecbs_ebc_brake_cmd_t m;
    ecbs_ebc_brake_cmd_init(&m);
    m.crc = 0xA7;
    m.counter = 5;
    m.mode = ECBS_EBC_BRAKE_CMD_MODE_EMERGENCY_BRAKING;
    m.regen_torque_req = ecbs_ebc_brake_cmd_regen_torque_req_encode(123.4);
    m.force_total = ecbs_ebc_brake_cmd_force_total_encode(4000);
    m.force_hydraulic_req = ecbs_ebc_brake_cmd_force_hydraulic_req_encode(2500);
    m.regen_share = ecbs_ebc_brake_cmd_regen_share_encode(0.375);
    assert_int_equal(m.regen_torque_req, 1234);
    assert_int_equal(m.regen_share, 75);
    uint8_t frame[8];
    assert_int_equal(ecbs_ebc_brake_cmd_pack(frame, &m, sizeof(frame)), ECBS_EBC_BRAKE_CMD_LENGTH);
    assert_memory_equal(frame, want, 8);
    ecbs_ebc_brake_cmd_t back;
    assert_int_equal(ecbs_ebc_brake_cmd_unpack(&back, want, 8), 0);
    assert_int_equal(back.crc, 0xA7);
    assert_int_equal(back.counter, 5);
    assert_int_equal(back.mode, 4);
    assert_int_equal(back.regen_torque_req, 1234);
    assert_int_equal(back.force_total, 4000);
    assert_int_equal(back.force_hydraulic_req, 2500);
    assert_int_equal(back.regen_share, 75);
    assert_float_equal(ecbs_ebc_brake_cmd_regen_torque_req_decode(back.regen_torque_req), 123.4, 1e-9);
    assert_int_equal(ECBS_EBC_BRAKE_CMD_FRAME_ID, 0x080);
    assert_int_equal(ECBS_EBC_BRAKE_CMD_CYCLE_TIME_MS, 10);
    assert_int_equal(ECBS_EBC_BRAKE_CMD_E2E_DATA_ID, 0x0080);
    /* Short frames and buffers are refused. */
    assert_int_equal(ecbs_ebc_brake_cmd_unpack(&back, want, 7), -EINVAL);
    assert_int_equal(ecbs_ebc_brake_cmd_pack(frame, &m, 7), -EINVAL);
    assert_int_equal(ecbs_ebc_brake_cmd_pack(NULL, &m, 8), -EINVAL);
    assert_int_equal(ecbs_ebc_brake_cmd_unpack(NULL, want, 8), -EINVAL);
}

/*
 * GEN_BusStatus golden vector, by hand (Intel, a signed field):
 *   CRC 0, Counter 14 -> bytes 00 0E
 *   BusVoltage 48.00 V / 0.01 = 4800 = 0x12C0 at 16|14 -> byte 2 = C0, byte 3 bits 0..5 = 0x12
 *   BusCurrent -12.34 A / 0.01 = -1234 -> 16-bit 0x10000 - 1234 = 0xFB2E at 30|16:
 *       bits 0..1 = 2 -> byte 3 bits 6..7 = 0x80 (byte 3 = 0x92);
 *       bits 2..9 = (0xFB2E >> 2) & 0xFF = 0xCB -> byte 4; bits 10..15 = 0x3E -> byte 5 bits 0..5
 *   Power 592 W = 0x250 at 46|15: bits 0..1 = 0 -> byte 5 bits 6..7; bits 2..9 = 0x94 -> byte 6;
 *       bits 10..14 = 0 -> byte 7
 * frame 00 0E C0 92 CB 3E 94 00.
 */
static void test_golden_bus_status(void **state)
{
    (void)state;
    const uint8_t want[8] = { 0x00, 0x0E, 0xC0, 0x92, 0xCB, 0x3E, 0x94, 0x00 };
    ecbs_gen_bus_status_t m = { 0 };
    m.counter = 14;
    m.bus_voltage = ecbs_gen_bus_status_bus_voltage_encode(48.0);
    m.bus_current = ecbs_gen_bus_status_bus_current_encode(-12.34);
    m.power = ecbs_gen_bus_status_power_encode(592);
    assert_int_equal(m.bus_current, -1234);
    uint8_t frame[8];
    assert_int_equal(ecbs_gen_bus_status_pack(frame, &m, 8), 8);
    assert_memory_equal(frame, want, 8);
    ecbs_gen_bus_status_t back;
    assert_int_equal(ecbs_gen_bus_status_unpack(&back, want, 8), 0);
    assert_int_equal(back.bus_current, -1234);
    assert_float_equal(ecbs_gen_bus_status_bus_current_decode(back.bus_current), -12.34, 1e-9);
    assert_true(ecbs_gen_bus_status_bus_current_is_in_range(back.bus_current));
    assert_false(ecbs_gen_bus_status_bus_current_is_in_range(-30001)); /* -300.01 A */
    assert_true(ecbs_gen_bus_status_bus_current_is_in_range(-30000));
}

/*
 * PLANT_PackSense golden vector for pack B, by hand (multiplexed):
 *   CRC 0x11; Counter 3, Pack 1 at 12|2 -> byte 1 = 0x03 | 0x10 = 0x13
 *   PackB_Voltage 51.2 V -> 5120 = 0x1400 at 16|14 -> byte 2 = 00, byte 3 bits 0..5 = 0x14
 *   PackB_Current -100 A / 0.05 = -2000 -> 15-bit 0x8000 - 2000 = 0x7830 at 30|15:
 *       bits 0..1 = 0 -> byte 3 bits 6..7; bits 2..9 = 0x0C -> byte 4; bits 10..14 = 0x1E -> byte 5 bits 0..4
 *   PackB_Temperature 25 degC -> (25 + 40) / 0.5 = 130 = 0x82 at 45|9: bits 0..2 = 2 -> byte 5 bits 5..7
 *       = 0x40 (byte 5 = 0x5E); bits 3..8 = 0x10 -> byte 6 bits 0..5
 *   PackB_SwitchFeedback CHARGE_BUS = 2 at 54|2 -> byte 6 bits 6..7 = 0x80 (byte 6 = 0x90)
 * frame 11 13 00 14 0C 5E 90. Pack A's fields are not packed for Pack = 1 and
 * unpack leaves them 0; Pack = 2 is not a multiplexor value (-EINVAL both ways).
 */
static void test_golden_pack_sense(void **state)
{
    (void)state;
    const uint8_t want[7] = { 0x11, 0x13, 0x00, 0x14, 0x0C, 0x5E, 0x90 };
    ecbs_plant_pack_sense_t m = { 0 };
    m.crc = 0x11;
    m.counter = 3;
    m.pack = ECBS_PLANT_PACK_SENSE_PACK_B;
    m.pack_b_voltage = ecbs_plant_pack_sense_pack_b_voltage_encode(51.2);
    m.pack_b_current = ecbs_plant_pack_sense_pack_b_current_encode(-100);
    m.pack_b_temperature = ecbs_plant_pack_sense_pack_b_temperature_encode(25);
    m.pack_b_switch_feedback = ECBS_PLANT_PACK_SENSE_PACK_B_SWITCH_FEEDBACK_CHARGE_BUS;
    m.pack_a_voltage = 0x3FFF; /* inactive for Pack = 1: must not reach the frame */
    uint8_t frame[8] = { 0 };
    frame[7] = 0x77;
    assert_int_equal(ecbs_plant_pack_sense_pack(frame, &m, sizeof(frame)), 7);
    assert_memory_equal(frame, want, 7);
    assert_int_equal(frame[7], 0x77); /* beyond the DLC: untouched */
    ecbs_plant_pack_sense_t back;
    assert_int_equal(ecbs_plant_pack_sense_unpack(&back, want, 7), 0);
    assert_int_equal(back.pack, 1);
    assert_int_equal(back.pack_b_current, -2000);
    assert_int_equal(back.pack_b_temperature, 130);
    assert_int_equal(back.pack_a_voltage, 0);
    assert_float_equal(ecbs_plant_pack_sense_pack_b_temperature_decode(130), 25.0, 1e-9);
    m.pack = 2;
    assert_int_equal(ecbs_plant_pack_sense_pack(frame, &m, 8), -EINVAL);
    uint8_t bad[7];
    memcpy(bad, want, 7);
    bad[1] = 0x23; /* Pack = 2 */
    assert_int_equal(ecbs_plant_pack_sense_unpack(&back, bad, 7), -EINVAL);
}

/*
 * Three more ecbs golden vectors, by hand (Intel):
 * PLANT_Sync: CRC 3C, Counter 9 -> 3C 09; TickPeriod 10 ms -> 0A at 16|8;
 *   Tick 0x01020304 at 24|32 -> 04 03 02 01.                     frame 3C 09 0A 04 03 02 01
 * PLANT_RiderInput: CRC 0, Counter 1; Lever1 50.0 % = 500 = 0x1F4 at 16|10 -> byte 2 = F4,
 *   byte 3 bits 0..1 = 1; Lever2 49.9 % = 499 = 0x1F3 at 26|10: bits 0..5 = 0x33 -> byte 3
 *   bits 2..7 = 0xCC (byte 3 = CD), bits 6..9 = 7 -> byte 4 bits 0..3; Throttle 100 % = 1000
 *   = 0x3E8 at 36|10: bits 0..3 = 8 -> byte 4 bits 4..7 (byte 4 = 87), bits 4..9 = 0x3E -> byte 5.
 *                                                                  frame 00 01 F4 CD 87 3E
 * BMS_Limits: CRC FF; Counter 14, ChargePack B = 2 at 12|2, DischargePack A = 1 at 14|2 ->
 *   byte 1 = 0E | 20 | 40 = 6E; ChargeCurrentLimit 120.5 A = 1205 = 0x4B5 at 16|12 -> byte 2 = B5,
 *   byte 3 bits 0..3 = 4; DischargeCurrentLimit 500 A = 5000 = 0x1388 at 28|13: bits 0..3 = 8 ->
 *   byte 3 = 84, bits 4..11 = 0x38 -> byte 4, bit 12 = 1 -> byte 5 bit 0; ChargeVoltageMax
 *   58.8 V = 588 = 0x24C at 41|11: bits 0..6 = 0x4C -> byte 5 bits 1..7 = 0x98 (byte 5 = 99),
 *   bits 7..10 = 4 -> byte 6 bits 0..3; Degraded 1 at 52 -> byte 6 bit 4 (byte 6 = 14).
 *                                                                  frame FF 6E B5 84 38 99 14
 */
static void test_golden_more(void **state)
{
    (void)state;
    uint8_t f[8];
    const uint8_t sync[7] = { 0x3C, 0x09, 0x0A, 0x04, 0x03, 0x02, 0x01 };
    ecbs_plant_sync_t sy = { .crc = 0x3C, .counter = 9, .tick_period = 10, .tick = 0x01020304u };
    assert_int_equal(ecbs_plant_sync_pack(f, &sy, sizeof(f)), 7);
    assert_memory_equal(f, sync, 7);

    const uint8_t rider[6] = { 0x00, 0x01, 0xF4, 0xCD, 0x87, 0x3E };
    ecbs_plant_rider_input_t ri = { .counter = 1 };
    ri.lever1 = ecbs_plant_rider_input_lever1_encode(50.0);
    ri.lever2 = ecbs_plant_rider_input_lever2_encode(49.9);
    ri.throttle = ecbs_plant_rider_input_throttle_encode(100.0);
    assert_int_equal(ecbs_plant_rider_input_pack(f, &ri, sizeof(f)), 6);
    assert_memory_equal(f, rider, 6);
    ecbs_plant_rider_input_t rb;
    assert_int_equal(ecbs_plant_rider_input_unpack(&rb, rider, 6), 0);
    assert_int_equal(rb.lever2, 499);
    assert_int_equal(rb.throttle, 1000);

    const uint8_t limits[7] = { 0xFF, 0x6E, 0xB5, 0x84, 0x38, 0x99, 0x14 };
    ecbs_bms_limits_t li = { .crc = 0xFF, .counter = 14 };
    li.charge_pack = ECBS_BMS_LIMITS_CHARGE_PACK_B;
    li.discharge_pack = ECBS_BMS_LIMITS_DISCHARGE_PACK_A;
    li.charge_current_limit = ecbs_bms_limits_charge_current_limit_encode(120.5);
    li.discharge_current_limit = ecbs_bms_limits_discharge_current_limit_encode(500);
    li.charge_voltage_max = ecbs_bms_limits_charge_voltage_max_encode(58.8);
    li.degraded = ECBS_BMS_LIMITS_DEGRADED_YES;
    assert_int_equal(ecbs_bms_limits_pack(f, &li, sizeof(f)), 7);
    assert_memory_equal(f, limits, 7);
    ecbs_bms_limits_t lb;
    assert_int_equal(ecbs_bms_limits_unpack(&lb, limits, 7), 0);
    assert_int_equal(lb.discharge_current_limit, 5000);
    assert_int_equal(lb.charge_voltage_max, 588);
    assert_int_equal(lb.degraded, 1);
}

/*
 * The tl (test_layouts.dbc) golden vectors, by hand; the layouts are the
 * ones worked out in test_dbc_parser.c:
 *   TL_Motorola m1 A5, m2 0x123, m3 -2 (0xFFE), m4 0xBEEF, m5 1, m6 -64 (0x40), m7 5A
 *       -> A5 12 3F FE BE EF C0 5A
 *   TL_Wide 0x0102030405060708 (Motorola 7|64) -> 01 02 03 04 05 06 07 08
 *   TL_Signed64 -2 -> FE FF FF FF FF FF FF FF; INT64_MIN -> 00 .. 00 80
 *   TL_Extended X = -2 (24 bits) -> FE FF FF, id 0x18FF1234 extended
 *   TL_Mux Sel 1, Common 3, P1 127, P1b 0xBEEF (Motorola 23|16) -> 31 7F BE EF
 *   TL_Mux Sel 2, P2 0x030201 -> 02 01 02 03; Sel 3 -> -EINVAL
 *   TL_Empty: DLC 0, pack returns 0
 */
static void test_golden_layouts(void **state)
{
    (void)state;
    uint8_t f[8];
    const uint8_t moto[8] = { 0xA5, 0x12, 0x3F, 0xFE, 0xBE, 0xEF, 0xC0, 0x5A };
    tl_tl_motorola_t mo = { .m1 = 0xA5, .m2 = 0x123, .m3 = -2, .m4 = 0xBEEF, .m5 = 1, .m6 = -64, .m7 = 0x5A };
    assert_int_equal(tl_tl_motorola_pack(f, &mo, 8), 8);
    assert_memory_equal(f, moto, 8);
    tl_tl_motorola_t mo2;
    assert_int_equal(tl_tl_motorola_unpack(&mo2, moto, 8), 0);
    assert_int_equal(mo2.m3, -2);
    assert_int_equal(mo2.m6, -64);
    assert_int_equal(mo2.m1, 0xA5);
    assert_int_equal(mo2.m2, 0x123);
    assert_int_equal(mo2.m4, 0xBEEF);
    assert_int_equal(mo2.m5, 1);
    assert_int_equal(mo2.m7, 0x5A);
    assert_float_equal(tl_tl_motorola_m4_decode(mo2.m4), 4887.9, 1e-9);

    const uint8_t wide[8] = { 1, 2, 3, 4, 5, 6, 7, 8 };
    tl_tl_wide_t w = { .wide = 0x0102030405060708ull };
    assert_int_equal(tl_tl_wide_pack(f, &w, 8), 8);
    assert_memory_equal(f, wide, 8);

    const uint8_t m2[8] = { 0xFE, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF };
    const uint8_t min64[8] = { 0, 0, 0, 0, 0, 0, 0, 0x80 };
    tl_tl_signed64_t s = { .s = -2 };
    assert_int_equal(tl_tl_signed64_pack(f, &s, 8), 8);
    assert_memory_equal(f, m2, 8);
    assert_int_equal(tl_tl_signed64_unpack(&s, min64, 8), 0);
    assert_true(s.s == INT64_MIN);

    const uint8_t ext[3] = { 0xFE, 0xFF, 0xFF };
    tl_tl_extended_t x = { .x = -2 };
    assert_int_equal(tl_tl_extended_pack(f, &x, 3), 3);
    assert_memory_equal(f, ext, 3);
    assert_int_equal(TL_TL_EXTENDED_FRAME_ID, 0x18FF1234u);
    assert_int_equal(TL_TL_EXTENDED_IS_EXTENDED, 1);
    assert_int_equal(TL_TL_EXTENDED_E2E_DATA_ID, 4660);
    assert_non_null(tl_msg_find(0x18FF1234u, true));
    assert_null(tl_msg_find(0x18FF1234u, false));

    const uint8_t mux1[4] = { 0x31, 0x7F, 0xBE, 0xEF };
    const uint8_t mux2[4] = { 0x02, 0x01, 0x02, 0x03 };
    tl_tl_mux_t mx = { .sel = TL_TL_MUX_SEL_PAGE1, .common = 3, .p1 = 127, .p1b = 0xBEEF, .p0 = 0xFFFF };
    assert_int_equal(tl_tl_mux_pack(f, &mx, 4), 4);
    assert_memory_equal(f, mux1, 4);
    tl_tl_mux_t mb;
    assert_int_equal(tl_tl_mux_unpack(&mb, mux2, 4), 0);
    assert_int_equal(mb.sel, 2);
    assert_int_equal(mb.p2, 0x030201);
    assert_int_equal(mb.p1b, 0);
    mx.sel = 3;
    assert_int_equal(tl_tl_mux_pack(f, &mx, 4), -EINVAL);
    const uint8_t mux3[4] = { 0x03, 0, 0, 0 };
    assert_int_equal(tl_tl_mux_unpack(&mb, mux3, 4), -EINVAL);
    assert_int_equal(tl_tl_mux_unpack(&mb, mux1, 3), -EINVAL);

    /* dbc2c leaves out VECTOR__INDEPENDENT_SIG_MSG: 8 frames of the fixture's 9 messages. */
    assert_int_equal(tl_msg_count, 8);
    tl_tl_empty_t e = { 0 };
    assert_int_equal(tl_tl_empty_pack(f, &e, 0), 0);
    assert_int_equal(tl_tl_empty_unpack(&e, f, 0), 0);
}

/*
 * encode / decode / is_in_range of TL_Scaled T (signed 16, factor 0.01,
 * offset 20, range -100..100 -> raw (-120 / 0.01) .. (80 / 0.01) = -12000..8000):
 * encode(19.99) = -1, encode(20.004) = 0 (rounds), 1e9 clamps to 32767, -1e9
 * to -32768, NaN to 0; decode(-1) = 19.99; in range at -12000 and 8000, not at
 * -12001 and 8001. TL_Intel C (signed 12, 0.5, -10, range -1034..1013.5 =
 * raw -2048..2047, the whole 12-bit range) is in range at both ends.
 */
static void test_scaling(void **state)
{
    (void)state;
    assert_int_equal(tl_tl_scaled_t_encode(19.99), -1);
    assert_int_equal(tl_tl_scaled_t_encode(20.004), 0);
    assert_int_equal(tl_tl_scaled_t_encode(1e9), 32767);
    assert_int_equal(tl_tl_scaled_t_encode(-1e9), -32768);
    assert_int_equal(tl_tl_scaled_t_encode(NAN), 0);
    assert_float_equal(tl_tl_scaled_t_decode(-1), 19.99, 1e-9);
    assert_true(tl_tl_scaled_t_is_in_range(-12000));
    assert_true(tl_tl_scaled_t_is_in_range(8000));
    assert_false(tl_tl_scaled_t_is_in_range(-12001));
    assert_false(tl_tl_scaled_t_is_in_range(8001));
    assert_true(tl_tl_intel_c_is_in_range(-2048));
    assert_true(tl_tl_intel_c_is_in_range(2047));
    assert_false(tl_tl_intel_c_is_in_range(2048));
    assert_int_equal(tl_tl_intel_c_encode(-1033.5), -2047);
}

/*
 * The message table against the DBC. Cases: count; every entry's id,
 * extended flag, DLC, cycle, E2E flag, data id, counter delta and timeout
 * cycles equal what the run-time parser reads from dbc/ecbs.dbc; the E2E
 * defaults from the attributes (delta 2, timeout 3, PackSense 4); names and
 * senders; ecbs_msg_find() by id; struct sizes large enough for the generic
 * roundtrip.
 */
static void test_msg_table(void **state)
{
    (void)state;
    dbc_t *dbc = NULL;
    dbc_error_t err;
    assert_int_equal(dbc_parse_file("dbc/ecbs.dbc", &dbc, &err), 0);
    assert_int_equal(ecbs_msg_count, dbc->message_count);
    for (size_t i = 0; i < ecbs_msg_count; i++) {
        const ecbs_msg_info_t *t = &ecbs_msg_table[i];
        const dbc_message_t *m = &dbc->messages[i];
        assert_int_equal(t->frame_id, m->id);
        assert_int_equal(t->is_extended, m->extended);
        assert_int_equal(t->length, m->dlc);
        assert_int_equal(t->cycle_time_ms, m->cycle_time_ms);
        assert_int_equal(t->e2e, m->e2e);
        if (t->e2e) {
            assert_int_equal(t->e2e_data_id, m->e2e_data_id);
            assert_int_equal(t->e2e_max_delta_counter, 2);
            assert_int_equal(t->e2e_timeout_cycles, m->e2e_timeout_cycles);
            assert_int_equal(t->e2e_max_errors, m->e2e_max_errors);
            assert_int_equal(t->e2e_window_cycles, m->e2e_window_cycles);
        }
        assert_string_equal(t->name, m->name);
        assert_string_equal(t->sender, m->sender);
        assert_int_equal(t->signal_count, m->signal_count);
        assert_ptr_equal(ecbs_msg_find(t->frame_id, t->is_extended), t);
    }
    const ecbs_msg_info_t *ps = ecbs_msg_find(ECBS_PLANT_PACK_SENSE_FRAME_ID, false);
    assert_int_equal(ps->e2e_timeout_cycles, 4);
    assert_int_equal(ECBS_PLANT_PACK_SENSE_E2E_TIMEOUT_CYCLES, 4);
    assert_int_equal(ECBS_GEN_STATUS_E2E_TIMEOUT_CYCLES, 3);
    assert_int_equal(ECBS_GEN_STATUS_E2E_MAX_ERRORS, 2); /* the DBC's BA_DEF_DEF_ */
    assert_int_equal(ECBS_GEN_STATUS_E2E_WINDOW_CYCLES, 10);
    assert_false(ecbs_msg_find(ECBS_PLANT_SOLAR_FRAME_ID, false)->e2e);
    assert_null(ecbs_msg_find(0x7FF, false));
    dbc_free(dbc);
}

/* The signal values a frame holds per the run-time parser must equal the generated unpack's fields. */
static void cross_check(bool tl, const char *path)
{
    dbc_t *dbc = NULL;
    dbc_error_t err;
    assert_int_equal(dbc_parse_file(path, &dbc, &err), 0);
    size_t n = tl ? tl_msg_count : ecbs_msg_count;
    for (size_t k = 0; k < n; k++) {
        msg_view_t mv;
        get_msg(tl, k, &mv);
        const dbc_message_t *m = dbc_find_message(dbc, mv.frame_id, mv.is_extended);
        assert_non_null(m);
        for (int it = 0; it < 300; it++) {
            uint8_t f[8], g[8] = { 0 }, h[8] = { 0 };
            for (int b = 0; b < 8; b++)
                f[b] = (uint8_t)rng();
            unsigned char st[256];
            uint64_t mux = 0;
            bool muxed = dbc_message_mux(m, f, mv.length, &mux) == 0;
            int rc = mv.unpack(st, f, mv.length);
            if (rc != 0) {
                /* Only an unknown multiplexor value may fail. */
                assert_true(muxed);
                continue;
            }
            for (size_t j = 0; j < mv.signal_count; j++) {
                sig_view_t sv;
                get_sig(tl, mv.first_signal + j, &sv);
                const dbc_signal_t *ds = dbc_find_signal(m, sv.name);
                assert_non_null(ds);
                if (!dbc_signal_active(ds, mux))
                    continue;
                uint64_t raw;
                assert_int_equal(dbc_signal_extract(ds, f, mv.length, &raw), 0);
                uint64_t want = (uint64_t)dbc_raw_to_signed(ds, raw);
                if (!ds->is_signed)
                    want = raw;
                assert_int_equal(field_get(st, sv.field_size, sv.is_signed, sv.field_offset), want);
                assert_int_equal(dbc_signal_insert(ds, h, 8, raw), 0);
                assert_float_equal(sv.decode(want), dbc_raw_to_physical(ds, raw),
                                   1e-9 * fabs(dbc_raw_to_physical(ds, raw)) + 1e-12);
            }
            /* pack writes exactly the active signals' bits */
            assert_int_equal(mv.pack(g, st, 8), mv.length);
            assert_memory_equal(g, h, 8);
        }
    }
    dbc_free(dbc);
}

/*
 * Two implementations, one bit numbering: 300 random frames per message,
 * ecbs and tl. Cases: each active signal's field equals the parser's
 * extraction; decode equals the parser's raw_to_physical; pack output equals
 * the parser inserting the active signals into zeros.
 */
static void test_cross_check(void **state)
{
    (void)state;
    cross_check(false, "dbc/ecbs.dbc");
    cross_check(true, "tests/dbc/test_layouts.dbc");
}

/* Every field of message @m in @a equals that in @b. */
static void assert_fields_equal(bool tl, const msg_view_t *m, const unsigned char *a, const unsigned char *b)
{
    for (size_t j = 0; j < m->signal_count; j++) {
        sig_view_t sv;
        get_sig(tl, m->first_signal + j, &sv);
        if (field_get(a, sv.field_size, sv.is_signed, sv.field_offset) !=
            field_get(b, sv.field_size, sv.is_signed, sv.field_offset))
            fail_msg("%s.%s: the 8-byte form differs from the checked one", m->name, sv.name);
    }
}

/* The 8-byte form against the checked one on message @k: 300 random buffers (bytes past the length
 * random too), each unpacked by both, the fields packed back by both. */
static void whole_form_check(bool tl, size_t k)
{
    msg_view_t mv;
    get_msg(tl, k, &mv);
    assert_true(mv.struct_size <= 256);
    for (int it = 0; it < 300; it++) {
        uint8_t f[8], g[8], h[8];
        unsigned char a[256], b[256];
        for (int i = 0; i < 8; i++)
            f[i] = (uint8_t)rng();
        memset(a, 0x5A, sizeof(a));
        memset(b, 0xC3, sizeof(b));
        int rc = mv.unpack(a, f, mv.length);
        assert_int_equal(mv.unpack8(b, f), rc); /* 0, or -EINVAL for an unknown multiplexor value */
        assert_fields_equal(tl, &mv, a, b);
        if (rc != 0)
            continue;
        memset(g, 0xEE, sizeof(g));
        memset(h, 0x77, sizeof(h));
        assert_int_equal(mv.pack(g, a, mv.length), mv.length);
        assert_int_equal(mv.pack8(h, a), mv.length);
        assert_memory_equal(g, h, mv.length);
        if (mv.length < 8) { /* pack8 writes the whole buffer: 0 past the length */
            const uint8_t zero[8] = { 0 };
            assert_memory_equal(h + mv.length, zero, 8u - mv.length);
        }
    }
}

/*
 * The 8-byte form (pack8/unpack8, the nodes' path), every message of both
 * modules (Intel word form, Motorola byte form, multiplexed, empty). Cases:
 * unpack8 returns what unpack returns and sets the same fields, whatever the
 * bytes past the length hold; pack8 writes unpack's bytes and 0 past the
 * length; an unknown multiplexor value is refused by both forms, and pack8
 * then leaves the buffer as it was.
 */
static void test_whole_buffer_form(void **state)
{
    (void)state;
    for (size_t k = 0; k < ecbs_msg_count; k++)
        whole_form_check(false, k);
    for (size_t k = 0; k < tl_msg_count; k++)
        whole_form_check(true, k);

    /* the typed functions and the mux error path */
    ecbs_plant_pack_sense_t ps = { .pack = 3 }, back;
    uint8_t buf[8] = { 1, 2, 3, 4, 5, 6, 7, 8 }, was[8];
    memcpy(was, buf, sizeof(buf));
    assert_int_equal(ecbs_plant_pack_sense_pack8(buf, &ps), -EINVAL);
    assert_memory_equal(buf, was, sizeof(buf));
    ps.pack = ECBS_PLANT_PACK_SENSE_PACK_B;
    ps.pack_b_voltage = 1234;
    assert_int_equal(ecbs_plant_pack_sense_pack8(buf, &ps), ECBS_PLANT_PACK_SENSE_LENGTH);
    assert_int_equal(buf[7], 0);
    assert_int_equal(ecbs_plant_pack_sense_unpack8(&back, buf), 0);
    assert_int_equal(back.pack_b_voltage, 1234);
    assert_int_equal(back.pack_a_voltage, 0);
    buf[1] = (uint8_t)(buf[1] | 0x30); /* the multiplexor (bits 12..13) to 3: undefined */
    assert_int_equal(ecbs_plant_pack_sense_unpack8(&back, buf), -EINVAL);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_ecbs_signals_roundtrip),
        cmocka_unit_test(test_tl_signals_roundtrip),
        cmocka_unit_test(test_golden_brake_cmd),
        cmocka_unit_test(test_golden_bus_status),
        cmocka_unit_test(test_golden_pack_sense),
        cmocka_unit_test(test_golden_more),
        cmocka_unit_test(test_golden_layouts),
        cmocka_unit_test(test_scaling),
        cmocka_unit_test(test_msg_table),
        cmocka_unit_test(test_cross_check),
        cmocka_unit_test(test_whole_buffer_form),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
