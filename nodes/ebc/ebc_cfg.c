/*
 * ebc_cfg.c - the [ebc] section of config/ecbs.ini: one row per key, with its
 * built-in default, allowed range and meaning. docs/EBC.md explains the
 * choice of each default. The Table IV numbers are the [vehicle] section
 * (common/vehicle.c), not repeated here.
 */
#include <errno.h>
#include <stddef.h>
#include <stdio.h>

#include "ebc.h"
#include "errmsg.h"
#include "lazy_pow.h"
#include "params.h"
#include "startup_grace.h"
#include "vehicle.h"

#define ROW(key, def, lo, hi, lo_open, hi_open, help)                                                        \
    {                                                                                                        \
        "ebc", #key, PARAM_DOUBLE, offsetof(ebc_cfg_t, key), (def), (lo), (hi), (lo_open), (hi_open), (help) \
    }

static const char *const ebc_allocation_names[] = { "paper", "loss_aware", NULL };

const param_def_t ebc_param_defs[] = {
    ROW(lever_deadband_pct, 5.0, 0.0, 50.0, false, false, "lever travel without demand, %"),
    ROW(lever_curve_exp, 1.0, 0.5, 3.0, false, false, "lever characteristic exponent (1 = linear)"),
    ROW(decel_max_mps2, 8.0, 0.0, 12.0, true, false, "demanded deceleration at full lever, m/s^2"),
    ROW(lever_filter_ms, 20.0, 0.0, 500.0, false, false, "lever low-pass time constant, ms (0 = off)"),
    ROW(lever_filter_bypass_pct, 3.0, 0.0, 100.0, false, false, "lever change that skips the filter, %"),
    ROW(lever_tolerance_pct, 8.0, 0.0, 50.0, true, false, "allowed lever channel disagreement, %"),
    ROW(lever_disagree_ms, 50.0, 0.0, 2000.0, false, false,
        "disagreement longer than this is a lever fault, ms"),
    ROW(throttle_on_pct, 5.0, 0.0, 100.0, false, false, "throttle above: ACCELERATION, %"),
    ROW(throttle_off_pct, 3.0, 0.0, 100.0, false, false, "throttle below: back to CRUISING, %"),
    ROW(brake_on_mps2, 0.10, 0.0, 12.0, true, false, "demand above: LIGHT braking, m/s^2"),
    ROW(brake_off_mps2, 0.05, 0.0, 12.0, false, false, "demand below: braking ends, m/s^2"),
    ROW(medium_on_mps2, 2.0, 0.0, 12.0, true, false, "demand above: MEDIUM braking, m/s^2"),
    ROW(medium_off_mps2, 1.6, 0.0, 12.0, true, false, "demand below: back to LIGHT, m/s^2"),
    ROW(emergency_on_mps2, 5.0, 0.0, 12.0, true, false, "demand above: EMERGENCY braking, m/s^2"),
    ROW(emergency_off_mps2, 4.2, 0.0, 12.0, true, false, "demand below: back to MEDIUM, m/s^2"),
    ROW(emergency_rate_pct_per_s, 500.0, 0.0, 100000.0, true, false,
        "lever rate that triggers EMERGENCY, %/s"),
    ROW(emergency_hold_ms, 500.0, 0.0, 5000.0, false, false, "EMERGENCY held after a rate trigger, ms"),
    ROW(rear_torque_full_Nm, 250.0, 0.0, 400.0, false, false, "rear motor limit in TRACTION, N*m"),
    ROW(rear_reduced_fraction, 0.5, 0.0, 1.0, false, false, "rear limit in REDUCED as a fraction of full"),
    ROW(alloc_margin_k, 0.89, 0.0, 1.0, true, false, "regen share = k * Wf/W(a) (paper VI-E: 0.89)"),
    ROW(regen_torque_max_Nm, 200.0, 0.0, 200.0, true, false, "front generator request ceiling, N*m"),
    ROW(mu_est, 0.9, 0.0, 1.5, true, false, "tyre-road friction estimate (dry asphalt 0.9)"),
    ROW(traction_margin, 0.8, 0.0, 1.0, true, false, "regen force <= margin * mu * wheel load"),
    ROW(fade_start_kmh, 8.0, 0.0, 100.0, false, false, "regen fades out below this speed, km/h"),
    ROW(fade_end_kmh, 2.0, 0.0, 100.0, false, false, "regen is zero below this speed, km/h"),
    ROW(bms_v_floor_mps, 1.0, 0.0, 30.0, true, false, "speed floor of the BMS current -> force cap, m/s"),
    ROW(regen_slew_up_Nm_per_s, 600.0, 0.0, 100000.0, true, false, "regen demand rise limit, N*m/s"),
    ROW(regen_slew_down_Nm_per_s, 1500.0, 0.0, 100000.0, true, false, "regen demand fall limit, N*m/s"),
    ROW(slip_threshold, 0.10, 0.0, 1.0, true, true, "wheel slip above: regen cut at once"),
    ROW(slip_release, 0.05, 0.0, 1.0, false, true, "wheel slip below: regen restored gradually"),
    ROW(slip_min_speed_kmh, 5.0, 0.0, 100.0, false, false, "no slip computed below this speed, km/h"),
    ROW(slip_ref_margin_mps2, 1.0, 0.0, 10.0, false, false,
        "slip reference falls at measured decel + this, m/s^2"),
    ROW(slip_restore_Nm_per_s, 200.0, 0.0, 100000.0, true, false,
        "regen ceiling ramp after a slip cut, N*m/s"),
    ROW(slip_learn_fraction, 0.7, 0.0, 1.0, true, false,
        "restore ceiling after a slip cut, fraction of the cut torque"),
    ROW(slip_learn_hold_ms, 1000.0, 0.0, 60000.0, false, false,
        "how long that ceiling holds after the last slip, ms"),
    ROW(fault_recover_ms, 500.0, 0.0, 60000.0, false, false,
        "healthy time (lever released) to clear a fault, ms"),
    STARTUP_GRACE_ROW("ebc", ebc_cfg_t),
    ROW(event_delta_pct, 1.0, 0.0, 100.0, true, false, "lever change that sends EBC_BrakeCmd at once, %"),
    { "ebc", "single_motor_baseline", PARAM_BOOL, offsetof(ebc_cfg_t, single_motor_baseline), 0.0, 0.0, 1.0,
      false, false, "regen through the rear motor, front generator off (Fig. 5)" },
    ROW(rear_regen_torque_max_Nm, 200.0, 0.0, 400.0, true, false,
        "rear regen request ceiling (baseline, loss_aware), N*m"),
    { .section = "ebc",
      .name = "allocation",
      .type = PARAM_ENUM,
      .offset = offsetof(ebc_cfg_t, allocation),
      .def = EBC_ALLOC_PAPER,
      .help = "paper: the paper's front-only regen share; loss_aware: both machines at their best points",
      .choices = ebc_allocation_names },
    ROW(rear_regen_current_max_A, 60.0, 0.0, 300.0, false, false,
        "loss_aware: charge current the discharge pack takes from the rear motor, A (2 C)"),
};

