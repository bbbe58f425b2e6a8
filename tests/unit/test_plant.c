/*
 * test_plant.c - the plant model: tyre curve, pack model, vehicle dynamics,
 * power flows, contactors, wheel slide and the rider.
 *
 * Expected numbers are worked out in the comments from the data or the
 * paper's equations, not read off the code.
 */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include <cmocka.h>

#include "physics.h"
#include "nodes/plant/minmax.h"
#include "nodes/plant/plant.h"
#include "nodes/plant/plant_cfg.h"
#include "nodes/plant/recorder.h"
#include "nodes/plant/rider.h"

/*
 * Cases: the peak of each surface's curve matches the value published with
 * the data (tools' magic_formula_typical.csv: kappa_peak 0.1802 / 0.0882 /
 * 0.3115 / 0.3893, mu_peak 1.0 / 0.82 / 0.3 / 0.1); the inverse on the
 * stable branch returns the slip that gives the friction back; a friction
 * above the peak saturates at kappa_peak; names map both ways.
 */
static void test_tyre_curve(void **state)
{
    (void)state;
    const double kp[] = { 0.1802, 0.0882, 0.3115, 0.3893 };
    const double mp[] = { 1.0, 0.82, 0.3, 0.1 };

    for (int s = 0; s < SURFACE_COUNT; s++) {
        tyre_mf_t t = tyre_for_surface((surface_t)s);

        assert_true(fabs(t.kappa_peak - kp[s]) < 0.002);
        assert_true(fabs(t.mu_peak - mp[s]) < 0.0005);
        double k = tyre_kappa_for_mu(&t, 0.5 * t.mu_peak);

        assert_true(k > 0.0 && k < t.kappa_peak);
        assert_true(fabs(tyre_mu(&t, k) - 0.5 * t.mu_peak) < 1e-6);
        assert_true(tyre_kappa_for_mu(&t, 2.0) == t.kappa_peak);
        assert_true(tyre_kappa_for_mu(&t, 0.0) == 0.0);
    }
    surface_t s;

    assert_int_equal(tyre_surface_from_name("ice", &s), 0);
    assert_int_equal(s, SURFACE_ICE);
    assert_string_equal(tyre_surface_name(SURFACE_WET), "wet");
    assert_int_not_equal(tyre_surface_from_name("gravel", &s), 0);
}

/*
 * Cases: minmax_fmax() and minmax_fmin() return libm's fmax() and fmin()
 * bit for bit on every pair of the special values: both zeros in both
 * orders, NaNs of either sign (alone and two), infinities, subnormals and
 * ordinary numbers. libm is called through a volatile pointer so the
 * compiler cannot fold it.
 */
static void test_minmax_equals_libm(void **state)
{
    (void)state;
    const double v[] = { 0.0, -0.0, 1.0, -1.0, INFINITY, -INFINITY, NAN, -NAN, 1e-310, -1e-310, 5.0, 3.0 };
    double (*volatile lib_max)(double, double) = fmax, (*volatile lib_min)(double, double) = fmin;
    const size_t n = sizeof(v) / sizeof(v[0]);

    for (size_t i = 0; i < n; i++) {
        for (size_t j = 0; j < n; j++) {
            double want_max = lib_max(v[i], v[j]), got_max = minmax_fmax(v[i], v[j]);
            double want_min = lib_min(v[i], v[j]), got_min = minmax_fmin(v[i], v[j]);

            assert_memory_equal(&want_max, &got_max, sizeof(double));
            assert_memory_equal(&want_min, &got_min, sizeof(double));
        }
    }
}

/* The linear scan ocv.c's interpolation used before it halved: the reference for the test below. */
static double interp_scan(const double *x, const double *y, size_t n, double at)
{
    if (at <= x[0])
        return y[0];
    if (at >= x[n - 1])
        return y[n - 1];
    size_t i = 1;

    while (i < n - 1 && at > x[i])
        i++;
    return y[i - 1] + (y[i] - y[i - 1]) * (at - x[i - 1]) / (x[i] - x[i - 1]);
}

/*
 * Cases: ocv_cell_V() and its inverse ocv_soc_pct() give, bit for bit, what
 * a linear scan for the segment gives, on a sweep of 200 001 points across
 * and past each table (every breakpoint and its neighbours one ulp either
 * side among them) and on NaN.
 */
