/*
 * test_gen.c - front-generator node logic (nodes/generator/gen.c, gen_cfg.c).
 *
 * Expected numbers are worked by hand from the formulas in the comments:
 *   omega = rpm * 2 pi / 60;  I = T / Kt, Kt = 0.5 (eq. 5);
 *   power cap T = P_max / omega;  BMS cap T = V I_chg / (eta_g eta_c omega),
 *   eta_g eta_c = 0.85 * 0.90 = 0.765;  back-EMF cut-in omega0 = emf_min_V / Kt.
 * Defaults: I_max 200 A (100 N*m), P_max 6000 W, emf 1 V + 1 V fade (2..4 rad/s),
 * V_max 84 V, band 2 V, derate 120..150 degC, hysteresis 10, slew 10000 A/s,
 * loss ramp 50 ms, recover 100 ms. Steps are 10 ms apart.
 */
#include <errno.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>
#include <math.h>

#include <cmocka.h>

#include "nodes/generator/gen.h"

#define STEP_us 10000u
#define EPS     1e-6

/* Rotor speeds used below: omega = rpm * 2 pi / 60. */
#define RPM_OMEGA_31_4 300.0                       /* 31.4159 rad/s */
#define RPM_OMEGA_3    (3.0 * 60.0 / (2.0 * M_PI)) /* 3 rad/s: the middle of the fade band */
#define RPM_60KMH      530.5164                    /* 16.667 m/s / 0.30 m = 55.556 rad/s */

typedef struct {
    gen_t g;
    gen_in_t in;
    gen_out_t out;
    uint64_t now_us;
} rig_t;

/* Everything healthy: braking (MEDIUM) at @torque_Nm, 72 V bus, 25 degC, BMS accepts 300 A up to 84 V. */
static void rig_init(rig_t *r, const gen_cfg_t *cfg, int mode, double torque_Nm, double rpm)
{
    memset(r, 0, sizeof(*r));
    gen_init(&r->g, cfg);
    r->in = (gen_in_t){
        .cmd_rx = RX_OK,
        .mode = mode,
        .regen_torque_req_Nm = torque_Nm,
        .sense_rx = RX_OK,
        .phase_current_A = 0.0,
        .bus_voltage_V = 72.0,
        .bus_current_A = 0.0,
        .rotor_speed_rpm = rpm,
        .temperature_C = 25.0,
        .bms_rx = RX_OK,
        .charge_current_limit_A = 300.0,
        .charge_voltage_max_V = 84.0,
    };
    r->now_us = 1000000u;
}

static void step(rig_t *r)
{
    gen_step(&r->g, &r->in, r->now_us, &r->out);
    r->now_us += STEP_us;
}

static void steps(rig_t *r, int n)
{
    for (int i = 0; i < n; i++)
        step(r);
}

static gen_cfg_t defaults(void)
{
    gen_cfg_t c;
    gen_cfg_default(&c);
    return c;
}

/* Defaults with a slew fast enough that one 10 ms step reaches any target (for limit tests). */
static gen_cfg_t fast(void)
{
    gen_cfg_t c = defaults();
    c.slew_A_per_s = 1e6;
    return c;
}

/*
 * Cases: Table IV reaches the node (Kt 0.5, eta 0.85/0.90), every row is in
 * section [generator] with its default inside its range, the documented
 * defaults, and the defaults pass gen_cfg_check().
 */
static void test_cfg_defaults(void **state)
{
    (void)state;
    gen_cfg_t c = defaults();
    assert_float_equal(c.veh.kt_Nm_per_A, 0.5, EPS);
    assert_float_equal(c.veh.eta_g, 0.85, EPS);
    assert_float_equal(c.veh.eta_c, 0.90, EPS);
    assert_float_equal(c.phase_current_max_A, 200.0, EPS);
    assert_float_equal(c.power_max_W, 6000.0, EPS);
    assert_float_equal(c.cmd_loss_ramp_ms, 50.0, EPS);
    for (size_t i = 0; i < gen_param_count; i++) {
        const param_def_t *d = &gen_param_defs[i];
        assert_string_equal(d->section, "generator");
        assert_true(d->def >= d->min && d->def <= d->max);
        assert_false(d->min_open && d->def == d->min);
    }
    assert_int_equal(gen_cfg_check(&c, NULL, 0), 0);
}

/*
 * Cases: trip not above the limit, derate not below cut, band not below the
 * voltage limit: each -EINVAL with a message naming both keys.
 */
static void test_cfg_check_rejects(void **state)
{
    (void)state;
    char err[200];
    gen_cfg_t c = defaults();
    c.phase_current_trip_A = 200.0;
    assert_int_equal(gen_cfg_check(&c, err, sizeof(err)), -EINVAL);
    assert_non_null(strstr(err, "phase_current_trip_A"));
    assert_non_null(strstr(err, "phase_current_max_A"));

    c = defaults();
    c.temp_derate_C = 150.0;
    assert_int_equal(gen_cfg_check(&c, err, sizeof(err)), -EINVAL);
    assert_non_null(strstr(err, "temp_derate_C"));
    assert_non_null(strstr(err, "temp_cut_C"));

    c = defaults();
    c.bus_voltage_max_V = 2.0;
    assert_int_equal(gen_cfg_check(&c, err, sizeof(err)), -EINVAL);
    assert_non_null(strstr(err, "ov_band_V"));
}

