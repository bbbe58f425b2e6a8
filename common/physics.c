/*
 * physics.c - the paper's equations (1)-(11). See physics.h for the contract.
 */
#include "physics.h"

#include <float.h>
#include <math.h>

#include "exact_math.h"

double phys_kmh_to_mps(double v_kmh)
{
    return v_kmh / 3.6;
}

double phys_mps_to_kmh(double v_mps)
{
    return v_mps * 3.6;
}

double phys_J_to_Wh(double e_J)
{
    /* A zero over 3600 is that very zero (its sign too): no division, as for most of a run's substeps. */
    if (e_J == 0.0)
        return e_J;
    return e_J / 3600.0;
}

double phys_Wh_to_J(double e_Wh)
{
    return e_Wh * 3600.0;
}

double phys_kinetic_energy_J(double mass_kg, double v_mps)
{
    return 0.5 * mass_kg * v_mps * v_mps;
}

double phys_recovered_energy_J(double eta_g, double eta_c, double fw, double mass_kg, double vi_mps,
                               double vf_mps)
{
    double de = phys_kinetic_energy_J(mass_kg, vi_mps) - phys_kinetic_energy_J(mass_kg, vf_mps);

    /* Speeding up is not a braking event: nothing is recovered. */
    if (de <= 0.0)
        return 0.0;
    return eta_g * eta_c * fw * de;
}

double phys_power_W(double v_V, double i_A)
{
    return v_V * i_A;
}

double phys_current_for_power_A(double p_W, double v_V)
{
    if (v_V <= 0.0)
        return 0.0;
    /* No power: a zero over a positive voltage (infinite too, not NaN) is that very zero, no division. */
    if (p_W == 0.0 && v_V == v_V)
        return p_W;
    return p_W / v_V;
}

double phys_soc_after(double soc, double i_A, double dt_s, double capacity_Ah)
{
    /* Ah -> As: the integral of eq. 4 is in ampere-seconds. */
    const double charge_As = i_A * dt_s, capacity_As = capacity_Ah * 3600.0;

    /* A pack without current (the idle one, every substep): a zero divided by a positive finite
     * number is that very zero, so the division (tens of cycles) is not done. */
    if (charge_As == 0.0 && capacity_As > 0.0 && capacity_As <= DBL_MAX)
        return soc + charge_As;
    return soc + charge_As / capacity_As;
}

double phys_torque_Nm(double kt_Nm_per_A, double i_A)
{
    return kt_Nm_per_A * i_A;
}

double phys_current_for_torque_A(double kt_Nm_per_A, double t_Nm)
{
    if (kt_Nm_per_A <= 0.0)
        return 0.0;
    return t_Nm / kt_Nm_per_A;
}

double phys_hydraulic_force_N(double f_total_N, double f_regen_N)
{
    double f = f_total_N - f_regen_N;

    /* Regen beyond the demand is the allocator's bug; the hydraulic path never pushes back. */
    return f > 0.0 ? f : 0.0;
}

double phys_brake_force_N(double mass_kg, double decel_mps2)
{
    return mass_kg * decel_mps2;
}

double phys_speed_at(double v0_mps, double decel_mps2, double t_s)
{
    double v = v0_mps - decel_mps2 * t_s;

    return v > 0.0 ? v : 0.0;
}

double phys_stop_time_s(double v0_mps, double decel_mps2)
{
    if (decel_mps2 <= 0.0)
        return 0.0;
    return v0_mps / decel_mps2;
}

double phys_stop_distance_m(double v0_mps, double decel_mps2)
{
    if (decel_mps2 <= 0.0)
        return 0.0;
    return v0_mps * v0_mps / (2.0 * decel_mps2);
}

double phys_regen_power_W(double eta_g, double eta_c, double fw, double mass_kg, double decel_mps2,
                          double v_mps)
{
    return eta_g * eta_c * fw * mass_kg * decel_mps2 * v_mps;
}

double phys_baseline_energy_J(double baseline_eta, double eta_c, double fw, double mass_kg, double vi_mps,
                              double vf_mps)
{
    /* The rear machine sees whatever the front share leaves. */
    return phys_recovered_energy_J(baseline_eta, eta_c, 1.0 - fw, mass_kg, vi_mps, vf_mps);
}