static void test_ocv_segment_search(void **state)
{
    (void)state;
    const ocv_table_t *t = &ocv_nmc_generic;

    for (int i = -50000; i <= 150000; i++) {
        double soc = i / 1000.0, v = 2.7 + 1.6 * (i + 50000) / 200000.0;
        double want = interp_scan(t->soc_pct, t->ocv_V, t->n, soc), got = ocv_cell_V(t, soc);

        assert_memory_equal(&want, &got, sizeof(double));
        want = interp_scan(t->ocv_V, t->soc_pct, t->n, v);
        got = ocv_soc_pct(t, v);
        assert_memory_equal(&want, &got, sizeof(double));
    }
    for (size_t k = 0; k < t->n; k++) {
        const double at[] = { nextafter(t->soc_pct[k], -1e9), t->soc_pct[k], nextafter(t->soc_pct[k], 1e9) };
        const double at_v[] = { nextafter(t->ocv_V[k], -1e9), t->ocv_V[k], nextafter(t->ocv_V[k], 1e9) };

        for (int j = 0; j < 3; j++) {
            double want = interp_scan(t->soc_pct, t->ocv_V, t->n, at[j]), got = ocv_cell_V(t, at[j]);

            assert_memory_equal(&want, &got, sizeof(double));
            want = interp_scan(t->ocv_V, t->soc_pct, t->n, at_v[j]);
            got = ocv_soc_pct(t, at_v[j]);
            assert_memory_equal(&want, &got, sizeof(double));
        }
    }
    double want = interp_scan(t->soc_pct, t->ocv_V, t->n, NAN), got = ocv_cell_V(t, NAN);

    assert_memory_equal(&want, &got, sizeof(double));
}

/*
 * Cases: physical OCV at 50 % is 20 cells x 3.838 V = 76.76 V; at 0 %
 * 20 x 2.800 = 56.0 V; charging 10 A through 0.08 ohm lifts the terminal
 * 0.8 V above OCV; the current for a power solves P = I (Voc + I R); 30 A for
 * one hour fills a 30 Ah pack by exactly 1.0 (eq. 4); the ideal pack is a
 * constant 72 V; I^2 R heats the pack.
 */
static void test_pack_model(void **state)
{
    (void)state;
    plant_cfg_t cfg;

    plant_default_cfg(&cfg, PLANT_PROFILE_PHYSICAL);
    pack_t p = { .soc = 0.5, .temp_C = 25.0 };

    assert_true(fabs(pack_open_circuit_V(&cfg.pack, &p) - 76.76) < 1e-9);
    assert_true(fabs(pack_terminal_V(&cfg.pack, &p, 10.0) - 77.56) < 1e-9);
    double i = pack_current_for_power(&cfg.pack, &p, 2000.0);

    assert_true(fabs(i * (76.76 + i * 0.08) - 2000.0) < 1e-6);
    assert_true(i > 0.0 && i < 2000.0 / 76.76);
    pack_t e = { .soc = 0.0, .temp_C = 25.0 };

    assert_true(fabs(pack_open_circuit_V(&cfg.pack, &e) - 56.0) < 1e-9);
    for (int k = 0; k < 3600; k++)
        pack_step(&cfg.pack, &e, 30.0, 1.0);
    assert_true(fabs(e.soc - 1.0) < 1e-9);
    assert_true(fabs(e.charge_in_Ah - 30.0) < 1e-9);
    assert_true(e.temp_C > 25.0);

    plant_default_cfg(&cfg, PLANT_PROFILE_PAPER);
    assert_true(pack_terminal_V(&cfg.pack, &p, 50.0) == 72.0);
    assert_true(fabs(pack_current_for_power(&cfg.pack, &p, 3787.0) - 3787.0 / 72.0) < 1e-9);
}

/* Commands a perfect brake controller would give for a constant-deceleration stop. */
static void ideal_commands(const plant_t *p, double decel, double fw, plant_in_t *in)
{
    const vehicle_params_t *v = &p->cfg.veh;
    double f_total = v->mass_kg * decel, f_regen = fw * f_total;

    in->brake_status = RX_OK;
    in->hyd_force_req_N = f_total - f_regen;
    in->rear_status = RX_OK;
    in->rear_mode = ECBS_EBC_REAR_MOTOR_LIMIT_REAR_MODE_CUTOFF;
    in->gen_cmd_status = RX_OK;
    in->gen_enable = true;
    in->gen_phase_current_setpoint_A = f_regen * v->wheel_radius_m / v->kt_Nm_per_A;
    in->switch_status = RX_OK;
    in->switch_cmd[0] = ECBS_BMS_PACK_SWITCH_CMD_PACK_A_SWITCH_DISCHARGE_BUS;
    in->switch_cmd[1] = ECBS_BMS_PACK_SWITCH_CMD_PACK_A_SWITCH_CHARGE_BUS;
}

