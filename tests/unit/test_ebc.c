/*
 * test_ebc.c - the EBC logic (nodes/ebc/ebc.c) and its parameter table.
 *
 * Expected numbers are worked out from the formulas in the comments, with
 * Table IV geometry: m = 180 kg, b/L = 0.50, h = 0.52 m, L = 1.35 m,
 * g = 9.80665 m/s^2, r = 0.30 m, k = 0.89, eta_g = 0.85, eta_c = 0.90.
 * Default lever characteristic: dead band 5 %, linear to 8 m/s^2 at 100 %,
 * so lever p % gives d = 8 (p - 5) / 95 and d needs p = 5 + 95 d / 8.
 */
#include <errno.h>
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "nodes/ebc/ebc.h"
#include "params.h"

#define STEP_us 10000u /* the 10 ms cycle */

/* Lever travel for a demanded deceleration d with the default characteristic. */
#define LEVER_FOR(d) (5.0 + 95.0 * (d) / 8.0)

/* Wf/W(3) = 0.5 + 0.52*3/(1.35*9.80665) = 0.5 + 1.56/13.23898 = 0.617834 */
#define WF_AT_3 0.617834
/* share = 0.89 * 0.617834 = 0.549872; F_total = 180 * 3 = 540 N; F_regen = 296.931 N; T = 89.079 N*m */
#define SHARE_AT_3  0.549872
#define FTOT_AT_3   540.0
#define FREGEN_AT_3 296.931
#define T_AT_3      89.079

typedef struct {
    ebc_cfg_t cfg;
    ebc_t s;
    ebc_in_t in;
    ebc_out_t out;
    uint64_t t_us;
} fx_t;

/* Every input healthy, lever released, 40 km/h, generator able to give 200 N*m, BMS accepting 100 A. */
static void healthy_inputs(ebc_in_t *in)
{
    memset(in, 0, sizeof(*in));
    in->rider_rx = RX_OK;
    in->wheel_rx = RX_OK;
    in->front_speed_kmh = 40.0;
    in->rear_speed_kmh = 40.0;
    in->gen_rx = RX_OK;
    in->gen_bus_rx = RX_OK;
    in->gen_bus_voltage_V = 72.0;
    in->gen_torque_available_Nm = 200.0;
    in->gen_state = 1;
    in->bms_rx = RX_OK;
    in->bms_charge_current_limit_A = 100.0;
    in->bms_charge_pack = 1;
}

static void fx_start(fx_t *f)
{
    ebc_init(&f->s, &f->cfg);
    healthy_inputs(&f->in);
    f->t_us = 0;
    ebc_step(&f->s, &f->in, f->t_us, &f->out);
}

/*
 * Fresh fixture with defaults, except no lever filter and no lever-rate
 * emergency trigger (a lever step lands in one cycle as the mode it asks for)
 * and the slew far away.
 */
static void fx_fast(fx_t *f)
{
    memset(f, 0, sizeof(*f));
    ebc_cfg_default(&f->cfg);
    f->cfg.lever_filter_ms = 0.0;
    f->cfg.emergency_rate_pct_per_s = 100000.0;
    f->cfg.regen_slew_up_Nm_per_s = 100000.0;
    f->cfg.regen_slew_down_Nm_per_s = 100000.0;
}

/* fx_fast() then fx_start(): the usual fresh, healthy, released start. */
static void fx_fast_start(fx_t *f)
{
    fx_fast(f);
    fx_start(f);
}

/* fx_fast(), but nothing received yet (every input RX_TIMEOUT), first step at t = 0. */
static void fx_start_silent(fx_t *f)
{
    fx_fast(f);
    ebc_init(&f->s, &f->cfg);
    memset(&f->in, 0, sizeof(f->in));
    f->in.rider_rx = f->in.wheel_rx = f->in.gen_rx = f->in.gen_bus_rx = f->in.bms_rx = RX_TIMEOUT;
    f->t_us = 0;
    ebc_step(&f->s, &f->in, 0, &f->out);
}

/*
 * Both wheels (and so the vehicle) at @v_kmh: a jump no motorcycle makes in
 * one cycle, so the slip reference is moved along with it, as if the vehicle
 * had braked down to that speed.
 */
static void set_speed(fx_t *f, double v_kmh)
{
    f->in.front_speed_kmh = f->in.rear_speed_kmh = v_kmh;
    f->s.v_est_kmh = v_kmh;
}

static void run(fx_t *f, int n)
{
    for (int i = 0; i < n; i++) {
        f->t_us += STEP_us;
        ebc_step(&f->s, &f->in, f->t_us, &f->out);
    }
}

/* One step @dt_us after the last one, off the 10 ms grid. */
static void step_after(fx_t *f, uint64_t dt_us)
{
    f->t_us += dt_us;
    ebc_step(&f->s, &f->in, f->t_us, &f->out);
}

/* Brake at demand d, decelerating at d as measured, one step. */
static void brake(fx_t *f, double d)
{
    f->in.lever1_pct = f->in.lever2_pct = LEVER_FOR(d);
    f->in.accel_mps2 = -d;
    run(f, 1);
}

/* brake() @n times at demand @d. */
static void brake_n(fx_t *f, double d, int n)
{
    for (int i = 0; i < n; i++)
        brake(f, d);
}

/* Both lever channels at @pct, one step. */
static void lever_step(fx_t *f, double pct)
{
    f->in.lever1_pct = f->in.lever2_pct = pct;
    run(f, 1);
}

/*
 * Cases: parameter defaults come from the table (k 0.89, Table IV mass);
 * the defaults pass the cross checks; swapped hysteresis thresholds, throttle
 * thresholds and fade speeds are refused with a message naming both keys;
 * emergency above the characteristic's maximum is refused; an out-of-range
 * value through params_set() names the key.
 */
static void test_cfg(void **state)
{
    (void)state;
    ebc_cfg_t cfg;
    char err[200] = "";

    ebc_cfg_default(&cfg);
    assert_float_equal(cfg.alloc_margin_k, 0.89, 1e-12);
    assert_float_equal(cfg.veh.mass_kg, 180.0, 1e-12);
    assert_float_equal(cfg.veh.wheel_radius_m, 0.30, 1e-12);
    assert_false(cfg.single_motor_baseline);
    assert_int_equal(ebc_cfg_check(&cfg, err, sizeof(err)), 0);

    cfg.medium_off_mps2 = 2.5; /* above medium_on = 2.0 */
    assert_int_equal(ebc_cfg_check(&cfg, err, sizeof(err)), -EINVAL);
    assert_non_null(strstr(err, "medium_off_mps2"));
    assert_non_null(strstr(err, "medium_on_mps2"));

    ebc_cfg_default(&cfg);
    cfg.throttle_off_pct = 6.0;
    assert_int_equal(ebc_cfg_check(&cfg, err, sizeof(err)), -EINVAL);
    assert_non_null(strstr(err, "throttle_off_pct"));

    ebc_cfg_default(&cfg);
    cfg.fade_end_kmh = 9.0;
    assert_int_equal(ebc_cfg_check(&cfg, err, sizeof(err)), -EINVAL);
    assert_non_null(strstr(err, "fade_end_kmh"));

    ebc_cfg_default(&cfg);
    cfg.decel_max_mps2 = 4.0; /* emergency_on 5.0 unreachable */
    assert_int_equal(ebc_cfg_check(&cfg, err, sizeof(err)), -EINVAL);
    assert_non_null(strstr(err, "decel_max_mps2"));

    ebc_cfg_default(&cfg);
    assert_int_equal(
        params_set(ebc_param_defs, ebc_param_count, &cfg, "alloc_margin_k=1.5", err, sizeof(err)), -EINVAL);
    assert_non_null(strstr(err, "alloc_margin_k"));
    assert_int_equal(
        params_set(ebc_param_defs, ebc_param_count, &cfg, "ebc.single_motor_baseline=yes", err, sizeof(err)),
        0);
    assert_true(cfg.single_motor_baseline);
}