const size_t ebc_param_count = sizeof(ebc_param_defs) / sizeof(ebc_param_defs[0]);

void ebc_cfg_default(ebc_cfg_t *cfg)
{
    vehicle_params_default(&cfg->veh);
    params_defaults(ebc_param_defs, ebc_param_count, cfg);
}

/* One "a < b" rule between two keys. */
typedef struct {
    size_t lo_off, hi_off;
    const char *lo_key, *hi_key;
} order_rule_t;

#define ORDER(lo, hi)                                              \
    {                                                              \
        offsetof(ebc_cfg_t, lo), offsetof(ebc_cfg_t, hi), #lo, #hi \
    }

static const order_rule_t order_rules[] = {
    ORDER(brake_off_mps2, brake_on_mps2),         ORDER(brake_on_mps2, medium_off_mps2),
    ORDER(medium_off_mps2, medium_on_mps2),       ORDER(medium_on_mps2, emergency_off_mps2),
    ORDER(emergency_off_mps2, emergency_on_mps2), ORDER(throttle_off_pct, throttle_on_pct),
    ORDER(fade_end_kmh, fade_start_kmh),          ORDER(slip_release, slip_threshold),
};

static double field(const ebc_cfg_t *cfg, size_t off)
{
    return *(const double *)(const void *)((const char *)cfg + off);
}

int ebc_cfg_check(const ebc_cfg_t *cfg, char *err, size_t err_len)
{
    for (size_t i = 0; i < sizeof(order_rules) / sizeof(order_rules[0]); i++) {
        const order_rule_t *r = &order_rules[i];
        double lo = field(cfg, r->lo_off), hi = field(cfg, r->hi_off);
        if (!(lo < hi))
            return errmsg(err, err_len, -EINVAL, "[ebc] %s = %g must be below %s = %g", r->lo_key, lo,
                          r->hi_key, hi);
    }
    if (cfg->emergency_on_mps2 > cfg->decel_max_mps2)
        return errmsg(err, err_len, -EINVAL,
                      "[ebc] emergency_on_mps2 = %g must not exceed decel_max_mps2 = %g",
                      cfg->emergency_on_mps2, cfg->decel_max_mps2);
    if (cfg->veh.wheel_radius_m <= 0.0 || cfg->veh.mass_kg <= 0.0 || cfg->veh.eta_c <= 0.0 ||
        cfg->veh.eta_g <= 0.0 || cfg->veh.baseline_eta <= 0.0)
        return errmsg(err, err_len, -EINVAL,
                      "[vehicle] wheel_radius_m, mass_kg, eta_g, eta_c and baseline_eta must be positive");
    /* Only a non-linear lever needs pow: libm is loaded now, while a failure can still be reported. */
    if (cfg->lever_curve_exp != 1.0) {
        char why[160];
        if (lazy_pow_load(why, sizeof(why)) < 0)
            return errmsg(err, err_len, -ENOENT, "[ebc] lever_curve_exp = %g: %s", cfg->lever_curve_exp, why);
    }
    return 0;
}