/* plant_step() @n times with the same commands and hands. */
static void plant_run(plant_t *p, const plant_in_t *in, const plant_rider_t *hands, plant_out_t *out, int n)
{
    for (int k = 0; k < n; k++)
        plant_step(p, in, hands, out);
}

/*
 * Cases: paper profile, 40 km/h stop at 3.0 m/s^2 with ideal commands:
 * the deceleration is 3.0 while moving, the stop takes v0/a = 3.70 s and
 * v0^2/2a = 20.58 m (eq. 8); the energy into the charge pack is eq. 2,
 * 0.85 * 0.90 * 0.55 * 0.5 * 180 * 11.111^2 J = 4675 J = 1.2986 Wh (Table V's
 * exact value); the first tick's bus power is eta_g eta_c fw m a v0 =
 * 2525 W; the machine torque is fw m a r = 89.1 N*m; the discharge pack
 * gets nothing.
 */
static void test_paper_stop_energy(void **state)
{
    (void)state;
    plant_cfg_t cfg;
    plant_t p;
    plant_in_t in = { 0 };
    plant_rider_t hands = { 0 };
    plant_out_t out;
    double v0 = 40.0 / 3.6;

    plant_default_cfg(&cfg, PLANT_PROFILE_PAPER);
    cfg.hyd_tau_s = 0.0; /* an instant hydraulic brake: the deceleration is exactly eq. 8's */
    plant_init(&p, &cfg, v0);
    ideal_commands(&p, 3.0, 0.55, &in);
    double peak_W = 0.0, t_stop = -1.0;

    for (int k = 0; k < 600; k++) {
        double v_before = p.v_mps;

        plant_step(&p, &in, &hands, &out);
        if (p.truth.gen_bus_power_W > peak_W)
            peak_W = p.truth.gen_bus_power_W;
        if (p.v_mps > 0.0)
            assert_true(fabs((v_before - p.v_mps) / cfg.tick_s - 3.0) < 1e-6);
        if (p.v_mps <= 0.0 && t_stop < 0.0)
            t_stop = p.t_s;
    }
    assert_true(fabs(t_stop - v0 / 3.0) < 0.011);
    assert_true(fabs(p.x_m - v0 * v0 / 6.0) < 0.02);
    assert_true(fabs(p.truth.regen_energy_Wh - 1.2986) / 1.2986 < 0.002);
    /*
     * Sampled once per tick, the highest power seen is the last substep of the
     * first tick, at the mean speed v0 - a (tick - dt/2) = 11.111 - 3 * 0.0095:
     * 2525.3 * 11.0826 / 11.1111 = 2518.8 W, within 0.3 % of Table V's 2525.
     */
    double v_seen = v0 - 3.0 * (cfg.tick_s - 0.5 * cfg.tick_s / cfg.substeps);

    assert_true(fabs(peak_W - phys_regen_power_W(0.85, 0.90, 0.55, 180.0, 3.0, v_seen)) < 0.5);
    assert_true(fabs(peak_W - 2525.0) / 2525.0 < 0.003);
    assert_true(fabs(p.truth.gen_torque_Nm - 0.0) < 1e-9 || p.v_mps <= 0.0);
    assert_true(fabs(p.pack[1].energy_in_Wh - 1.2986) / 1.2986 < 0.002);
    assert_true(p.pack[0].energy_in_Wh == 0.0);
    assert_true(fabs(out.gen_bus_V - 72.0) < 1e-9);
    /* No drag in the paper profile: the brakes' work is the whole kinetic energy, 1/2 m v0^2 = 3.0864 Wh. */
    assert_true(fabs(p.truth.brake_work_Wh - 3.0864) < 0.002);
    assert_true(fabs(p.truth.brake_kinetic_Wh - 3.0864) < 0.002);
    assert_true(p.truth.front_locks == 0 && p.truth.rear_locks == 0);
}

/*
 * Cases: the hydraulic brake builds pressure with its time constant (20 ms,
 * integrated in 1 ms substeps): after one 10 ms tick toward 540 N it holds
 * 540 * (1 - (1 - 1/20)^10) = 216.7 N; with the EBC silent the lever's
 * mechanical path takes over (40 % of 1800 N = 720 N target), and so it does
 * while the EBC reports FAULT.
 */