/*
 * Cases: the paper's numbers at 3 m/s^2 - Wf/W = 0.618 (eq. 11), share
 * k*Wf/W = 0.55, F_total = m*a = 540 N (eq. 7), regen torque request
 * 0.55*540*0.30 = 89.08 N*m; mode MEDIUM, rear cut; hydraulic = F_total
 * while the generator reports no torque, and 540 - 296.93 = 243.07 N once it
 * reports the full request; the commanded share on the bus equals the target.
 */
static void test_allocation_at_3mps2(void **state)
{
    (void)state;
    fx_t f;
    fx_fast_start(&f);

    brake(&f, 3.0);
    assert_float_equal(f.out.decel_demand_mps2, 3.0, 1e-9);
    assert_float_equal(f.out.share_target / f.cfg.alloc_margin_k, WF_AT_3, 1e-6);
    assert_float_equal(f.out.share_target, SHARE_AT_3, 1e-6);
    assert_float_equal(f.out.force_total_N, FTOT_AT_3, 1e-9);
    assert_float_equal(f.out.regen_torque_req_Nm, T_AT_3, 1e-3);
    assert_float_equal(f.out.regen_share, SHARE_AT_3, 1e-6);
    assert_int_equal(f.out.mode, ECBS_EBC_BRAKE_CMD_MODE_MEDIUM_BRAKING);
    assert_int_equal(f.out.rear_mode, ECBS_EBC_REAR_MOTOR_LIMIT_REAR_MODE_CUTOFF);
    assert_float_equal(f.out.rear_torque_limit_Nm, 0.0, 0.0);
    assert_float_equal(f.out.rear_regen_torque_req_Nm, 0.0, 0.0);
    assert_float_equal(f.out.force_hydraulic_req_N, FTOT_AT_3, 1e-9);

    f.in.gen_torque_actual_Nm = f.out.regen_torque_req_Nm;
    brake(&f, 3.0);
    assert_float_equal(f.out.force_hydraulic_req_N, FTOT_AT_3 - FREGEN_AT_3, 1e-3);
    assert_int_equal(f.out.hb_state, ECBS_EBC_HEARTBEAT_STATE_RUNNING);
    assert_int_equal(f.out.fault_code, ECBS_EBC_HEARTBEAT_FAULT_CODE_NONE);
    assert_int_equal(f.out.fault_count, 0);
}

/*
 * Cases: the generator falls short (reports 30 N*m of 89 requested): the
 * hydraulic request fills in 540 - 30/0.30 = 440 N; it reports more than the
 * demand (release lag): hydraulic 0, never negative.
 */
static void test_hydraulic_fill_in(void **state)
{
    (void)state;
    fx_t f;
    fx_fast_start(&f);

    f.in.gen_torque_actual_Nm = 30.0;
    brake(&f, 3.0);
    assert_float_equal(f.out.regen_torque_req_Nm, T_AT_3, 1e-3);
    assert_float_equal(f.out.force_hydraulic_req_N, 440.0, 1e-9);

    f.in.gen_torque_actual_Nm = 180.0; /* 600 N > 540 N */
    brake(&f, 3.0);
    assert_float_equal(f.out.force_hydraulic_req_N, 0.0, 0.0);
}

/*
 * Cases, each cap alone at 3 m/s^2 (demand 89.08 N*m):
 *  - generator available 40 N*m -> request 40;
 *  - regen_torque_max_Nm 50 -> 50;
 *  - BMS 10 A at 72 V, 36 km/h: 720 W / (0.85*0.90) = 941.18 W, / 10 m/s =
 *    94.118 N, * 0.30 = 28.235 N*m;
 *  - the same with the measured bus voltage 80 V: 800 W -> 31.373 N*m, and
 *    back to the nominal 72 V when GEN_BusStatus is missing (not a fault);
 *  - BMS with no charge pack -> 0;
 *  - friction mu 0.3 with 3 m/s^2 measured: 0.8*0.3*0.617834*180*9.80665 =
 *    261.74 N -> 78.523 N*m.
 */
static void test_caps(void **state)
{
    (void)state;
    fx_t f;

    fx_fast_start(&f);
    f.in.gen_torque_available_Nm = 40.0;
    brake(&f, 3.0);
    assert_float_equal(f.out.regen_torque_req_Nm, 40.0, 1e-9);

    fx_fast(&f);
    f.cfg.regen_torque_max_Nm = 50.0;
    fx_start(&f);
    brake(&f, 3.0);
    assert_float_equal(f.out.regen_torque_req_Nm, 50.0, 1e-9);

    fx_fast_start(&f);
    f.in.bms_charge_current_limit_A = 10.0;
    set_speed(&f, 36.0);
    brake(&f, 3.0);
    assert_float_equal(f.out.regen_torque_req_Nm, 28.235294, 1e-5);
    f.in.gen_bus_voltage_V = 80.0; /* measured bus voltage: 800 W / 0.765 / 10 m/s * 0.30 = 31.373 N*m */
    brake(&f, 3.0);
    assert_float_equal(f.out.regen_torque_req_Nm, 31.372549, 1e-5);
    f.in.gen_bus_rx = RX_TIMEOUT; /* no measurement: nominal 72 V again, and no fault */
    brake(&f, 3.0);
    assert_float_equal(f.out.regen_torque_req_Nm, 28.235294, 1e-5);
    assert_int_equal(f.out.fault_count, 0);
    f.in.bms_charge_pack = 0;
    brake(&f, 3.0);
    assert_float_equal(f.out.regen_torque_req_Nm, 0.0, 0.0);
    assert_float_equal(f.out.force_hydraulic_req_N, FTOT_AT_3, 1e-9);

    fx_fast(&f);
    f.cfg.mu_est = 0.3;
    fx_start(&f);
    brake(&f, 3.0);
    assert_float_equal(f.out.regen_torque_req_Nm, 78.523092, 1e-5);
}

/*
 * Cases: the BMS cap's speed floor - at 2 km/h (0.556 m/s, below the 1 m/s
 * floor, fade moved out of the way) 1 A at 72 V gives 94.118 W / 1 m/s =
 * 94.118 N -> 28.235 N*m, not the 50.8 N*m the true speed would give.
 */
static void test_bms_cap_speed_floor(void **state)
{
    (void)state;
    fx_t f;
    fx_fast(&f);
    f.cfg.fade_start_kmh = 1.0;
    f.cfg.fade_end_kmh = 0.5;
    fx_start(&f);
    f.in.bms_charge_current_limit_A = 1.0;
    set_speed(&f, 2.0);
    brake(&f, 3.0);
    assert_float_equal(f.out.regen_torque_req_Nm, 28.235294, 1e-5);
}