/*
 * Cases: capability curve: 0 at standstill and below the cut-in (1.5 rad/s),
 * half in the middle of the fade (3 rad/s: min(100, 2000) * 0.5 = 50),
 * the phase limit at 31.4 rad/s (100 N*m; power cap 191 N*m), the power
 * limit above base speed (1000 rpm = 104.72 rad/s: 6000 / 104.72 = 57.296).
 */
static void test_capability_curve(void **state)
{
    (void)state;
    gen_cfg_t c = defaults();
    assert_float_equal(gen_torque_capability_Nm(&c, 0.0), 0.0, EPS);
    assert_float_equal(gen_torque_capability_Nm(&c, 1.5 * 60.0 / (2.0 * M_PI)), 0.0, EPS);
    assert_float_equal(gen_torque_capability_Nm(&c, RPM_OMEGA_3), 50.0, 1e-6);
    assert_float_equal(gen_torque_capability_Nm(&c, RPM_OMEGA_31_4), 100.0, EPS);
    assert_float_equal(gen_torque_capability_Nm(&c, 1000.0), 57.2958, 1e-3);
}

/*
 * Cases: the paper's Table V stops (20/40/60 km/h, request 0.55*180*3*0.30 =
 * 89.1 N*m) are not clipped by the defaults: setpoint 178.2 A (eq. 5),
 * available torque 100 N*m (the phase limit), no fault bits. Speeds:
 * v / 0.30 m -> 18.52, 37.04, 55.56 rad/s. The BMS here accepts 60 A,
 * above Table V's 52.6 A (BMS cap at 60 km/h: 72*60/(0.765*55.56) = 101.6 N*m).
 */
static void test_defaults_do_not_clip_table_v(void **state)
{
    (void)state;
    gen_cfg_t c = defaults();
    const double rpm[] = { RPM_60KMH / 3.0, RPM_60KMH * 2.0 / 3.0, RPM_60KMH };
    for (size_t i = 0; i < 3; i++) {
        rig_t r;
        rig_init(&r, &c, ECBS_EBC_BRAKE_CMD_MODE_MEDIUM_BRAKING, 89.1, rpm[i]);
        r.in.charge_current_limit_A = 60.0;
        steps(&r, 5);
        assert_float_equal(r.out.phase_current_setpoint_A, 178.2, 1e-6);
        assert_float_equal(r.out.torque_available_Nm, 100.0, 1e-6);
        assert_int_equal(r.out.faults, 0);
        assert_int_equal(r.out.state, ECBS_GEN_STATUS_STATE_REGENERATING);
    }
}

/*
 * Cases: Table II states. Start IDLE (power stage off); ACCELERATION -> IDLE,
 * enable 0; CRUISING -> STANDBY, enable 1, setpoint 0 even with a torque in
 * the frame; each braking mode -> REGENERATING; release to CRUISING stays
 * REGENERATING while the setpoint slews down, then STANDBY; ACCELERATION
 * after that -> IDLE.
 */
static void test_states_follow_mode(void **state)
{
    (void)state;
    gen_cfg_t c = defaults();
    rig_t r;
    rig_init(&r, &c, ECBS_EBC_BRAKE_CMD_MODE_ACCELERATION, 0.0, RPM_OMEGA_31_4);
    assert_int_equal(r.g.state, ECBS_GEN_STATUS_STATE_IDLE);
    step(&r);
    assert_int_equal(r.out.state, ECBS_GEN_STATUS_STATE_IDLE);
    assert_false(r.out.enable);

    r.in.mode = ECBS_EBC_BRAKE_CMD_MODE_CRUISING;
    r.in.regen_torque_req_Nm = 50.0; /* ignored outside braking */
    steps(&r, 3);
    assert_int_equal(r.out.state, ECBS_GEN_STATUS_STATE_STANDBY);
    assert_true(r.out.enable);
    assert_float_equal(r.out.phase_current_setpoint_A, 0.0, EPS);

    const int braking[] = { ECBS_EBC_BRAKE_CMD_MODE_LIGHT_BRAKING, ECBS_EBC_BRAKE_CMD_MODE_MEDIUM_BRAKING,
                            ECBS_EBC_BRAKE_CMD_MODE_EMERGENCY_BRAKING };
    for (size_t i = 0; i < 3; i++) {
        r.in.mode = braking[i];
        step(&r);
        assert_int_equal(r.out.state, ECBS_GEN_STATUS_STATE_REGENERATING);
        assert_true(r.out.enable);
    }
    steps(&r, 2); /* 50 N*m = 100 A: reached (100 A per step) */
    assert_float_equal(r.out.phase_current_setpoint_A, 100.0, EPS);

    /* Release at 50 A per 10 ms step: REGENERATING until the setpoint is 0. */
    r.in.mode = ECBS_EBC_BRAKE_CMD_MODE_CRUISING;
    r.in.regen_torque_req_Nm = 0.0;
    r.g.cfg.slew_A_per_s = 5000.0; /* 50 A per step: two steps down */
    step(&r);
    assert_float_equal(r.out.phase_current_setpoint_A, 50.0, EPS);
    assert_int_equal(r.out.state, ECBS_GEN_STATUS_STATE_REGENERATING);
    step(&r);
    assert_float_equal(r.out.phase_current_setpoint_A, 0.0, EPS);
    assert_int_equal(r.out.state, ECBS_GEN_STATUS_STATE_STANDBY);

    r.in.mode = ECBS_EBC_BRAKE_CMD_MODE_ACCELERATION;
    step(&r);
    assert_int_equal(r.out.state, ECBS_GEN_STATUS_STATE_IDLE);
    assert_false(r.out.enable);
    assert_int_equal(r.out.faults, 0);
}