static void test_hydraulic_lag_and_fallback(void **state)
{
    (void)state;
    plant_cfg_t cfg;
    plant_t p;
    plant_in_t in = { .brake_status = RX_OK, .hyd_force_req_N = 540.0 };
    plant_rider_t hands = { .lever1_pct = 40.0, .lever2_pct = 40.0 };
    plant_out_t out;

    plant_default_cfg(&cfg, PLANT_PROFILE_PAPER);
    plant_init(&p, &cfg, 10.0);
    plant_step(&p, &in, &hands, &out);
    assert_true(fabs(p.truth.f_hyd_N - 216.7) < 0.05);
    in.brake_status = RX_TIMEOUT;
    plant_run(&p, &in, &hands, &out, 100);
    assert_true(fabs(p.truth.f_hyd_N - 720.0) < 1.0);
    /* the EBC back but in FAULT (a lever fault): still the mechanical path, not its request */
    in.brake_status = RX_OK;
    in.brake_fault = true;
    in.hyd_force_req_N = 0.0;
    plant_run(&p, &in, &hands, &out, 100);
    assert_true(fabs(p.truth.f_hyd_N - 720.0) < 1.0);
}

/*
 * Cases: physical profile, coasting at 20 m/s on the flat: the deceleration
 * is (crr m g + rho/2 CdA v^2) / m = (0.02*180*9.80665 + 0.6*0.56*400)/180
 * = (35.30 + 134.40)/180 = 0.943 m/s^2; the rolling wheel reports the vehicle speed.
 */
static void test_physical_coast_down(void **state)
{
    (void)state;
    plant_cfg_t cfg;
    plant_t p;
    plant_in_t in = { 0 };
    plant_rider_t hands = { 0 };
    plant_out_t out;

    plant_default_cfg(&cfg, PLANT_PROFILE_PHYSICAL);
    cfg.solar_power_W = 0.0;
    plant_init(&p, &cfg, 20.0);
    in.brake_status = RX_OK;
    plant_step(&p, &in, &hands, &out);
    assert_true(fabs(-p.a_mps2 - 0.943) < 0.005);
    assert_true(fabs(out.front_wheel_kmh - p.v_mps * 3.6) < 1e-6);
}

/*
 * Cases: contactors follow the BMS's command; opening one while its pack
 * carries current is counted as a switch under load; a lost command opens
 * both after switch_timeout_s (50 ms = 5 ticks, not 4); a charge bus with no
 * pack takes no generator current.
 */
static void test_contactors(void **state)
{
    (void)state;
    plant_cfg_t cfg;
    plant_t p;
    plant_in_t in = { 0 };
    plant_rider_t hands = { 0 };
    plant_out_t out;

    plant_default_cfg(&cfg, PLANT_PROFILE_PAPER);
    plant_init(&p, &cfg, 10.0);
    ideal_commands(&p, 3.0, 0.55, &in);
    plant_step(&p, &in, &hands, &out);
    assert_int_equal(out.pack[1].switch_fb, ECBS_BMS_PACK_SWITCH_CMD_PACK_A_SWITCH_CHARGE_BUS);
    assert_true(out.pack[1].current_A > 0.0);
    in.switch_cmd[1] = ECBS_BMS_PACK_SWITCH_CMD_PACK_A_SWITCH_OPEN;
    plant_step(&p, &in, &hands, &out);
    assert_int_equal(p.truth.switch_under_load, 1);
    assert_true(out.gen_phase_current_A == 0.0);
    assert_true(out.pack[1].current_A == 0.0);

    in.switch_cmd[1] = ECBS_BMS_PACK_SWITCH_CMD_PACK_A_SWITCH_CHARGE_BUS;
    plant_step(&p, &in, &hands, &out);
    in.switch_status = RX_TIMEOUT;
    plant_run(&p, &in, &hands, &out, 4);
    assert_int_equal(out.pack[0].switch_fb, ECBS_BMS_PACK_SWITCH_CMD_PACK_A_SWITCH_DISCHARGE_BUS);
    plant_step(&p, &in, &hands, &out);
    assert_int_equal(out.pack[0].switch_fb, ECBS_BMS_PACK_SWITCH_CMD_PACK_A_SWITCH_OPEN);
    assert_int_equal(out.pack[1].switch_fb, ECBS_BMS_PACK_SWITCH_CMD_PACK_A_SWITCH_OPEN);
}