/*
 * Cases: low-speed fade - 8 km/h and above full regen; at 5 km/h half
 * ((5-2)/(8-2) = 0.5 -> 44.54 N*m); at 2 km/h and below none, the hydraulic
 * request carries the whole 540 N so the stop still finishes.
 */
static void test_low_speed_fade(void **state)
{
    (void)state;
    fx_t f;
    fx_fast_start(&f);

    set_speed(&f, 8.0);
    brake(&f, 3.0);
    assert_float_equal(f.out.regen_torque_req_Nm, T_AT_3, 1e-3);
    set_speed(&f, 5.0);
    brake(&f, 3.0);
    assert_float_equal(f.out.regen_torque_req_Nm, T_AT_3 / 2.0, 1e-3);
    set_speed(&f, 2.0);
    brake(&f, 3.0);
    assert_float_equal(f.out.regen_torque_req_Nm, 0.0, 0.0);
    assert_float_equal(f.out.force_hydraulic_req_N, FTOT_AT_3, 1e-9);
}

/*
 * Cases: rider-feel slew with the defaults (600 N*m/s up, 1500 down):
 * from 0 a 3 m/s^2 demand rises 6 N*m per 10 ms step (6, 12, ... 30 after
 * five) and reaches 89.08 after 150 ms; easing the lever to 1 m/s^2 (demand
 * 0.89*Wf/W(1)*180*0.30 = 0.479957*54 = 25.918 N*m) falls 15 N*m per step
 * (74.08, 59.08, ...); a cap is not slewed (generator availability drops to
 * 10 N*m -> 10 at once); releasing the lever ends regen at once.
 */
static void test_slew(void **state)
{
    (void)state;
    fx_t f;
    memset(&f, 0, sizeof(f));
    ebc_cfg_default(&f.cfg);
    f.cfg.lever_filter_ms = 0.0;
    f.cfg.emergency_rate_pct_per_s = 100000.0;
    fx_start(&f);

    brake(&f, 3.0);
    assert_float_equal(f.out.regen_torque_req_Nm, 6.0, 1e-9);
    brake_n(&f, 3.0, 4);
    assert_float_equal(f.out.regen_torque_req_Nm, 30.0, 1e-9);
    brake_n(&f, 3.0, 10);
    assert_float_equal(f.out.regen_torque_req_Nm, T_AT_3, 1e-3);

    brake(&f, 1.0);
    assert_float_equal(f.out.regen_torque_req_Nm, T_AT_3 - 15.0, 1e-3);
    brake(&f, 1.0);
    assert_float_equal(f.out.regen_torque_req_Nm, T_AT_3 - 30.0, 1e-3);
    brake_n(&f, 1.0, 5);
    assert_float_equal(f.out.regen_torque_req_Nm, 25.9177, 1e-3);

    f.in.gen_torque_available_Nm = 10.0;
    brake(&f, 1.0);
    assert_float_equal(f.out.regen_torque_req_Nm, 10.0, 1e-9);

    brake(&f, 0.0);
    assert_float_equal(f.out.regen_torque_req_Nm, 0.0, 0.0);
    assert_int_equal(f.out.mode, ECBS_EBC_BRAKE_CMD_MODE_CRUISING);
}

/*
 * Cases: slip guard - 15 % front slip (34 vs 40 km/h) cuts regen to 0 in
 * the same step and counts one slip event; the hydraulic request takes the
 * whole 540 N; 7 % (between release 5 % and threshold 10 %) keeps regen at 0;
 * back to 0 % the ceiling ramps at 200 N*m/s: 2 N*m after one step, 20 after
 * ten; a second cut counts a second event; slip is not computed below
 * 5 km/h (front 0, rear 4 km/h leaves regen alone - the fade owns that range).
 */
static void test_slip_guard(void **state)
{
    (void)state;
    fx_t f;
    fx_fast_start(&f);

    brake(&f, 3.0);
    assert_float_equal(f.out.regen_torque_req_Nm, T_AT_3, 1e-3);

    f.in.front_speed_kmh = 34.0;
    brake(&f, 3.0);
    assert_float_equal(f.out.slip, 0.15, 1e-9);
    assert_float_equal(f.out.regen_torque_req_Nm, 0.0, 0.0);
    assert_float_equal(f.out.force_hydraulic_req_N, FTOT_AT_3, 1e-9);
    assert_int_equal(f.s.slip_events, 1);

    f.in.front_speed_kmh = 37.2; /* 7 % */
    brake(&f, 3.0);
    assert_float_equal(f.out.regen_torque_req_Nm, 0.0, 0.0);

    f.in.front_speed_kmh = 40.0;
    brake(&f, 3.0);
    assert_float_equal(f.out.regen_torque_req_Nm, 2.0, 1e-9);
    brake_n(&f, 3.0, 9);
    assert_float_equal(f.out.regen_torque_req_Nm, 20.0, 1e-9);

    f.in.front_speed_kmh = 30.0;
    brake(&f, 3.0);
    assert_float_equal(f.out.regen_torque_req_Nm, 0.0, 0.0);
    assert_int_equal(f.s.slip_events, 2);
    /* Slip is not a fault. */
    assert_int_equal(f.out.fault_count, 0);

    fx_fast(&f);
    f.cfg.fade_start_kmh = 1.0;
    f.cfg.fade_end_kmh = 0.5;
    fx_start(&f);
    set_speed(&f, 4.0);
    f.in.front_speed_kmh = 0.0;
    brake(&f, 3.0);
    assert_float_equal(f.out.slip, 0.0, 0.0);
    assert_true(f.out.regen_torque_req_Nm > 0.0);
}

/*
 * Cases: the learned restore ceiling - a cut at 89.08 N*m (slip 15 %) lets
 * regen come back only to 0.7 * 89.08 = 62.355 N*m: after 40 steps of
 * 2 N*m it sits at 62.355, not 80; 1 s after the last slipping step the ramp
 * goes on (62.355 + 2 per step) to the full 89.08; a slip while restoring
 * (at 20 N*m) learns 0.7 * 20 = 14 N*m.
 */
static void test_slip_learned_ceiling(void **state)
{
    (void)state;
    fx_t f;
    fx_fast_start(&f);

    brake(&f, 3.0);
    f.in.front_speed_kmh = 34.0;
    brake(&f, 3.0); /* the last slipping step: hold until +1000 ms */
    f.in.front_speed_kmh = 40.0;
    brake_n(&f, 3.0, 40);
    assert_float_equal(f.out.regen_torque_req_Nm, 0.7 * T_AT_3, 1e-3);
    brake_n(&f, 3.0, 58); /* 980 ms after the slip */
    assert_float_equal(f.out.regen_torque_req_Nm, 0.7 * T_AT_3, 1e-3);
    brake(&f, 3.0); /* 990 ms */
    brake(&f, 3.0); /* 1000 ms: the hold is over, the ramp goes on */
    assert_float_equal(f.out.regen_torque_req_Nm, 0.7 * T_AT_3 + 2.0, 1e-3);
    brake_n(&f, 3.0, 20);
    assert_float_equal(f.out.regen_torque_req_Nm, T_AT_3, 1e-3);

    /* A second slip while restoring: learned from the torque it had reached. */
    f.in.front_speed_kmh = 34.0;
    brake(&f, 3.0);
    f.in.front_speed_kmh = 40.0;
    brake_n(&f, 3.0, 10); /* 20 N*m */
    f.in.front_speed_kmh = 34.0;
    brake(&f, 3.0);
    assert_float_equal(f.s.slip_learned_Nm, 14.0, 1e-9);
    f.in.front_speed_kmh = 40.0;
    brake_n(&f, 3.0, 20);
    assert_float_equal(f.out.regen_torque_req_Nm, 14.0, 1e-9);
}