/*
 * Cases: slew up at 10000 A/s (first step has no elapsed time: 0, then +100 A
 * per 10 ms: 100, 178.2 for 89.1 N*m), slew down the same way when the
 * request falls (to 30 N*m = 60 A: 78.2, 60), and a reduction of a cap
 * (BMS to 0 A) applies within the same step, not at the slew rate.
 */
static void test_slew(void **state)
{
    (void)state;
    gen_cfg_t c = defaults();
    rig_t r;
    rig_init(&r, &c, ECBS_EBC_BRAKE_CMD_MODE_MEDIUM_BRAKING, 89.1, RPM_60KMH);
    step(&r);
    assert_float_equal(r.out.phase_current_setpoint_A, 0.0, EPS);
    step(&r);
    assert_float_equal(r.out.phase_current_setpoint_A, 100.0, EPS);
    step(&r);
    assert_float_equal(r.out.phase_current_setpoint_A, 178.2, 1e-9);
    step(&r);
    assert_float_equal(r.out.phase_current_setpoint_A, 178.2, 1e-9);

    r.in.regen_torque_req_Nm = 30.0;
    step(&r);
    assert_float_equal(r.out.phase_current_setpoint_A, 78.2, 1e-9);
    step(&r);
    assert_float_equal(r.out.phase_current_setpoint_A, 60.0, 1e-9);

    r.in.charge_current_limit_A = 0.0;
    step(&r);
    assert_float_equal(r.out.phase_current_setpoint_A, 0.0, EPS);
    assert_float_equal(r.out.torque_available_Nm, 0.0, EPS);
    assert_int_equal(r.out.state, ECBS_GEN_STATUS_STATE_REGENERATING);
}

/* Cases: phase-current limit alone: 150 N*m asked at 31.4 rad/s -> 200 A (power cap 191 N*m, BMS 898 N*m). */
static void test_limit_phase_current(void **state)
{
    (void)state;
    gen_cfg_t c = fast();
    rig_t r;
    rig_init(&r, &c, ECBS_EBC_BRAKE_CMD_MODE_EMERGENCY_BRAKING, 150.0, RPM_OMEGA_31_4);
    steps(&r, 2);
    assert_float_equal(r.out.phase_current_setpoint_A, 200.0, EPS);
    assert_float_equal(r.out.torque_available_Nm, 100.0, EPS);
    assert_int_equal(r.out.faults, 0);
}

/* Cases: power limit alone: 80 N*m at 1000 rpm (104.72 rad/s) -> 6000/104.72 = 57.296 N*m = 114.59 A. */
static void test_limit_power(void **state)
{
    (void)state;
    gen_cfg_t c = fast();
    rig_t r;
    rig_init(&r, &c, ECBS_EBC_BRAKE_CMD_MODE_EMERGENCY_BRAKING, 80.0, 1000.0);
    steps(&r, 2);
    assert_float_equal(r.out.torque_available_Nm, 57.2958, 1e-3);
    assert_float_equal(r.out.phase_current_setpoint_A, 114.5916, 1e-3);
}

/*
 * Cases: BMS charge acceptance alone: 20 A at 72 V, 31.4159 rad/s ->
 * 1440 / (0.765 * 31.4159) = 59.917 N*m = 119.83 A; BMS_Limits lost -> fault
 * bit and bms_lost_charge_A (0 by default: no regen; set to 20 A: as above).
 */
static void test_limit_bms(void **state)
{
    (void)state;
    gen_cfg_t c = fast();
    rig_t r;
    rig_init(&r, &c, ECBS_EBC_BRAKE_CMD_MODE_MEDIUM_BRAKING, 80.0, RPM_OMEGA_31_4);
    r.in.charge_current_limit_A = 20.0;
    steps(&r, 2);
    assert_float_equal(r.out.torque_available_Nm, 59.917, 1e-3);
    assert_float_equal(r.out.phase_current_setpoint_A, 119.834, 1e-3);
    assert_int_equal(r.out.faults, 0);

    r.in.bms_rx = RX_TIMEOUT;
    step(&r);
    assert_int_equal(r.out.faults, GEN_FAULT_BMS_LOST);
    assert_float_equal(r.out.phase_current_setpoint_A, 0.0, EPS);
    assert_int_equal(r.out.state, ECBS_GEN_STATUS_STATE_REGENERATING);

    c.bms_lost_charge_A = 20.0;
    rig_init(&r, &c, ECBS_EBC_BRAKE_CMD_MODE_MEDIUM_BRAKING, 80.0, RPM_OMEGA_31_4);
    step(&r); /* received once: its loss is a fault at once, start-up grace or not */
    r.in.bms_rx = RX_ERROR;
    steps(&r, 2);
    assert_float_equal(r.out.phase_current_setpoint_A, 119.834, 1e-3);
    assert_int_equal(r.out.faults, GEN_FAULT_BMS_LOST);
}

/* Cases: low-speed limit alone: 3 rad/s is the middle of the 2..4 rad/s fade -> 50 N*m = 100 A; 1.5 rad/s ->
 * 0. */