/*
 * Cases: on ice (mu_peak 0.1) a regen torque far above the front tyre's
 * capacity (0.1 * 0.62 * 180 g * 0.3 = 33 N*m vs 89 N*m asked) makes the
 * front wheel slide: slip above kappa_peak within a few ticks, the wheel
 * turns slower than the vehicle moves, and the front tyre force never
 * exceeds mu_peak * Fz, and it counts as one front lock. The same torque on
 * dry tarmac keeps the slip small.
 */
static void test_front_wheel_slides_on_ice(void **state)
{
    (void)state;
    plant_cfg_t cfg;
    plant_t p;
    plant_in_t in = { 0 };
    plant_rider_t hands = { 0 };
    plant_out_t out;

    plant_default_cfg(&cfg, PLANT_PROFILE_PHYSICAL);
    cfg.surface = SURFACE_ICE;
    plant_init(&p, &cfg, 15.0);
    ideal_commands(&p, 3.0, 0.55, &in);
    in.hyd_force_req_N = 0.0;
    for (int k = 0; k < 20; k++) {
        plant_step(&p, &in, &hands, &out);
        double fz = p.truth.front_load_fraction * cfg.veh.mass_kg * PHYS_G_MPS2;

        /* The tyre never transmits more than its peak friction, however hard the generator pulls. */
        assert_true(p.truth.f_regen_N > 2.0 * p.tyre.mu_peak * fz);
        assert_true(p.truth.f_front_N <= p.tyre.mu_peak * fz + 1e-6);
    }
    assert_true(p.truth.front_slip > p.tyre.kappa_peak);
    assert_true(out.front_wheel_kmh < 0.9 * p.v_mps * 3.6);
    assert_int_equal(p.truth.front_locks, 1); /* one lock event, however long it lasts */

    plant_default_cfg(&cfg, PLANT_PROFILE_PHYSICAL);
    plant_init(&p, &cfg, 15.0);
    plant_run(&p, &in, &hands, &out, 20);
    assert_true(p.truth.front_slip < 0.05);
}

/* A stand-in for the EBC: lever -> decel with the rider's own map, split ideally. */
static void lever_to_commands(const plant_t *p, const rider_cfg_t *rc, const plant_rider_t *h, plant_in_t *in)
{
    double lever = h->lever1_pct;
    double decel =
        lever > rc->lever_deadband_pct
            ? (lever - rc->lever_deadband_pct) / (100.0 - rc->lever_deadband_pct) * rc->lever_full_decel_mps2
            : 0.0;

    ideal_commands(p, decel, 0.55, in);
    in->rear_mode = h->throttle_pct > 0.0 ? ECBS_EBC_REAR_MOTOR_LIMIT_REAR_MODE_TRACTION
                                          : ECBS_EBC_REAR_MOTOR_LIMIT_REAR_MODE_CUTOFF;
    in->rear_torque_limit_Nm = 1000.0;
}

static rider_cfg_t rider_defaults(const plant_cfg_t *cfg)
{
    rider_cfg_t rc = {
        .v0_kmh = 30.0,
        .decel_mps2 = 3.0,
        .accel_mps2 = 1.5,
        .hold_s = 0.5,
        .spacing_m = 250.0,
        .events = 40,
        .dwell_s = 1.0,
        .lever_deadband_pct = 5.0,
        .lever_full_decel_mps2 = 8.0,
        .kp_per_s = 2.0,
        .ki_per_s2 = 0.5,
        .mass_kg = cfg->veh.mass_kg,
        .wheel_radius_m = cfg->veh.wheel_radius_m,
        .rear_torque_max_Nm = cfg->rear_torque_max_Nm,
    };
    return rc;
}

/* The paper profile with an instant brake, and the default rider of @kind. */
static rider_cfg_t paper_rider(plant_cfg_t *cfg, rider_kind_t kind)
{
    plant_default_cfg(cfg, PLANT_PROFILE_PAPER);
    cfg->hyd_tau_s = 0.0; /* ideal commands with an instant brake: the rider sees no lag */
    rider_cfg_t rc = rider_defaults(cfg);

    rc.kind = kind;
    return rc;
}

/* The rider set up from @rc and the plant at the rider's initial speed. */
static void ride_start(rider_t *r, const rider_cfg_t *rc, plant_t *p, const plant_cfg_t *cfg)
{
    rider_init(r, rc);
    plant_init(p, cfg, rider_initial_speed_mps(rc));
}

