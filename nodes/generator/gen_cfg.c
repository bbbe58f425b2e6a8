/*
 * gen_cfg.c - the [generator] parameter table and the checks across rows.
 *
 * Defaults are sized so that the paper's scenarios are not clipped; the
 * numbers behind each one are in docs/GENERATOR.md ("Parameters"). The
 * Table IV values (Kt, eta_g, eta_c) come from [vehicle] (common/vehicle.c).
 */
#include <errno.h>
#include <stddef.h>
#include <stdio.h>

#include "errmsg.h"
#include "gen.h"
#include "startup_grace.h"

#define ROW(name, def, lo, hi, lo_open, hi_open, help)                                             \
    {                                                                                              \
        "generator", #name, PARAM_DOUBLE, offsetof(gen_cfg_t, name), (def), (lo), (hi), (lo_open), \
            (hi_open), (help)                                                                      \
    }

const param_def_t gen_param_defs[] = {
    ROW(phase_current_max_A, 200.0, 0.0, 400.0, true, false,
        "phase-current setpoint limit, A (60 km/h Table V stop needs 178 A)"),
    ROW(phase_current_trip_A, 300.0, 0.0, 400.0, true, false,
        "sensed phase current above this is an over-current fault, A"),
    ROW(power_max_W, 6000.0, 0.0, 20000.0, true, false,
        "mechanical power limit T*omega, W (60 km/h stop peaks at 4.95 kW)"),
    ROW(emf_min_V, 1.0, 0.0, 50.0, false, false, "back-EMF below which there is no regen, V (Ke = Kt)"),
    ROW(emf_fade_V, 1.0, 0.0, 50.0, false, false, "linear regen fade-in band above emf_min_V, V (0: a step)"),
    ROW(bus_voltage_max_V, 84.0, 0.0, 150.0, true, false,
        "bus over-voltage limit, V (20S Li-ion at 4.2 V/cell)"),
    ROW(ov_band_V, 2.0, 0.0, 20.0, true, false,
        "current is reduced linearly over this band below the limit, V"),
    ROW(temp_derate_C, 120.0, -40.0, 200.0, false, false, "machine temperature where derating starts, degC"),
    ROW(temp_cut_C, 150.0, -40.0, 200.0, false, false,
        "machine temperature where torque is cut (FAULT), degC"),
    ROW(temp_hyst_C, 10.0, 0.0, 100.0, true, false, "the cut is left below temp_cut_C minus this, degC"),
    ROW(slew_A_per_s, 10000.0, 0.0, 1e6, true, false,
        "phase-current setpoint slew limit, A/s (limits apply at once)"),
    ROW(cmd_loss_ramp_ms, 50.0, 0.0, 1000.0, false, false,
        "EBC command lost or invalid: setpoint ramps to zero within this, ms"),
    ROW(fault_recover_ms, 100.0, 0.0, 60000.0, false, false,
        "FAULT is left after its causes have been clear this long, ms"),
    ROW(bms_lost_charge_A, 0.0, 0.0, 300.0, false, false,
        "charge acceptance assumed while BMS_Limits is lost, A (0: no regen)"),
    STARTUP_GRACE_ROW("generator", gen_cfg_t),
};

const size_t gen_param_count = sizeof(gen_param_defs) / sizeof(gen_param_defs[0]);

void gen_cfg_default(gen_cfg_t *cfg)
{
    vehicle_params_default(&cfg->veh);
    params_defaults(gen_param_defs, gen_param_count, cfg);
}

int gen_cfg_check(const gen_cfg_t *cfg, char *err, size_t err_len)
{
    if (!(cfg->veh.kt_Nm_per_A > 0.0))
        return errmsg(err, err_len, -EINVAL,
                      "[vehicle] kt_Nm_per_A = %g: the generator needs a torque constant > 0",
                      cfg->veh.kt_Nm_per_A);
    if (!(cfg->veh.eta_g > 0.0 && cfg->veh.eta_c > 0.0))
        return errmsg(err, err_len, -EINVAL, "[vehicle] eta_g = %g, eta_c = %g: the generator needs both > 0",
                      cfg->veh.eta_g, cfg->veh.eta_c);
    if (!(cfg->phase_current_trip_A > cfg->phase_current_max_A))
        return errmsg(err, err_len, -EINVAL,
                      "[generator] phase_current_trip_A = %g must be above phase_current_max_A = %g "
                      "(else every full-torque setpoint trips)",
                      cfg->phase_current_trip_A, cfg->phase_current_max_A);
    if (!(cfg->temp_derate_C < cfg->temp_cut_C))
        return errmsg(err, err_len, -EINVAL, "[generator] temp_derate_C = %g must be below temp_cut_C = %g",
                      cfg->temp_derate_C, cfg->temp_cut_C);
    if (!(cfg->ov_band_V < cfg->bus_voltage_max_V))
        return errmsg(err, err_len, -EINVAL,
                      "[generator] ov_band_V = %g must be below bus_voltage_max_V = %g", cfg->ov_band_V,
                      cfg->bus_voltage_max_V);
    return 0;
}