static void test_limit_low_speed(void **state)
{
    (void)state;
    gen_cfg_t c = fast();
    rig_t r;
    rig_init(&r, &c, ECBS_EBC_BRAKE_CMD_MODE_MEDIUM_BRAKING, 80.0, RPM_OMEGA_3);
    steps(&r, 2);
    assert_float_equal(r.out.phase_current_setpoint_A, 100.0, 1e-6);
    r.in.rotor_speed_rpm = 1.5 * 60.0 / (2.0 * M_PI);
    step(&r);
    assert_float_equal(r.out.phase_current_setpoint_A, 0.0, EPS);
    assert_int_equal(r.out.state, ECBS_GEN_STATUS_STATE_REGENERATING);
    assert_int_equal(r.out.faults, 0);
}

/*
 * Cases: over-temperature: 135 degC is half-way 120..150 -> factor 0.5 ->
 * 50 N*m, OVERTEMP bit; 150 -> cut: FAULT, setpoint 0 at once, enable 0;
 * 145 and 141 still FAULT (latched until below 140); 139 -> causes clear, but
 * FAULT holds for 100 ms (10 steps), then REGENERATING again with the
 * derated torque (139 degC: (150-139)/30 * 100 = 36.667 N*m).
 */
static void test_over_temperature(void **state)
{
    (void)state;
    gen_cfg_t c = fast();
    rig_t r;
    rig_init(&r, &c, ECBS_EBC_BRAKE_CMD_MODE_MEDIUM_BRAKING, 80.0, RPM_OMEGA_31_4);
    r.in.temperature_C = 135.0;
    steps(&r, 2);
    assert_float_equal(r.out.torque_available_Nm, 50.0, 1e-9);
    assert_float_equal(r.out.phase_current_setpoint_A, 100.0, 1e-9);
    assert_int_equal(r.out.faults, GEN_FAULT_OVERTEMP);
    assert_int_equal(r.out.state, ECBS_GEN_STATUS_STATE_REGENERATING);

    r.in.temperature_C = 150.0;
    step(&r);
    assert_int_equal(r.out.state, ECBS_GEN_STATUS_STATE_FAULT);
    assert_false(r.out.enable);
    assert_float_equal(r.out.phase_current_setpoint_A, 0.0, EPS);
    assert_true(r.out.faults & GEN_FAULT_TEMP_CUT);

    r.in.temperature_C = 145.0;
    step(&r);
    r.in.temperature_C = 141.0;
    step(&r);
    assert_int_equal(r.out.state, ECBS_GEN_STATUS_STATE_FAULT);
    assert_true(r.out.faults & GEN_FAULT_TEMP_CUT);

    r.in.temperature_C = 139.0;
    step(&r); /* causes clear at this step: the 100 ms start here */
    assert_int_equal(r.out.state, ECBS_GEN_STATUS_STATE_FAULT);
    assert_int_equal(r.out.faults, GEN_FAULT_OVERTEMP);
    steps(&r, 9); /* 90 ms */
    assert_int_equal(r.out.state, ECBS_GEN_STATUS_STATE_FAULT);
    step(&r); /* 100 ms */
    assert_int_equal(r.out.state, ECBS_GEN_STATUS_STATE_REGENERATING);
    assert_float_equal(r.out.torque_available_Nm, 36.6667, 1e-3);
    assert_float_equal(r.out.phase_current_setpoint_A, 73.3333, 1e-3);
    assert_int_equal(r.g.fault_events[6], 1); /* TEMP_CUT rose once */
}

/*
 * Cases: bus over-voltage: 83 V is half-way into the 82..84 V band -> factor
 * 0.5 -> 50 N*m, OVERVOLT bit; 84 V -> 0 A but still REGENERATING (it is a
 * limit, not a fault state); the BMS's ChargeVoltageMax of 80 V lowers the
 * limit: 79 V -> 0.5 again; a ChargeVoltageMax of 0 means "not given".
 */
static void test_over_voltage(void **state)
{
    (void)state;
    gen_cfg_t c = fast();
    rig_t r;
    rig_init(&r, &c, ECBS_EBC_BRAKE_CMD_MODE_MEDIUM_BRAKING, 80.0, RPM_OMEGA_31_4);
    r.in.bus_voltage_V = 83.0;
    steps(&r, 2);
    assert_float_equal(r.out.phase_current_setpoint_A, 100.0, 1e-9);
    assert_int_equal(r.out.faults, GEN_FAULT_OVERVOLT);

    r.in.bus_voltage_V = 84.0;
    step(&r);
    assert_float_equal(r.out.phase_current_setpoint_A, 0.0, EPS);
    assert_int_equal(r.out.state, ECBS_GEN_STATUS_STATE_REGENERATING);
    assert_true(r.out.enable);

    r.in.bus_voltage_V = 79.0;
    r.in.charge_voltage_max_V = 80.0;
    step(&r);
    assert_float_equal(r.out.phase_current_setpoint_A, 100.0, 1e-9);
    assert_int_equal(r.out.faults, GEN_FAULT_OVERVOLT);

    r.in.charge_voltage_max_V = 0.0;
    step(&r);
    assert_float_equal(r.out.phase_current_setpoint_A, 160.0, 1e-9);
    assert_int_equal(r.out.faults, 0);
}

/*
 * Cases: limits in combination multiply or take the minimum:
 * temperature 135 (0.5) x over-voltage 83 V (0.5) x phase limit 100 N*m
 * -> 25 N*m = 50 A; BMS 20 A (59.917 N*m) x temperature 0.5 -> 29.958 N*m;
 * power (1000 rpm: 57.296) against BMS 20 A at 1000 rpm
 * (1440 / (0.765 * 104.72) = 17.975 N*m) -> the BMS wins.
 */