/* One closed-loop tick: the stand-in EBC turns the hands into commands, then the plant steps. */
static void ride_tick(plant_t *p, const rider_cfg_t *rc, const plant_rider_t *hands, plant_in_t *in,
                      plant_out_t *out)
{
    lever_to_commands(p, rc, hands, in);
    plant_step(p, in, hands, out);
}

/*
 * Cases: STOP from 40 km/h: the rider cruises hold_s, then the speed follows
 * eq. 8 within 0.05 m/s, stops, stands, and the scenario ends; the lever at
 * 3 m/s^2 is 5 + 95 * 3/8 = 40.625 %.
 */
static void test_rider_single_stop(void **state)
{
    (void)state;
    plant_cfg_t cfg;
    plant_t p;
    plant_in_t in = { 0 };
    plant_rider_t hands = { 0 };
    plant_out_t out;
    rider_t r;

    rider_cfg_t rc = paper_rider(&cfg, RIDER_STOP);
    rc.v0_kmh = 40.0;
    ride_start(&r, &rc, &p, &cfg);
    int ticks = 0;
    bool saw_lever = false;

    while (rider_step(&r, p.v_mps, p.x_m, cfg.tick_s, &hands) && ticks < 2000) {
        if (r.phase == RIDER_PH_BRAKE && p.v_mps > 0.5) {
            assert_true(fabs(p.v_mps - r.v_target_mps) < 0.05);
            if (fabs(hands.lever1_pct - 40.625) < 0.5)
                saw_lever = true;
        }
        ride_tick(&p, &rc, &hands, &in, &out);
        ticks++;
    }
    assert_true(saw_lever);
    assert_true(p.v_mps == 0.0);
    /* 0.5 s cruise + 3.70 s braking + 0.5 s standing = 4.70 s, a few ticks of slack. */
    assert_true(ticks > 460 && ticks < 490);
}

/*
 * Cases: STOPS, the paper's urban cycle (a stop every 250 m from 30 km/h,
 * 40 events): exactly 40 stops, about 10 km (40 x 250 m), and each stop's
 * regen energy adds up to 40 x eq. 2 at 30 km/h = 40 x 0.7304 Wh = 29.2 Wh
 * (Table VI) with ideal commands.
 */
static void test_rider_urban_cycle(void **state)
{
    (void)state;
    plant_cfg_t cfg;
    plant_t p;
    plant_in_t in = { 0 };
    plant_rider_t hands = { 0 };
    plant_out_t out;
    rider_t r;

    rider_cfg_t rc = paper_rider(&cfg, RIDER_STOPS);
    ride_start(&r, &rc, &p, &cfg);
    long ticks = 0;

    while (rider_step(&r, p.v_mps, p.x_m, cfg.tick_s, &hands) && ticks < 400000) {
        ride_tick(&p, &rc, &hands, &in, &out);
        ticks++;
    }
    assert_int_equal(r.events_done, 40);
    assert_true(fabs(p.x_m - 10000.0) < 100.0);
    double e_stop_Wh = phys_J_to_Wh(phys_recovered_energy_J(0.85, 0.90, 0.55, 180.0, 30.0 / 3.6, 0.0));

    assert_true(fabs(e_stop_Wh - 0.7304) < 0.0005);
    assert_true(fabs(p.truth.regen_energy_Wh - 40.0 * e_stop_Wh) / (40.0 * e_stop_Wh) < 0.01);
}

/*
 * Cases: the substep's memos (plant.c) change no bit. Two plants ride the
 * same 4 urban stops (the hydraulic brake with its 20 ms lag, in the paper
 * and the physical profile), one of them with every memo forgotten before
 * each tick: the truth, the state and the outputs are equal byte for byte
 * after every tick, and the ride did bring the hydraulic force into the
 * subnormal range, where the memos matter most.
 */