/*
 * Cases: the slip reference - both wheels drop from 40 to 30 / 32 km/h in
 * one step while the vehicle decelerates at 3 m/s^2 (both slipping): the
 * reference falls only by (3 + 1 margin) * 0.01 s * 3.6 = 0.144 km/h to
 * 39.856, slip (39.856 - 30) / 39.856 = 0.2473 -> regen cut (the faster wheel
 * alone would say 6.25 %); an accelerometer reading +5 m/s^2 with the wheels
 * steady at 40 km/h for 1 s does not lift the reference (no false slip); a
 * stop at 3 m/s^2 measured as only 2.5 (bias 0.5 < margin) keeps the slip 0.
 */
static void test_slip_reference(void **state)
{
    (void)state;
    fx_t f;
    fx_fast_start(&f);
    brake(&f, 3.0);
    assert_float_equal(f.out.regen_torque_req_Nm, T_AT_3, 1e-3);
    f.in.front_speed_kmh = 30.0;
    f.in.rear_speed_kmh = 32.0;
    brake(&f, 3.0);
    assert_float_equal(f.out.slip, (39.856 - 30.0) / 39.856, 1e-6);
    assert_float_equal(f.out.regen_torque_req_Nm, 0.0, 0.0);

    fx_fast_start(&f);
    f.in.accel_mps2 = 5.0;
    run(&f, 100);
    assert_float_equal(f.out.slip, 0.0, 0.0);
    assert_float_equal(f.s.v_est_kmh, 40.0, 1e-9);

    fx_fast_start(&f);
    f.in.lever1_pct = f.in.lever2_pct = LEVER_FOR(3.0);
    f.in.accel_mps2 = -2.5;
    for (int i = 0; i < 100; i++) {
        f.in.front_speed_kmh = f.in.rear_speed_kmh = 40.0 - 3.0 * 3.6 * 0.01 * (i + 1);
        run(&f, 1);
        assert_float_equal(f.out.slip, 0.0, 1e-12);
    }
    assert_true(f.out.regen_torque_req_Nm > 80.0);
}

static void expect_mode(fx_t *f, double d, double throttle, ecbs_ebc_brake_cmd_mode_t mode)
{
    f->in.throttle_pct = throttle;
    brake(f, d);
    assert_int_equal(f->out.mode, mode);
}

/*
 * Cases, every Table II transition and its hysteresis band (rate trigger off):
 * CRUISING -> ACCELERATION at throttle 10 %, held at 4 % (band 3..5), back at
 * 2 %, not entered at 4 %; brake over throttle (lever 1 m/s^2 with throttle
 * 50 % -> LIGHT, rear REDUCED at 0.5*250 = 125 N*m); LIGHT -> MEDIUM at 2.0,
 * held at 1.8 (band 1.6..2.0), LIGHT at 1.5, not re-entered at 1.8; MEDIUM ->
 * EMERGENCY at 5.0, held at 4.5 (band 4.2..5.0), MEDIUM at 4.0; LIGHT held at
 * 0.07 (band 0.05..0.10), ended at 0.03; LIGHT -> EMERGENCY and EMERGENCY ->
 * CRUISING / ACCELERATION in one step; rear limit per mode (TRACTION 250,
 * CUTOFF 0 in MEDIUM and EMERGENCY).
 */
static void test_modes_and_hysteresis(void **state)
{
    (void)state;
    fx_t f;
    fx_fast_start(&f);
    assert_int_equal(f.out.mode, ECBS_EBC_BRAKE_CMD_MODE_CRUISING);

    expect_mode(&f, 0.0, 10.0, ECBS_EBC_BRAKE_CMD_MODE_ACCELERATION);
    assert_int_equal(f.out.rear_mode, ECBS_EBC_REAR_MOTOR_LIMIT_REAR_MODE_TRACTION);
    assert_float_equal(f.out.rear_torque_limit_Nm, 250.0, 0.0);
    assert_float_equal(f.out.regen_torque_req_Nm, 0.0, 0.0);
    assert_float_equal(f.out.force_total_N, 0.0, 0.0);
    expect_mode(&f, 0.0, 4.0, ECBS_EBC_BRAKE_CMD_MODE_ACCELERATION);
    expect_mode(&f, 0.0, 2.0, ECBS_EBC_BRAKE_CMD_MODE_CRUISING);
    assert_int_equal(f.out.rear_mode, ECBS_EBC_REAR_MOTOR_LIMIT_REAR_MODE_TRACTION);
    expect_mode(&f, 0.0, 4.0, ECBS_EBC_BRAKE_CMD_MODE_CRUISING);

    expect_mode(&f, 1.0, 50.0, ECBS_EBC_BRAKE_CMD_MODE_LIGHT_BRAKING);
    assert_int_equal(f.out.rear_mode, ECBS_EBC_REAR_MOTOR_LIMIT_REAR_MODE_REDUCED);
    assert_float_equal(f.out.rear_torque_limit_Nm, 125.0, 1e-9);
    expect_mode(&f, 2.0, 0.0, ECBS_EBC_BRAKE_CMD_MODE_MEDIUM_BRAKING);
    assert_int_equal(f.out.rear_mode, ECBS_EBC_REAR_MOTOR_LIMIT_REAR_MODE_CUTOFF);
    expect_mode(&f, 1.8, 0.0, ECBS_EBC_BRAKE_CMD_MODE_MEDIUM_BRAKING);
    expect_mode(&f, 1.5, 0.0, ECBS_EBC_BRAKE_CMD_MODE_LIGHT_BRAKING);
    expect_mode(&f, 1.8, 0.0, ECBS_EBC_BRAKE_CMD_MODE_LIGHT_BRAKING);
    expect_mode(&f, 2.0, 0.0, ECBS_EBC_BRAKE_CMD_MODE_MEDIUM_BRAKING);
    expect_mode(&f, 5.0, 0.0, ECBS_EBC_BRAKE_CMD_MODE_EMERGENCY_BRAKING);
    assert_int_equal(f.out.rear_mode, ECBS_EBC_REAR_MOTOR_LIMIT_REAR_MODE_CUTOFF);
    assert_float_equal(f.out.rear_torque_limit_Nm, 0.0, 0.0);
    expect_mode(&f, 4.5, 0.0, ECBS_EBC_BRAKE_CMD_MODE_EMERGENCY_BRAKING);
    expect_mode(&f, 4.0, 0.0, ECBS_EBC_BRAKE_CMD_MODE_MEDIUM_BRAKING);
    expect_mode(&f, 4.5, 0.0, ECBS_EBC_BRAKE_CMD_MODE_MEDIUM_BRAKING);
    expect_mode(&f, 1.0, 0.0, ECBS_EBC_BRAKE_CMD_MODE_LIGHT_BRAKING);
    expect_mode(&f, 0.07, 0.0, ECBS_EBC_BRAKE_CMD_MODE_LIGHT_BRAKING);
    expect_mode(&f, 0.03, 0.0, ECBS_EBC_BRAKE_CMD_MODE_CRUISING);
    expect_mode(&f, 0.07, 0.0, ECBS_EBC_BRAKE_CMD_MODE_CRUISING); /* inside the band: not re-entered */
    expect_mode(&f, 1.0, 0.0, ECBS_EBC_BRAKE_CMD_MODE_LIGHT_BRAKING);
    expect_mode(&f, 6.0, 0.0, ECBS_EBC_BRAKE_CMD_MODE_EMERGENCY_BRAKING);
    expect_mode(&f, 0.0, 0.0, ECBS_EBC_BRAKE_CMD_MODE_CRUISING);
    expect_mode(&f, 6.0, 0.0, ECBS_EBC_BRAKE_CMD_MODE_EMERGENCY_BRAKING);
    expect_mode(&f, 0.0, 20.0, ECBS_EBC_BRAKE_CMD_MODE_ACCELERATION);
    /* Inside the dead band: no demand at all. */
    lever_step(&f, 4.9);
    assert_float_equal(f.out.decel_demand_mps2, 0.0, 0.0);
}