static void test_limits_combined(void **state)
{
    (void)state;
    gen_cfg_t c = fast();
    rig_t r;
    rig_init(&r, &c, ECBS_EBC_BRAKE_CMD_MODE_EMERGENCY_BRAKING, 150.0, RPM_OMEGA_31_4);
    r.in.temperature_C = 135.0;
    r.in.bus_voltage_V = 83.0;
    steps(&r, 2);
    assert_float_equal(r.out.torque_available_Nm, 25.0, 1e-9);
    assert_float_equal(r.out.phase_current_setpoint_A, 50.0, 1e-9);
    assert_int_equal(r.out.faults, GEN_FAULT_OVERTEMP | GEN_FAULT_OVERVOLT);

    rig_init(&r, &c, ECBS_EBC_BRAKE_CMD_MODE_EMERGENCY_BRAKING, 150.0, RPM_OMEGA_31_4);
    r.in.temperature_C = 135.0;
    r.in.charge_current_limit_A = 20.0;
    steps(&r, 2);
    assert_float_equal(r.out.torque_available_Nm, 29.958, 1e-3);

    rig_init(&r, &c, ECBS_EBC_BRAKE_CMD_MODE_EMERGENCY_BRAKING, 150.0, 1000.0);
    r.in.charge_current_limit_A = 20.0;
    steps(&r, 2);
    assert_float_equal(r.out.torque_available_Nm, 17.975, 1e-3);
    assert_float_equal(r.out.phase_current_setpoint_A, 35.95, 1e-2);
}

/*
 * Cases: EBC command lost at 178.2 A: the first lost step holds 178.2 (ramp
 * starts), then 142.56, 106.92, 71.28, 35.64 and 0 at +50 ms (linear,
 * 178.2 * (1 - t/50 ms)); REGENERATING during the ramp, STANDBY with CMD_LOST
 * after, enable on; available torque reported 0 from the first lost step;
 * command back -> fault clear, slew up again; a second loss counts a second
 * CMD_LOST event.
 */
static void test_cmd_loss_ramp(void **state)
{
    (void)state;
    gen_cfg_t c = defaults();
    rig_t r;
    rig_init(&r, &c, ECBS_EBC_BRAKE_CMD_MODE_MEDIUM_BRAKING, 89.1, RPM_60KMH);
    steps(&r, 4);
    assert_float_equal(r.out.phase_current_setpoint_A, 178.2, 1e-9);

    r.in.cmd_rx = RX_TIMEOUT;
    const double expect[] = { 178.2, 142.56, 106.92, 71.28, 35.64, 0.0 };
    for (size_t i = 0; i < 6; i++) {
        step(&r);
        assert_float_equal(r.out.phase_current_setpoint_A, expect[i], 1e-6);
        assert_true(r.out.faults & GEN_FAULT_CMD_LOST);
        assert_float_equal(r.out.torque_available_Nm, 0.0, EPS);
        assert_int_equal(r.out.state,
                         i < 5 ? ECBS_GEN_STATUS_STATE_REGENERATING : ECBS_GEN_STATUS_STATE_STANDBY);
    }
    assert_true(r.out.enable);
    steps(&r, 3);
    assert_int_equal(r.out.state, ECBS_GEN_STATUS_STATE_STANDBY);
    assert_float_equal(r.out.phase_current_setpoint_A, 0.0, EPS);

    r.in.cmd_rx = RX_OK;
    step(&r);
    assert_int_equal(r.out.faults, 0);
    assert_float_equal(r.out.phase_current_setpoint_A, 100.0, 1e-9);
    assert_int_equal(r.out.state, ECBS_GEN_STATUS_STATE_REGENERATING);

    r.in.cmd_rx = RX_ERROR;
    step(&r);
    assert_int_equal(r.g.fault_events[0], 2);
}

/*
 * Cases: a ramp of 0 ms zeroes at once; invalid commands (unknown mode 9, a
 * NaN torque, 250 N*m above the protocol's 200, a negative torque) set
 * CMD_INVALID and ramp like a loss; the EBC's own FAULT mode ramps without a
 * generator fault bit and ends in STANDBY.
 */