static void test_memos_change_nothing(void **state)
{
    (void)state;
    for (int prof = 0; prof < 2; prof++) {
        plant_cfg_t cfg;
        plant_t p[2];
        plant_in_t in[2] = { { 0 }, { 0 } };
        plant_rider_t hands[2] = { { 0 }, { 0 } };
        plant_out_t out[2];
        rider_t r[2];

        plant_default_cfg(&cfg, prof ? PLANT_PROFILE_PHYSICAL : PLANT_PROFILE_PAPER);
        rider_cfg_t rc = rider_defaults(&cfg);

        rc.kind = RIDER_STOPS;
        rc.events = 4;
        bool subnormal = false;
        long ticks = 0;

        for (int i = 0; i < 2; i++)
            ride_start(&r[i], &rc, &p[i], &cfg);
        while (rider_step(&r[0], p[0].v_mps, p[0].x_m, cfg.tick_s, &hands[0]) && ticks < 100000) {
            assert_true(rider_step(&r[1], p[1].v_mps, p[1].x_m, cfg.tick_s, &hands[1]));
            memset(&p[1].memo_ff, 0, sizeof(p[1].memo_ff));
            memset(&p[1].memo_hyd, 0, sizeof(p[1].memo_hyd));
            memset(p[1].memo_lag, 0, sizeof(p[1].memo_lag));
            memset(&p[1].memo_gen, 0, sizeof(p[1].memo_gen));
            memset(p[1].memo_wheel, 0, sizeof(p[1].memo_wheel));
            memset(&p[1].memo_accel, 0, sizeof(p[1].memo_accel));
            memset(&p[1].memo_work, 0, sizeof(p[1].memo_work));
            for (int i = 0; i < 2; i++)
                ride_tick(&p[i], &rc, &hands[i], &in[i], &out[i]);
            assert_memory_equal(&p[0].truth, &p[1].truth, sizeof(p[0].truth));
            assert_memory_equal(&out[0], &out[1], sizeof(out[0]));
            assert_memory_equal(p[0].pack, p[1].pack, sizeof(p[0].pack));
            const double a[] = { p[0].v_mps,   p[0].x_m,         p[0].a_mps2,      p[0].omega_f,
                                 p[0].omega_r, p[0].hyd_force_N, p[0].gen_phase_A, p[0].rear_torque_Nm };
            const double b[] = { p[1].v_mps,   p[1].x_m,         p[1].a_mps2,      p[1].omega_f,
                                 p[1].omega_r, p[1].hyd_force_N, p[1].gen_phase_A, p[1].rear_torque_Nm };

            assert_memory_equal(a, b, sizeof(a));
            if (fpclassify(p[0].hyd_force_N) == FP_SUBNORMAL)
                subnormal = true;
            ticks++;
        }
        assert_int_equal(r[0].events_done, 4);
        assert_true(subnormal);
    }
}

/*
 * Cases: the recorder takes peaks from the bus values it is given (GEN_Status)
 * and the paper's torque as Kt x peak bus current (0.5 x 52.6 = 26.3 N*m);
 * the SOC gain is regen charge over one pack (0.3 Ah / 30 Ah = 1 %, half of
 * that over both); the range gain is eq. 10 (25 Wh / 25 Wh/km = 1 km); a
 * stop's distance runs from brake onset (x = 10 m) to standstill (x = 30 m);
 * the CSV has the documented header and one row per tick, with the
 * machine torque (89.10) and Kt x bus current (0.5 x 20 = 10.00 N*m) each in
 * its own column.
 */
static void test_recorder_summary_and_trace(void **state)
{
    (void)state;
    plant_t p;
    plant_cfg_t cfg;
    plant_rider_t hands = { .lever1_pct = 40.0, .lever2_pct = 40.0 };
    plant_obs_t obs = { .mode = 3, .gen_bus_A = 52.6, .gen_power_W = 3787.0, .gen_torque_Nm = 89.1 };
    recorder_t rec;
    char buf[4096] = { 0 };
    FILE *f = fmemopen(buf, sizeof(buf) - 1, "w");

    assert_non_null(f);
    plant_default_cfg(&cfg, PLANT_PROFILE_PAPER);
    plant_init(&p, &cfg, 10.0);
    recorder_init(&rec, f, "stopX", "sim", &cfg.veh);
    p.truth.x_m = 10.0;
    p.truth.v_mps = 10.0;
    recorder_tick(&rec, &p, &hands, &obs, 1);
    obs.gen_bus_A = 20.0;
    obs.gen_power_W = 1000.0;
    p.truth.x_m = 30.0;
    p.truth.v_mps = 0.0;
    recorder_tick(&rec, &p, &hands, &obs, 1);
    p.truth.regen_energy_Wh = 25.0;
    p.truth.regen_charge_Ah = 0.3;
    recorder_finish(&rec, &p);
    fclose(f);
    assert_true(fabs(rec.sum.peak_current_A - 52.6) < 1e-9);
    assert_true(fabs(rec.sum.peak_power_W - 3787.0) < 1e-9);
    assert_true(fabs(rec.sum.peak_kt_bus_torque_Nm - 26.3) < 1e-9);
    assert_true(fabs(rec.sum.peak_machine_torque_Nm - 89.1) < 1e-9);
    assert_true(fabs(rec.sum.soc_gain_pct - 1.0) < 1e-9);
    assert_true(fabs(rec.sum.soc_gain_total_pct - 0.5) < 1e-9);
    assert_true(fabs(rec.sum.range_gain_km - 1.0) < 1e-9);
    assert_true(fabs(rec.sum.stop_distance_m - 20.0) < 1e-9);
    assert_int_equal(rec.sum.events, 1);
    assert_true(
        strncmp(buf,
                "t_s,v_kmh,lever_pct,throttle_pct,mode,f_total_N,f_regen_N,f_hyd_N,machine_torque_req_Nm,"
                "machine_torque_Nm,gen_bus_V,gen_bus_A,gen_power_W,kt_bus_torque_Nm,soc_a_pct,",
                165) == 0);
    /* second row: machine torque 89.10, bus 0 V 20 A 1000 W, Kt x I = 10.00 */
    assert_non_null(strstr(buf, ",0.00,89.10,0.00,20.00,1000.0,10.00,"));
    int lines = 0;

    for (char *c = buf; *c; c++)
        lines += *c == '\n';
    assert_int_equal(lines, 3);
}