/*
 * Cases: emergency by lever rate - 0 -> 30 % in one 10 ms step (3000 %/s,
 * threshold 500) is EMERGENCY although 30 % is only 8*25/95 = 2.105 m/s^2
 * (MEDIUM); held for 500 ms (still EMERGENCY at 490 ms), then MEDIUM; the
 * same travel squeezed at 1 % per step (100 %/s) never reaches EMERGENCY;
 * releasing ends the hold at once.
 */
static void test_emergency_by_rate(void **state)
{
    (void)state;
    fx_t f;
    fx_fast(&f);
    f.cfg.emergency_rate_pct_per_s = 500.0; /* the default */
    fx_start(&f);

    lever_step(&f, 30.0);
    assert_float_equal(f.out.decel_demand_mps2, 2.105263, 1e-6);
    assert_int_equal(f.out.mode, ECBS_EBC_BRAKE_CMD_MODE_EMERGENCY_BRAKING);
    run(&f, 49); /* 490 ms after the trigger */
    assert_int_equal(f.out.mode, ECBS_EBC_BRAKE_CMD_MODE_EMERGENCY_BRAKING);
    run(&f, 2);
    assert_int_equal(f.out.mode, ECBS_EBC_BRAKE_CMD_MODE_MEDIUM_BRAKING);

    lever_step(&f, 0.0);
    assert_int_equal(f.out.mode, ECBS_EBC_BRAKE_CMD_MODE_CRUISING);
    for (int p = 1; p <= 30; p++) {
        lever_step(&f, p);
        assert_int_not_equal(f.out.mode, ECBS_EBC_BRAKE_CMD_MODE_EMERGENCY_BRAKING);
    }
    assert_int_equal(f.out.mode, ECBS_EBC_BRAKE_CMD_MODE_MEDIUM_BRAKING);

    lever_step(&f, 0.0);
    lever_step(&f, 30.0);
    assert_int_equal(f.out.mode, ECBS_EBC_BRAKE_CMD_MODE_EMERGENCY_BRAKING);
    lever_step(&f, 0.0);
    assert_int_equal(f.out.mode, ECBS_EBC_BRAKE_CMD_MODE_CRUISING);
}

/*
 * Cases: lever filter (20 ms, bypass 3 %): 10 % -> 12 % (a 2 % change, below
 * the bypass) reads 10 + 2/3 after one 10 ms step (alpha = 10/(20+10)):
 * 10.667 % -> 8*(10.667-5)/95 = 0.47719 m/s^2; then a step to 40.625 %
 * (larger than the bypass) passes at once: 3.0 m/s^2; lever characteristic
 * exponent 2: 52.5 % -> x = 0.5 -> 8*0.25 = 2.0 m/s^2.
 */
static void test_lever_filter_and_curve(void **state)
{
    (void)state;
    fx_t f;
    memset(&f, 0, sizeof(f));
    ebc_cfg_default(&f.cfg);
    fx_start(&f);
    lever_step(&f, 10.0); /* a 10 % jump from 0: bypass */
    assert_float_equal(f.out.decel_demand_mps2, 8.0 * 5.0 / 95.0, 1e-9);
    lever_step(&f, 12.0);
    assert_float_equal(f.out.decel_demand_mps2, 0.477193, 1e-6);
    lever_step(&f, 40.625);
    assert_float_equal(f.out.decel_demand_mps2, 3.0, 1e-9);

    fx_fast(&f);
    f.cfg.lever_curve_exp = 2.0;
    fx_start(&f);
    lever_step(&f, 52.5);
    assert_float_equal(f.out.decel_demand_mps2, 2.0, 1e-9);
}

/*
 * Cases, lever plausibility: channels 30/40 % (10 > 8 % tolerance) for 40 ms
 * are no fault (MEDIUM on their mean, 35 %); at 50 ms a lever fault: mode
 * FAULT, regen 0, rear CUTOFF, heartbeat FAULT with code LEVER_IMPLAUSIBLE and
 * count 1, F_total from the larger channel (40 %: 8*35/95 = 2.947 m/s^2 ->
 * 530.53 N) all hydraulic; channels agree again but lever held 600 ms: still
 * latched; released: clears, CRUISING, RUNNING, count stays 1. A short
 * disagreement (40 ms) then agreement never faults. A channel at 150 % or
 * NaN faults at once.
 */