static void test_cmd_invalid_and_ebc_fault(void **state)
{
    (void)state;
    gen_cfg_t c = fast();
    c.cmd_loss_ramp_ms = 0.0;
    rig_t r;
    rig_init(&r, &c, ECBS_EBC_BRAKE_CMD_MODE_MEDIUM_BRAKING, 50.0, RPM_OMEGA_31_4);
    steps(&r, 2);
    assert_float_equal(r.out.phase_current_setpoint_A, 100.0, EPS);
    r.in.cmd_rx = RX_TIMEOUT;
    step(&r);
    assert_float_equal(r.out.phase_current_setpoint_A, 0.0, EPS);
    assert_int_equal(r.out.state, ECBS_GEN_STATUS_STATE_STANDBY);

    const struct {
        int mode;
        double torque_Nm;
    } bad[] = { { 9, 50.0 },
                { ECBS_EBC_BRAKE_CMD_MODE_MEDIUM_BRAKING, NAN },
                { ECBS_EBC_BRAKE_CMD_MODE_MEDIUM_BRAKING, 250.0 },
                { ECBS_EBC_BRAKE_CMD_MODE_MEDIUM_BRAKING, -1.0 },
                { -1, 50.0 } };
    for (size_t i = 0; i < sizeof(bad) / sizeof(bad[0]); i++) {
        rig_init(&r, &c, ECBS_EBC_BRAKE_CMD_MODE_MEDIUM_BRAKING, 50.0, RPM_OMEGA_31_4);
        steps(&r, 2);
        r.in.mode = bad[i].mode;
        r.in.regen_torque_req_Nm = bad[i].torque_Nm;
        step(&r);
        assert_int_equal(r.out.faults, GEN_FAULT_CMD_INVALID);
        assert_float_equal(r.out.phase_current_setpoint_A, 0.0, EPS);
        assert_int_equal(r.out.state, ECBS_GEN_STATUS_STATE_STANDBY);
    }

    c = defaults();
    rig_init(&r, &c, ECBS_EBC_BRAKE_CMD_MODE_MEDIUM_BRAKING, 50.0, RPM_OMEGA_31_4);
    steps(&r, 3); /* 100 A */
    r.in.mode = ECBS_EBC_BRAKE_CMD_MODE_FAULT;
    step(&r);
    assert_float_equal(r.out.phase_current_setpoint_A, 100.0, 1e-9);
    step(&r);
    assert_float_equal(r.out.phase_current_setpoint_A, 80.0, 1e-9); /* 100 * (1 - 10/50) */
    steps(&r, 4);
    assert_float_equal(r.out.phase_current_setpoint_A, 0.0, EPS);
    assert_int_equal(r.out.state, ECBS_GEN_STATUS_STATE_STANDBY);
    assert_int_equal(r.out.faults, 0);
}

/*
 * Cases: sensed values lost (timeout, and an implausible frame: negative rotor
 * speed) mid-regen -> setpoint 0 in the same step, FAULT, enable 0, status
 * V/I/P/torque reported 0; a ramp in progress is cut too; back -> 100 ms later
 * REGENERATING, slewing up from 0. Over-current (310 A sensed > 300 A trip)
 * -> FAULT as well.
 */
static void test_sense_lost_and_overcurrent(void **state)
{
    (void)state;
    gen_cfg_t c = fast();
    rig_t r;
    rig_init(&r, &c, ECBS_EBC_BRAKE_CMD_MODE_MEDIUM_BRAKING, 50.0, RPM_OMEGA_31_4);
    r.in.bus_current_A = 20.0;
    steps(&r, 2);
    assert_float_equal(r.out.phase_current_setpoint_A, 100.0, EPS);

    r.in.sense_rx = RX_TIMEOUT;
    step(&r);
    assert_int_equal(r.out.state, ECBS_GEN_STATUS_STATE_FAULT);
    assert_false(r.out.enable);
    assert_float_equal(r.out.phase_current_setpoint_A, 0.0, EPS);
    assert_int_equal(r.out.faults, GEN_FAULT_SENSE_LOST);
    assert_float_equal(r.out.bus_voltage_V, 0.0, EPS);
    assert_float_equal(r.out.power_W, 0.0, EPS);
    assert_float_equal(r.out.torque_available_Nm, 0.0, EPS);

    r.in.sense_rx = RX_OK;
    steps(&r, 10); /* clear at the first of these; 90 ms later still FAULT */
    assert_int_equal(r.out.state, ECBS_GEN_STATUS_STATE_FAULT);
    step(&r);
    assert_int_equal(r.out.state, ECBS_GEN_STATUS_STATE_REGENERATING);
    assert_float_equal(r.out.phase_current_setpoint_A, 100.0, EPS);

    r.in.rotor_speed_rpm = -5.0;
    step(&r);
    assert_int_equal(r.out.faults, GEN_FAULT_SENSE_LOST);
    assert_int_equal(r.out.state, ECBS_GEN_STATUS_STATE_FAULT);

    /* A ramp (default 50 ms) in progress is cut when sensing goes too. */
    c = defaults();
    rig_init(&r, &c, ECBS_EBC_BRAKE_CMD_MODE_MEDIUM_BRAKING, 50.0, RPM_OMEGA_31_4);
    steps(&r, 3);
    r.in.cmd_rx = RX_TIMEOUT;
    steps(&r, 2);
    assert_float_equal(r.out.phase_current_setpoint_A, 80.0, 1e-9);
    r.in.sense_rx = RX_ERROR;
    step(&r);
    assert_float_equal(r.out.phase_current_setpoint_A, 0.0, EPS);
    assert_int_equal(r.out.faults, GEN_FAULT_SENSE_LOST | GEN_FAULT_CMD_LOST);

    c = fast();
    rig_init(&r, &c, ECBS_EBC_BRAKE_CMD_MODE_MEDIUM_BRAKING, 50.0, RPM_OMEGA_31_4);
    steps(&r, 2);
    r.in.phase_current_A = 310.0;
    step(&r);
    assert_int_equal(r.out.state, ECBS_GEN_STATUS_STATE_FAULT);
    assert_int_equal(r.out.faults, GEN_FAULT_OVERCURRENT);
    assert_float_equal(r.out.phase_current_setpoint_A, 0.0, EPS);
}

/*
 * Cases: the 100 ms recovery hold names its cause: after sensing returns,
 * after an over-current and after a thermal cut, every step of the hold is
 * FAULT with the held cause in held_faults while faults has the present
 * ones only; the first step after the hold holds nothing; the hold is not
 * counted as a new fault event.
 */