double phys_stop_energy_discrete_J(double eta_g, double eta_c, double fw, double mass_kg, double decel_mps2,
                                   double v0_mps, double dt_s)
{
    double t_stop = phys_stop_time_s(v0_mps, decel_mps2);
    double e = 0.0;

    if (dt_s <= 0.0 || decel_mps2 <= 0.0)
        return 0.0;
    /* Step index times dt, not a running sum of dt: no drift over many steps. */
    for (long k = 0;; k++) {
        double t = (double)k * dt_s;
        double step = dt_s;

        if (t >= t_stop)
            break;
        if (t + step > t_stop)
            step = t_stop - t;
        e += phys_regen_power_W(eta_g, eta_c, fw, mass_kg, decel_mps2, phys_speed_at(v0_mps, decel_mps2, t)) *
             step;
    }
    return e;
}

double phys_cycle_energy(int n_events, double e_event)
{
    return (double)n_events * e_event;
}

double phys_range_gain_km(double e_cycle_Wh, double e_avg_Wh_per_km)
{
    if (e_avg_Wh_per_km <= 0.0)
        return 0.0;
    return e_cycle_Wh / e_avg_Wh_per_km;
}

double phys_soc_gain_pct(double e_Wh, double pack_V, double pack_Ah)
{
    double cap_Wh = pack_V * pack_Ah;

    if (cap_Wh <= 0.0)
        return 0.0;
    return 100.0 * e_Wh / cap_Wh;
}

double phys_front_load_fraction(double static_front_fraction, double cg_height_m, double wheelbase_m,
                                double decel_mps2)
{
    return static_front_fraction + cg_height_m * decel_mps2 / (wheelbase_m * PHYS_G_MPS2);
}

double phys_allocation_ratio(double fw, double front_load_fraction)
{
    if (front_load_fraction <= 0.0)
        return 0.0;
    return fw / front_load_fraction;
}

double phys_wheel_torque_Nm(double force_N, double r_m)
{
    return force_N * r_m;
}

double phys_wheel_force_N(double torque_Nm, double r_m)
{
    if (r_m <= 0.0)
        return 0.0;
    return torque_Nm / r_m;
}

/* ---- machine losses (past the paper) ---------------------------------- */

double phys_machine_loss_W(const phys_machine_t *m, double torque_Nm, double omega_rad_s)
{
    if (torque_Nm == 0.0)
        return 0.0;
    double i_A = phys_current_for_torque_A(m->kt_Nm_per_A, fabs(torque_Nm));
    double w = omega_rad_s > 0.0 ? omega_rad_s : 0.0;

    return i_A * i_A * m->r_ohm + m->k1_W_s_per_rad * w + m->k2_W_s2_per_rad2 * w * w;
}

double phys_machine_regen_W(const phys_machine_t *m, double torque_Nm, double omega_rad_s)
{
    return torque_Nm * omega_rad_s - phys_machine_loss_W(m, torque_Nm, omega_rad_s);
}

double phys_machine_drive_W(const phys_machine_t *m, double torque_Nm, double omega_rad_s)
{
    return torque_Nm * omega_rad_s + phys_machine_loss_W(m, torque_Nm, omega_rad_s);
}

double phys_machine_best_regen_torque_Nm(const phys_machine_t *m, double omega_rad_s, double cap_Nm)
{
    if (cap_Nm <= 0.0)
        return 0.0;
    if (m->r_ohm <= 0.0)
        return cap_Nm;
    double w = omega_rad_s > 0.0 ? omega_rad_s : 0.0;
    double t = w * m->kt_Nm_per_A * m->kt_Nm_per_A / (2.0 * m->r_ohm);

    return t < cap_Nm ? t : cap_Nm;
}

double phys_machine_torque_for_regen_W(const phys_machine_t *m, double p_W, double omega_rad_s, double cap_Nm)
{
    double best = phys_machine_best_regen_torque_Nm(m, omega_rad_s, cap_Nm);

    if (p_W <= 0.0)
        return 0.0;
    if (phys_machine_regen_W(m, best, omega_rad_s) <= p_W)
        return best;
    double w = omega_rad_s > 0.0 ? omega_rad_s : 0.0;
    double fixed = m->k1_W_s_per_rad * w + m->k2_W_s2_per_rad2 * w * w + p_W;

    if (m->r_ohm <= 0.0)
        return w > 0.0 ? fixed / w : 0.0;
    /* a T^2 - w T + fixed = 0, a = R / kt^2: the lower root, written to avoid cancellation */
    double a = m->r_ohm / (m->kt_Nm_per_A * m->kt_Nm_per_A);
    double disc = w * w - 4.0 * a * fixed;

    if (disc < 0.0)
        disc = 0.0;
    return 2.0 * fixed / (w + ecbs_sqrt(disc));
}