static void test_lever_plausibility(void **state)
{
    (void)state;
    fx_t f;
    fx_fast_start(&f);

    f.in.lever1_pct = 30.0;
    f.in.lever2_pct = 40.0;
    run(&f, 1); /* disagreement starts at t0 */
    run(&f, 3); /* t0 + 30 ms */
    assert_int_equal(f.out.mode, ECBS_EBC_BRAKE_CMD_MODE_MEDIUM_BRAKING);
    assert_int_equal(f.out.fault_count, 0);
    run(&f, 1); /* 40 ms */
    assert_int_equal(f.out.mode, ECBS_EBC_BRAKE_CMD_MODE_MEDIUM_BRAKING);
    run(&f, 1); /* 50 ms */
    assert_int_equal(f.out.mode, ECBS_EBC_BRAKE_CMD_MODE_FAULT);
    assert_float_equal(f.out.regen_torque_req_Nm, 0.0, 0.0);
    assert_int_equal(f.out.rear_mode, ECBS_EBC_REAR_MOTOR_LIMIT_REAR_MODE_CUTOFF);
    assert_float_equal(f.out.rear_torque_limit_Nm, 0.0, 0.0);
    assert_int_equal(f.out.hb_state, ECBS_EBC_HEARTBEAT_STATE_FAULT);
    assert_int_equal(f.out.fault_code, ECBS_EBC_HEARTBEAT_FAULT_CODE_LEVER_MISMATCH);
    assert_int_equal(f.out.fault_count, 1);
    assert_float_equal(f.out.force_total_N, 530.526316, 1e-5);
    assert_float_equal(f.out.force_hydraulic_req_N, 530.526316, 1e-5);

    f.in.lever1_pct = f.in.lever2_pct = 30.0;
    run(&f, 60);
    assert_int_equal(f.out.mode, ECBS_EBC_BRAKE_CMD_MODE_FAULT);
    lever_step(&f, 0.0);
    assert_int_equal(f.out.mode, ECBS_EBC_BRAKE_CMD_MODE_CRUISING);
    assert_int_equal(f.out.hb_state, ECBS_EBC_HEARTBEAT_STATE_RUNNING);
    assert_int_equal(f.out.fault_code, ECBS_EBC_HEARTBEAT_FAULT_CODE_NONE);
    assert_int_equal(f.out.fault_count, 1);

    f.in.lever1_pct = 30.0;
    f.in.lever2_pct = 40.0;
    run(&f, 4);
    f.in.lever2_pct = 30.0;
    run(&f, 10);
    assert_int_equal(f.out.mode, ECBS_EBC_BRAKE_CMD_MODE_MEDIUM_BRAKING);
    assert_int_equal(f.out.fault_count, 1);

    f.in.lever2_pct = 150.0;
    run(&f, 1);
    assert_int_equal(f.out.mode, ECBS_EBC_BRAKE_CMD_MODE_FAULT);
    assert_int_equal(f.out.fault_count, 2);

    fx_fast_start(&f);
    f.in.lever1_pct = NAN;
    run(&f, 1);
    assert_int_equal(f.out.mode, ECBS_EBC_BRAKE_CMD_MODE_FAULT);
    assert_int_equal(f.out.fault_code, ECBS_EBC_HEARTBEAT_FAULT_CODE_LEVER_MISMATCH);
}

/*
 * Cases: generator status lost (timeout, then E2E error) while braking at
 * 3 m/s^2: regen request 0 at once, the hydraulic request the whole 540 N even
 * though the stale frame fields still say 89 N*m; DEGRADED with GEN_LOST,
 * count 1. Status back with the lever held for 1 s: still latched (lever not
 * released); released: clear at once (healthy long enough), RUNNING, and the
 * next brake application regenerates again. A second loss as RX_ERROR counts
 * again; status back together with the release: latched 490 ms later, clear
 * at 500 ms.
 */
static void test_safe_gen_lost(void **state)
{
    (void)state;
    fx_t f;
    fx_fast_start(&f);

    brake(&f, 3.0);
    f.in.gen_torque_actual_Nm = T_AT_3;
    f.in.gen_rx = RX_TIMEOUT;
    brake(&f, 3.0);
    assert_float_equal(f.out.regen_torque_req_Nm, 0.0, 0.0);
    assert_float_equal(f.out.force_hydraulic_req_N, FTOT_AT_3, 1e-9);
    assert_int_equal(f.out.mode, ECBS_EBC_BRAKE_CMD_MODE_MEDIUM_BRAKING);
    assert_int_equal(f.out.hb_state, ECBS_EBC_HEARTBEAT_STATE_DEGRADED);
    assert_int_equal(f.out.fault_code, ECBS_EBC_HEARTBEAT_FAULT_CODE_GEN_TIMEOUT);
    assert_int_equal(f.out.fault_count, 1);

    f.in.gen_rx = RX_OK;
    brake_n(&f, 3.0, 100);
    assert_float_equal(f.out.regen_torque_req_Nm, 0.0, 0.0);
    assert_int_equal(f.out.fault_code, ECBS_EBC_HEARTBEAT_FAULT_CODE_GEN_TIMEOUT);

    f.in.gen_torque_actual_Nm = 0.0;
    brake(&f, 0.0);
    assert_int_equal(f.out.fault_code, ECBS_EBC_HEARTBEAT_FAULT_CODE_NONE);
    assert_int_equal(f.out.hb_state, ECBS_EBC_HEARTBEAT_STATE_RUNNING);
    brake(&f, 3.0);
    assert_float_equal(f.out.regen_torque_req_Nm, T_AT_3, 1e-3);

    f.in.gen_rx = RX_ERROR;
    brake(&f, 3.0);
    assert_float_equal(f.out.regen_torque_req_Nm, 0.0, 0.0);
    assert_int_equal(f.out.fault_count, 2);
    assert_int_equal(f.s.fault_counts[ECBS_EBC_HEARTBEAT_FAULT_CODE_GEN_TIMEOUT], 2);

    f.in.gen_rx = RX_OK;
    brake(&f, 0.0); /* healthy from here */
    brake_n(&f, 0.0, 49);
    assert_int_equal(f.out.fault_code, ECBS_EBC_HEARTBEAT_FAULT_CODE_GEN_TIMEOUT); /* 490 ms */
    brake(&f, 0.0);
    assert_int_equal(f.out.fault_code, ECBS_EBC_HEARTBEAT_FAULT_CODE_NONE); /* 500 ms */
}

/*
 * Cases: generator reports State FAULT: regen request 0, hydraulic takes what
 * it does not report (it still says 20 N*m -> 540 - 66.67 = 473.33 N), code
 * GEN_FAULT; an invalid value in its status (NaN torque) is GEN_LOST.
 */
static void test_safe_gen_fault(void **state)
{
    (void)state;
    fx_t f;
    fx_fast_start(&f);

    f.in.gen_state = ECBS_GEN_STATUS_STATE_FAULT;
    f.in.gen_torque_actual_Nm = 20.0;
    brake(&f, 3.0);
    assert_float_equal(f.out.regen_torque_req_Nm, 0.0, 0.0);
    assert_float_equal(f.out.force_hydraulic_req_N, 540.0 - 20.0 / 0.30, 1e-6);
    assert_int_equal(f.out.fault_code, ECBS_EBC_HEARTBEAT_FAULT_CODE_GEN_FAULT);
    assert_int_equal(f.out.hb_state, ECBS_EBC_HEARTBEAT_STATE_DEGRADED);

    fx_fast_start(&f);
    f.in.gen_torque_available_Nm = NAN;
    brake(&f, 3.0);
    assert_float_equal(f.out.regen_torque_req_Nm, 0.0, 0.0);
    assert_int_equal(f.out.fault_code, ECBS_EBC_HEARTBEAT_FAULT_CODE_GEN_TIMEOUT);
}

/*
 * Cases: BMS limits lost while braking: regen request 0 at once, the
 * hydraulic request still counts what the generator reports (ramping down
 * from 50 N*m: 540 - 166.67 = 373.33 N); code BMS_LOST; recovery after 500 ms
 * healthy with the lever released.
 */