static void test_recovery_hold_names_cause(void **state)
{
    (void)state;
    gen_cfg_t c = fast();
    rig_t r;
    rig_init(&r, &c, ECBS_EBC_BRAKE_CMD_MODE_MEDIUM_BRAKING, 50.0, RPM_OMEGA_31_4);
    steps(&r, 2);
    r.in.sense_rx = RX_TIMEOUT;
    step(&r);
    r.in.sense_rx = RX_OK;
    for (int k = 0; k < 10; k++) { /* clear at the first of these, the hold ends 100 ms later */
        step(&r);
        assert_int_equal(r.out.state, ECBS_GEN_STATUS_STATE_FAULT);
        assert_int_equal(r.out.faults, 0);
        assert_int_equal(r.out.held_faults, GEN_FAULT_SENSE_LOST);
    }
    step(&r);
    assert_int_equal(r.out.state, ECBS_GEN_STATUS_STATE_REGENERATING);
    assert_int_equal(r.out.held_faults, 0);
    assert_int_equal(r.g.fault_events[2], 1);

    r.in.phase_current_A = 310.0;
    step(&r);
    r.in.phase_current_A = 100.0;
    step(&r);
    assert_int_equal(r.out.state, ECBS_GEN_STATUS_STATE_FAULT);
    assert_int_equal(r.out.faults, 0);
    assert_int_equal(r.out.held_faults, GEN_FAULT_OVERCURRENT);

    rig_init(&r, &c, ECBS_EBC_BRAKE_CMD_MODE_MEDIUM_BRAKING, 50.0, RPM_OMEGA_31_4);
    r.in.temperature_C = c.temp_cut_C;
    step(&r);
    r.in.temperature_C = 25.0;
    step(&r);
    assert_int_equal(r.out.state, ECBS_GEN_STATUS_STATE_FAULT);
    assert_int_equal(r.out.faults, 0);
    assert_int_equal(r.out.held_faults, GEN_FAULT_TEMP_CUT);
}

/*
 * Cases: status: Table V's 60 km/h peak on the bus, 72 V x 52.6 A = 3787.2 W
 * (eq. 3); actual torque from the sensed PHASE current, 0.5 x 178.2 = 89.1
 * N*m (eq. 5), not from the bus current; energy: 72 V x 50 A = 3600 W for
 * 100 steps of 10 ms = 1 s = 3600 J = 1.000 Wh (the first step has no
 * elapsed time); a 1 s gap counts as 0.1 s (+0.1 Wh); sensing lost adds
 * nothing.
 */
static void test_status_and_energy(void **state)
{
    (void)state;
    gen_cfg_t c = defaults();
    rig_t r;
    rig_init(&r, &c, ECBS_EBC_BRAKE_CMD_MODE_MEDIUM_BRAKING, 89.1, RPM_60KMH);
    r.in.bus_current_A = 52.6;
    r.in.phase_current_A = 178.2;
    step(&r);
    assert_float_equal(r.out.bus_voltage_V, 72.0, EPS);
    assert_float_equal(r.out.bus_current_A, 52.6, EPS);
    assert_float_equal(r.out.power_W, 3787.2, 1e-9);
    assert_float_equal(r.out.torque_actual_Nm, 89.1, 1e-9);
    assert_float_equal(r.out.energy_Wh, 0.0, EPS);

    rig_init(&r, &c, ECBS_EBC_BRAKE_CMD_MODE_MEDIUM_BRAKING, 50.0, RPM_60KMH);
    r.in.bus_current_A = 50.0;
    steps(&r, 101);
    assert_float_equal(r.out.energy_Wh, 1.0, 1e-9);
    r.now_us += 1000000u - STEP_us; /* next step 1 s after the last */
    step(&r);
    assert_float_equal(r.out.energy_Wh, 1.1, 1e-9);
    r.in.sense_rx = RX_TIMEOUT;
    steps(&r, 10);
    assert_float_equal(r.out.energy_Wh, 1.1, 1e-9);
}

/*
 * Cases: a clock that goes backwards (a caller's bug) is held at the last
 * step: FAULT recovery does not finish early (its timer would wrap), no
 * energy is integrated for the backward step, and time resumes from there.
 */
static void test_clock_backwards(void **state)
{
    (void)state;
    gen_cfg_t c = fast();
    rig_t r;
    rig_init(&r, &c, ECBS_EBC_BRAKE_CMD_MODE_MEDIUM_BRAKING, 50.0, RPM_OMEGA_31_4);
    r.in.bus_current_A = 50.0;
    step(&r); /* sensing received once: its loss is SENSE_LOST at once */
    r.in.sense_rx = RX_TIMEOUT;
    step(&r);
    r.in.sense_rx = RX_OK;
    step(&r); /* causes clear here: 100 ms to go */
    double e = r.out.energy_Wh;
    r.now_us -= 500000u; /* 0.5 s back */
    step(&r);
    assert_int_equal(r.out.state, ECBS_GEN_STATUS_STATE_FAULT);
    assert_float_equal(r.out.energy_Wh, e, 1e-12);
    steps(&r, 9); /* all still behind the held clock: no time has passed since the clear */
    assert_int_equal(r.out.state, ECBS_GEN_STATUS_STATE_FAULT);
}