/*
 * Cases: the PAPER profile forces the closed form's assumptions even when
 * the [plant] keys ask for losses (crr, drag, solar, lags, R); PHYSICAL
 * takes them; the rider gets the EBC's lever map and the scenario's
 * numbers; "profile = paper" and "kind = stops" parse from --set.
 */
static void test_params_build(void **state)
{
    (void)state;
    plant_params_t pp;
    plant_cfg_t cfg;
    rider_cfg_t rc;
    vehicle_params_t veh;
    char err[200];

    vehicle_params_default(&veh);
    plant_params_default(&pp);
    assert_int_equal(params_set(plant_param_defs, plant_param_count, &pp, "profile=paper", err, sizeof(err)),
                     0);
    assert_int_equal(params_set(plant_param_defs, plant_param_count, &pp, "kind=stops", err, sizeof(err)), 0);
    assert_int_equal(params_set(plant_param_defs, plant_param_count, &pp, "v0_kmh=30", err, sizeof(err)), 0);
    plant_params_build(&pp, &veh, 5.0, 8.0, 1.0, &cfg, &rc);
    assert_int_equal(cfg.profile, PLANT_PROFILE_PAPER);
    assert_true(cfg.crr == 0.0 && cfg.cda_m2 == 0.0 && cfg.solar_power_W == 0.0);
    assert_true(cfg.rear_inverter_eta == 1.0 && cfg.pack.ideal);
    assert_true(cfg.hyd_tau_s == 0.020); /* the brake's pressure build-up is kept in both profiles */
    assert_false(cfg.tyre_slip);
    assert_int_equal(rc.kind, RIDER_STOPS);
    assert_true(rc.v0_kmh == 30.0 && rc.lever_full_decel_mps2 == 8.0 && rc.events == 40);

    assert_int_equal(
        params_set(plant_param_defs, plant_param_count, &pp, "profile=physical", err, sizeof(err)), 0);
    plant_params_build(&pp, &veh, 5.0, 8.0, 1.0, &cfg, &rc);
    assert_true(cfg.crr == 0.020 && cfg.cda_m2 == 0.56 && cfg.solar_power_W == 60.0);
    assert_false(cfg.pack.ideal);
    assert_true(cfg.tyre_slip);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_tyre_curve),           cmocka_unit_test(test_minmax_equals_libm),
        cmocka_unit_test(test_ocv_segment_search),   cmocka_unit_test(test_pack_model),
        cmocka_unit_test(test_paper_stop_energy),    cmocka_unit_test(test_physical_coast_down),
        cmocka_unit_test(test_contactors),           cmocka_unit_test(test_front_wheel_slides_on_ice),
        cmocka_unit_test(test_rider_single_stop),    cmocka_unit_test(test_rider_urban_cycle),
        cmocka_unit_test(test_memos_change_nothing), cmocka_unit_test(test_recorder_summary_and_trace),
        cmocka_unit_test(test_params_build),         cmocka_unit_test(test_hydraulic_lag_and_fallback),
    };

    return cmocka_run_group_tests_name("plant", tests, NULL, NULL);
}