static void test_safe_bms_lost(void **state)
{
    (void)state;
    fx_t f;
    fx_fast_start(&f);

    brake(&f, 3.0);
    f.in.bms_rx = RX_TIMEOUT;
    f.in.gen_torque_actual_Nm = 50.0;
    brake(&f, 3.0);
    assert_float_equal(f.out.regen_torque_req_Nm, 0.0, 0.0);
    assert_float_equal(f.out.force_hydraulic_req_N, 540.0 - 50.0 / 0.30, 1e-6);
    assert_int_equal(f.out.fault_code, ECBS_EBC_HEARTBEAT_FAULT_CODE_BMS_TIMEOUT);
    assert_int_equal(f.out.mode, ECBS_EBC_BRAKE_CMD_MODE_MEDIUM_BRAKING);

    f.in.bms_rx = RX_OK;
    f.in.gen_torque_actual_Nm = 0.0;
    brake_n(&f, 0.0, 50);
    assert_int_equal(f.out.fault_code, ECBS_EBC_HEARTBEAT_FAULT_CODE_BMS_TIMEOUT); /* 490 ms */
    brake(&f, 0.0);
    assert_int_equal(f.out.fault_code, ECBS_EBC_HEARTBEAT_FAULT_CODE_NONE);
    brake(&f, 3.0);
    assert_float_equal(f.out.regen_torque_req_Nm, T_AT_3, 1e-3);
}

/*
 * Cases: lever (rider input) lost while braking: mode FAULT, regen 0, rear
 * CUTOFF, F_total and hydraulic request 0 (the mechanical path is the
 * rider's), heartbeat FAULT with LEVER_LOST; the frame back with the lever
 * still pulled for 1 s does not recover; released: CRUISING, rear TRACTION.
 * Lost again, back released: FAULT for 490 ms, CRUISING at 500 ms.
 */
static void test_safe_lever_lost(void **state)
{
    (void)state;
    fx_t f;
    fx_fast_start(&f);

    brake(&f, 3.0);
    f.in.rider_rx = RX_TIMEOUT;
    brake(&f, 3.0);
    assert_int_equal(f.out.mode, ECBS_EBC_BRAKE_CMD_MODE_FAULT);
    assert_float_equal(f.out.regen_torque_req_Nm, 0.0, 0.0);
    assert_int_equal(f.out.rear_mode, ECBS_EBC_REAR_MOTOR_LIMIT_REAR_MODE_CUTOFF);
    assert_float_equal(f.out.force_total_N, 0.0, 0.0);
    assert_float_equal(f.out.force_hydraulic_req_N, 0.0, 0.0);
    assert_int_equal(f.out.hb_state, ECBS_EBC_HEARTBEAT_STATE_FAULT);
    assert_int_equal(f.out.fault_code, ECBS_EBC_HEARTBEAT_FAULT_CODE_LEVER_TIMEOUT);
    assert_int_equal(f.out.fault_count, 1);

    f.in.rider_rx = RX_OK;
    brake_n(&f, 3.0, 100);
    assert_int_equal(f.out.mode, ECBS_EBC_BRAKE_CMD_MODE_FAULT);
    brake(&f, 0.0);
    assert_int_equal(f.out.mode, ECBS_EBC_BRAKE_CMD_MODE_CRUISING);
    assert_int_equal(f.out.rear_mode, ECBS_EBC_REAR_MOTOR_LIMIT_REAR_MODE_TRACTION);
    assert_int_equal(f.out.fault_count, 1);

    f.in.rider_rx = RX_ERROR;
    brake(&f, 0.0);
    assert_int_equal(f.out.fault_count, 2);
    f.in.rider_rx = RX_OK;
    brake_n(&f, 0.0, 50);
    assert_int_equal(f.out.mode, ECBS_EBC_BRAKE_CMD_MODE_FAULT);
    brake(&f, 0.0);
    assert_int_equal(f.out.mode, ECBS_EBC_BRAKE_CMD_MODE_CRUISING);
}

/*
 * Cases: wheel speeds lost (timeout) or invalid (negative speed) while
 * braking: regen 0 at once, mode still from the lever (MEDIUM), hydraulic the
 * whole 540 N, code WHEEL_LOST, count per loss.
 */
static void test_safe_wheel_lost(void **state)
{
    (void)state;
    fx_t f;
    fx_fast_start(&f);

    brake(&f, 3.0);
    f.in.wheel_rx = RX_TIMEOUT;
    brake(&f, 3.0);
    assert_float_equal(f.out.regen_torque_req_Nm, 0.0, 0.0);
    assert_int_equal(f.out.mode, ECBS_EBC_BRAKE_CMD_MODE_MEDIUM_BRAKING);
    assert_float_equal(f.out.force_hydraulic_req_N, FTOT_AT_3, 1e-9);
    assert_int_equal(f.out.fault_code, ECBS_EBC_HEARTBEAT_FAULT_CODE_SENSOR_TIMEOUT);

    f.in.wheel_rx = RX_OK;
    brake_n(&f, 0.0, 51);
    assert_int_equal(f.out.fault_code, ECBS_EBC_HEARTBEAT_FAULT_CODE_NONE);
    assert_int_equal(f.out.hb_state, ECBS_EBC_HEARTBEAT_STATE_RUNNING);
    f.in.front_speed_kmh = -1.0;
    brake(&f, 3.0);
    assert_float_equal(f.out.regen_torque_req_Nm, 0.0, 0.0);
    assert_int_equal(f.s.fault_counts[ECBS_EBC_HEARTBEAT_FAULT_CODE_SENSOR_TIMEOUT], 2);
}

/*
 * Cases: start-up - nothing received: heartbeat INIT and no fault counted
 * during the 2 s grace, regen 0; at 2 s four faults latch (lever, wheel,
 * generator, BMS), code LEVER_LOST first, FAULT. Inputs that arrive within
 * the grace: RUNNING with no fault.
 */
static void test_startup_grace(void **state)
{
    (void)state;
    fx_t f;
    fx_start_silent(&f);
    run(&f, 199); /* 1990 ms */
    assert_int_equal(f.out.hb_state, ECBS_EBC_HEARTBEAT_STATE_INIT);
    assert_int_equal(f.out.fault_count, 0);
    assert_float_equal(f.out.regen_torque_req_Nm, 0.0, 0.0);
    run(&f, 1); /* 2000 ms */
    assert_int_equal(f.out.fault_count, 4);
    assert_int_equal(f.out.fault_code, ECBS_EBC_HEARTBEAT_FAULT_CODE_LEVER_TIMEOUT);
    assert_int_equal(f.out.hb_state, ECBS_EBC_HEARTBEAT_STATE_FAULT);

    fx_start_silent(&f);
    run(&f, 20);
    healthy_inputs(&f.in);
    run(&f, 1);
    assert_int_equal(f.out.hb_state, ECBS_EBC_HEARTBEAT_STATE_RUNNING);
    run(&f, 100);
    assert_int_equal(f.out.fault_count, 0);
}

/*
 * Cases: single-motor baseline (Fig. 5) at 3 m/s^2: front generator request
 * 0, rear mode REGEN with traction limit 0, rear regen request
 * (1 - 0.55)*540*0.30 = 72.9 N*m, hydraulic 540 - 243 = 297 N (no rear
 * feedback: the command counts); BMS cap with the rear chain efficiency
 * 0.80*0.90: 10 A*72 V = 720 W / 0.72 = 1000 W / 10 m/s = 100 N -> 30 N*m; the
 * generator's status lost does not stop rear regen; lever released: rear
 * TRACTION again.
 */