/*
 * Cases: start-up with no frame yet (all sources RX_TIMEOUT): within the
 * start-up grace (2000 ms from the first step) no fault bit, no fault event,
 * state IDLE with the power stage off and setpoint 0; the step at 2000 ms has
 * all three loss bits, FAULT (SENSE_LOST), three events. A source that comes
 * within the grace and goes again is lost at once, the others keep their
 * grace; sources that arrive within the grace: no fault at all.
 */
static void test_startup_grace(void **state)
{
    (void)state;
    gen_cfg_t c = defaults();
    rig_t r;
    rig_init(&r, &c, ECBS_EBC_BRAKE_CMD_MODE_MEDIUM_BRAKING, 80.0, RPM_OMEGA_31_4);
    r.in.cmd_rx = r.in.sense_rx = r.in.bms_rx = RX_TIMEOUT;
    steps(&r, 200); /* 0 .. 1990 ms after the first step */
    assert_int_equal(r.out.faults, 0);
    assert_int_equal(r.g.fault_count, 0);
    assert_int_equal(r.out.state, ECBS_GEN_STATUS_STATE_IDLE);
    assert_false(r.out.enable);
    assert_float_equal(r.out.phase_current_setpoint_A, 0.0, 0.0);
    assert_float_equal(r.out.torque_available_Nm, 0.0, 0.0);
    step(&r); /* 2000 ms: a source that never came is a fault */
    assert_int_equal(r.out.state, ECBS_GEN_STATUS_STATE_FAULT);
    assert_false(r.out.enable);
    assert_int_equal(r.out.faults, GEN_FAULT_CMD_LOST | GEN_FAULT_SENSE_LOST | GEN_FAULT_BMS_LOST);
    assert_int_equal(r.g.fault_count, 3);

    /* The sensing and the command within the grace, the sensing lost again: SENSE_LOST at once, BMS still
       excused; the command follows, no regen without the BMS's limits (bms_lost_charge_A = 0). */
    rig_init(&r, &c, ECBS_EBC_BRAKE_CMD_MODE_MEDIUM_BRAKING, 80.0, RPM_OMEGA_31_4);
    r.in.bms_rx = RX_TIMEOUT;
    steps(&r, 10);
    assert_int_equal(r.out.faults, 0);
    assert_int_equal(r.out.state, ECBS_GEN_STATUS_STATE_REGENERATING);
    assert_float_equal(r.out.phase_current_setpoint_A, 0.0, EPS);
    r.in.sense_rx = RX_TIMEOUT;
    step(&r);
    assert_int_equal(r.out.faults, GEN_FAULT_SENSE_LOST);
    assert_int_equal(r.out.state, ECBS_GEN_STATUS_STATE_FAULT);

    /* Every source within the grace, at 1500 ms: no fault, then regenerating on the BMS's limits. */
    rig_init(&r, &c, ECBS_EBC_BRAKE_CMD_MODE_MEDIUM_BRAKING, 80.0, RPM_OMEGA_31_4);
    r.in.cmd_rx = r.in.sense_rx = r.in.bms_rx = RX_TIMEOUT;
    steps(&r, 150);
    r.in.cmd_rx = r.in.sense_rx = r.in.bms_rx = RX_OK;
    steps(&r, 200);
    assert_int_equal(r.g.fault_count, 0);
    assert_int_equal(r.out.state, ECBS_GEN_STATUS_STATE_REGENERATING);
    assert_float_equal(r.out.phase_current_setpoint_A, 160.0, EPS);

    /* A frame with bad values is no absence: an implausible command is a fault at once, grace or not. */
    rig_init(&r, &c, 99, 80.0, RPM_OMEGA_31_4);
    step(&r);
    assert_int_equal(r.out.faults, GEN_FAULT_CMD_INVALID);

    /* startup_grace_ms = 0: the old behaviour, every missing source a fault at the first step. */
    c.startup_grace_ms = 0.0;
    rig_init(&r, &c, ECBS_EBC_BRAKE_CMD_MODE_ACCELERATION, 0.0, 0.0);
    r.in.cmd_rx = r.in.sense_rx = r.in.bms_rx = RX_TIMEOUT;
    step(&r);
    assert_int_equal(r.out.state, ECBS_GEN_STATUS_STATE_FAULT);
    assert_int_equal(r.out.faults, GEN_FAULT_CMD_LOST | GEN_FAULT_SENSE_LOST | GEN_FAULT_BMS_LOST);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_cfg_defaults),
        cmocka_unit_test(test_cfg_check_rejects),
        cmocka_unit_test(test_capability_curve),
        cmocka_unit_test(test_defaults_do_not_clip_table_v),
        cmocka_unit_test(test_states_follow_mode),
        cmocka_unit_test(test_slew),
        cmocka_unit_test(test_limit_phase_current),
        cmocka_unit_test(test_limit_power),
        cmocka_unit_test(test_limit_bms),
        cmocka_unit_test(test_limit_low_speed),
        cmocka_unit_test(test_over_temperature),
        cmocka_unit_test(test_over_voltage),
        cmocka_unit_test(test_limits_combined),
        cmocka_unit_test(test_cmd_loss_ramp),
        cmocka_unit_test(test_cmd_invalid_and_ebc_fault),
        cmocka_unit_test(test_sense_lost_and_overcurrent),
        cmocka_unit_test(test_recovery_hold_names_cause),
        cmocka_unit_test(test_status_and_energy),
        cmocka_unit_test(test_startup_grace),
        cmocka_unit_test(test_clock_backwards),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