static void test_single_motor_baseline(void **state)
{
    (void)state;
    fx_t f;
    fx_fast(&f);
    f.cfg.single_motor_baseline = true;
    fx_start(&f);

    brake(&f, 3.0);
    assert_float_equal(f.out.regen_torque_req_Nm, 0.0, 0.0);
    assert_int_equal(f.out.rear_mode, ECBS_EBC_REAR_MOTOR_LIMIT_REAR_MODE_REGEN);
    assert_float_equal(f.out.rear_torque_limit_Nm, 0.0, 0.0);
    assert_float_equal(f.out.rear_regen_torque_req_Nm, 72.9, 1e-9);
    assert_float_equal(f.out.force_hydraulic_req_N, 297.0, 1e-9);
    assert_float_equal(f.out.regen_share, 0.45, 1e-9);

    f.in.gen_rx = RX_TIMEOUT;
    brake(&f, 3.0);
    assert_float_equal(f.out.rear_regen_torque_req_Nm, 72.9, 1e-9);

    f.in.gen_rx = RX_OK;
    f.in.bms_charge_current_limit_A = 10.0;
    set_speed(&f, 36.0);
    brake(&f, 3.0);
    assert_float_equal(f.out.rear_regen_torque_req_Nm, 30.0, 1e-9);

    brake(&f, 0.0);
    assert_int_equal(f.out.rear_mode, ECBS_EBC_REAR_MOTOR_LIMIT_REAR_MODE_TRACTION);
    assert_float_equal(f.out.rear_regen_torque_req_Nm, 0.0, 0.0);
}

/*
 * Cases: loss_aware allocation at 3 m/s^2 and 40 km/h (kt 1.0): both
 * machines regenerate (rear mode REGEN, traction limit 0); the rear torque
 * stays within the balance Tr <= Tf (1 - Wf/W) / (Wf/W); the two together do
 * not exceed the 162 N*m demand; the hydraulic request is F_total minus the
 * generator's reported force minus the rear command's; a rear wheel slipping
 * (30 km/h against 40) cuts the rear at once while the front goes on; the
 * BMS lost stops both; released: rear TRACTION, no regen.
 */
static void test_loss_aware_allocation(void **state)
{
    (void)state;
    fx_t f;
    fx_fast(&f);
    f.cfg.allocation = EBC_ALLOC_LOSS_AWARE;
    f.cfg.veh.kt_Nm_per_A = 1.0;
    fx_start(&f);

    brake(&f, 3.0);
    double tf = f.out.regen_torque_req_Nm, tr = f.out.rear_regen_torque_req_Nm;
    assert_true(tf > 0.0 && tr > 0.0);
    assert_int_equal(f.out.rear_mode, ECBS_EBC_REAR_MOTOR_LIMIT_REAR_MODE_REGEN);
    assert_float_equal(f.out.rear_torque_limit_Nm, 0.0, 0.0);
    assert_true(tr <= tf * (1.0 - WF_AT_3) / WF_AT_3 + 1e-3);
    assert_true(tf + tr <= FTOT_AT_3 * 0.30 + 1e-9);
    assert_true(f.out.alloc_pack_W > 0.0);

    f.in.gen_torque_actual_Nm = tf;
    brake(&f, 3.0);
    assert_float_equal(f.out.force_hydraulic_req_N, FTOT_AT_3 - (tf + f.out.rear_regen_torque_req_Nm) / 0.30,
                       1e-6);

    f.in.rear_speed_kmh = 30.0;
    brake(&f, 3.0);
    assert_float_equal(f.out.rear_regen_torque_req_Nm, 0.0, 0.0);
    assert_true(f.out.regen_torque_req_Nm > 0.0);
    assert_true(f.out.rear_slip > 0.2);
    f.in.rear_speed_kmh = 40.0;

    f.in.bms_rx = RX_TIMEOUT;
    brake(&f, 3.0);
    assert_float_equal(f.out.regen_torque_req_Nm, 0.0, 0.0);
    assert_float_equal(f.out.rear_regen_torque_req_Nm, 0.0, 0.0);
    f.in.bms_rx = RX_OK;

    brake(&f, 0.0);
    assert_int_equal(f.out.rear_mode, ECBS_EBC_REAR_MOTOR_LIMIT_REAR_MODE_TRACTION);
    assert_float_equal(f.out.rear_regen_torque_req_Nm, 0.0, 0.0);
}

/*
 * Cases: event-triggered brake command - a lever step of 20 % flags an
 * immediate EBC_BrakeCmd; the same lever again does not; +0.5 % (below the
 * 1 % delta) does not; a further +1 % does; lever steps 1 ms and 4 ms after an
 * event wait for the 5 ms gap (the DBC's GenMsgDelayTime), at 5 ms one event; a mode change alone (lever
 * lost) flags one.
 */
static void test_event_trigger(void **state)
{
    (void)state;
    fx_t f;
    fx_fast_start(&f);
    assert_false(f.out.brake_cmd_event);

    lever_step(&f, 20.0);
    assert_true(f.out.brake_cmd_event);
    run(&f, 1);
    assert_false(f.out.brake_cmd_event);
    lever_step(&f, 20.5);
    assert_false(f.out.brake_cmd_event);
    lever_step(&f, 21.0);
    assert_true(f.out.brake_cmd_event);

    lever_step(&f, 25.0);
    assert_true(f.out.brake_cmd_event);
    f.in.lever1_pct = f.in.lever2_pct = 30.0;
    step_after(&f, 1000); /* 1 ms after the last event */
    assert_false(f.out.brake_cmd_event);
    step_after(&f, 3000); /* 4 ms */
    assert_false(f.out.brake_cmd_event);
    step_after(&f, 1000); /* 5 ms */
    assert_true(f.out.brake_cmd_event);

    f.in.rider_rx = RX_TIMEOUT;
    run(&f, 1);
    assert_int_equal(f.out.mode, ECBS_EBC_BRAKE_CMD_MODE_FAULT);
    assert_true(f.out.brake_cmd_event);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_cfg),
        cmocka_unit_test(test_allocation_at_3mps2),
        cmocka_unit_test(test_hydraulic_fill_in),
        cmocka_unit_test(test_caps),
        cmocka_unit_test(test_bms_cap_speed_floor),
        cmocka_unit_test(test_low_speed_fade),
        cmocka_unit_test(test_slew),
        cmocka_unit_test(test_slip_guard),
        cmocka_unit_test(test_slip_learned_ceiling),
        cmocka_unit_test(test_slip_reference),
        cmocka_unit_test(test_modes_and_hysteresis),
        cmocka_unit_test(test_emergency_by_rate),
        cmocka_unit_test(test_lever_filter_and_curve),
        cmocka_unit_test(test_lever_plausibility),
        cmocka_unit_test(test_safe_gen_lost),
        cmocka_unit_test(test_safe_gen_fault),
        cmocka_unit_test(test_safe_bms_lost),
        cmocka_unit_test(test_safe_lever_lost),
        cmocka_unit_test(test_safe_wheel_lost),
        cmocka_unit_test(test_startup_grace),
        cmocka_unit_test(test_single_motor_baseline),
        cmocka_unit_test(test_loss_aware_allocation),
        cmocka_unit_test(test_event_trigger),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
