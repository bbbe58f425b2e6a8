/*
 * plant.c - vehicle, wheels, brakes, machines and packs. See plant.h.
 *
 * Sign conventions: speeds and braking forces are positive; the rear
 * motor's torque is + when driving and - when regenerating; pack currents
 * are + into the pack.
 */
#include "plant.h"

#include <math.h>
#include <string.h>

#include "minmax.h"
#include "physics.h"

#define PLANT_TWO_PI 6.283185307179586

/* Brake torque below this (both wheels) is not braking, for the balance and kinetic-energy sums. */
#define PLANT_BRAKING_MIN_Nm 1.0

void plant_default_cfg(plant_cfg_t *cfg, plant_profile_t profile)
{
    bool paper = profile == PLANT_PROFILE_PAPER;

    memset(cfg, 0, sizeof(*cfg));
    vehicle_params_default(&cfg->veh);
    cfg->profile = profile;
    cfg->surface = SURFACE_DRY;
    cfg->tick_s = 0.010;
    cfg->substeps = 10;
    cfg->tyre_slip = !paper;
    /* Motorcycle rolling resistance 0.020 and Cd*A 0.56 m^2 (carculator two-wheeler data). */
    cfg->crr = paper ? 0.0 : 0.020;
    cfg->cda_m2 = paper ? 0.0 : 0.56;
    cfg->air_density_kg_m3 = 1.20;
    cfg->wheel_inertia_kgm2 = 0.6;
    /*
     * The hydraulic brake builds pressure in tens of ms in both profiles: the closed
     * form says nothing about it, and an instant one would over-brake at every onset
     * while the regen torque report is still on its way (docs/PLANT.md).
     */
    cfg->hyd_tau_s = 0.020;
    cfg->hyd_lever_full_N = 1800.0; /* 1 g at 100 % lever for 180 kg: a strong mechanical brake */
    cfg->gen_tau_s = paper ? 0.0 : 0.005;
    cfg->gen_heat_capacity_J_K = 4000.0;
    cfg->gen_cooling_W_K = 8.0;
    cfg->ambient_C = 25.0;
    cfg->rear_torque_max_Nm = 150.0;
    cfg->rear_power_max_W = 8000.0;
    cfg->rear_inverter_eta = paper ? 1.0 : 0.95;
    cfg->rear_tau_s = paper ? 0.0 : 0.020;
    cfg->pack.capacity_Ah = cfg->veh.pack_Ah;
    cfg->pack.ideal = paper;
    cfg->pack.ideal_V = cfg->veh.v_bus_V;
    cfg->pack.cells_series = 20;
    cfg->pack.ocv = &ocv_nmc_generic;
    /* 72 V 30 Ah as 20s6p of 5 Ah 21700 cells at ~25 mOhm each: 20 x 25 / 6 = 83 mOhm */
    cfg->pack.r_int_ohm = 0.08;
    cfg->pack.heat_capacity_J_K = 12000.0;
    cfg->pack.cooling_W_K = 2.0;
    cfg->pack.ambient_C = 25.0;
    cfg->soc_a0 = 0.80;
    cfg->soc_b0 = 0.50;
    cfg->solar_power_W = paper ? 0.0 : 60.0;
    cfg->switch_timeout_s = 0.050;
}

void plant_init(plant_t *p, const plant_cfg_t *cfg, double v0_mps)
{
    memset(p, 0, sizeof(*p));
    p->cfg = *cfg;
    p->tyre = tyre_for_surface(cfg->surface);
    p->pack[0].soc = cfg->soc_a0;
    p->pack[1].soc = cfg->soc_b0;
    for (int i = 0; i < 2; i++) {
        p->pack[i].temp_C = cfg->pack.ambient_C;
        p->pack[i].voltage_V = pack_open_circuit_V(&cfg->pack, &p->pack[i]);
        p->contactor[i] = ECBS_BMS_PACK_SWITCH_CMD_PACK_A_SWITCH_OPEN;
    }
    p->v_mps = v0_mps;
    p->omega_f = p->omega_r = v0_mps / cfg->veh.wheel_radius_m;
    p->gen_temp_C = cfg->ambient_C;
    p->weight_N = cfg->veh.mass_kg * PHYS_G_MPS2;
    p->grade_N = p->weight_N * sin(atan(cfg->grade_pct / 100.0));
    p->gen_m = vehicle_gen_machine(&cfg->veh);
    p->rear_m = vehicle_rear_machine(&cfg->veh);
}

/*
 * Memos. Between stops the hydraulic force decays exponentially towards 0
 * and ends in the subnormal range (below 2.2e-308), where it settles at a
 * value the lag no longer changes; every product, quotient and sum it then
 * enters (the wheel torques, the force demand, the acceleration, the load
 * split, the brake work) is a subnormal too, and each such operation costs
 * the CPU a microcode assist of some 100 cycles: about half of a paper run's
 * time went there. The generator's current and the rear torque (physical
 * profile) decay the same way after a stop. Those computations are pure functions of a few inputs
 * that stay the same substep after substep while the vehicle cruises or
 * stands, so the last inputs and results are kept and reused when the
 * inputs come again, compared bit for bit: the results are the very same
 * bits, only not computed again.
 */
static bool memo_hit(const plant_memo_t *m, const double *in, size_t n)
{
    return m->valid && memcmp(m->in, in, n * sizeof(double)) == 0;
}

static void memo_keep(plant_memo_t *m, const double *in, size_t n_in, const double *out, size_t n_out)
{
    memcpy(m->in, in, n_in * sizeof(double));
    memcpy(m->out, out, n_out * sizeof(double));
    m->valid = true;
}

/* First-order lag toward @target; tau <= 0 means follow at once. */
static double lag(double x, double target, double tau_s, double dt_s)
{
    if (tau_s <= 0.0 || dt_s >= tau_s)
        return target;
    return x + (target - x) * dt_s / tau_s;
}

/* lag() through @m: a settled lag (its output equal to its input) costs a comparison. */
static double lag_memo(plant_memo_t *m, double x, double target, double tau_s, double dt_s)
{
    const double key[4] = { x, target, tau_s, dt_s };

    if (memo_hit(m, key, 4))
        return m->out[0];
    double y = lag(x, target, tau_s, dt_s);

    memo_keep(m, key, 4, &y, 1);
    return y;
}

static double clampd(double x, double lo, double hi)
{
    return x < lo ? lo : (x > hi ? hi : x);
}

/* The pack on @bus, or -1 (both on one bus: the first; the BMS never does that). */
static int pack_on_bus(const plant_t *p, plant_switch_t bus)
{
    for (int i = 0; i < 2; i++)
        if (p->contactor[i] == bus)
            return i;
    return -1;
}

static void follow_switch_commands(plant_t *p, const plant_in_t *in, double dt_s)
{
    if (in->switch_status == RX_OK) {
        p->switch_lost_s = 0.0;
    } else {
        p->switch_lost_s += dt_s;
    }
    for (int i = 0; i < 2; i++) {
        plant_switch_t want = p->contactor[i];

        if (in->switch_status == RX_OK)
            want = in->switch_cmd[i];
        else if (p->switch_lost_s >= p->cfg.switch_timeout_s)
            want = ECBS_BMS_PACK_SWITCH_CMD_PACK_A_SWITCH_OPEN; /* the contactor drivers' own watchdog */
        if (want != p->contactor[i] && fabs(p->pack[i].current_A) > 1.0)
            p->truth.switch_under_load++;
        p->contactor[i] = want;
    }
}

/*
 * One wheel on the road. @brake_torque_Nm decelerates the wheel (+), @drive_torque_Nm
 * accelerates it (+). Returns the longitudinal tyre force on the vehicle
 * (+ forward) and updates the wheel's angular speed and slip.
 */
/* The slip that transmits @f_N on the load @fz_N (the stable branch), through @m, keyed also by the road. */
static double slip_for_force(const plant_t *p, plant_memo_t *m, double f_N, double fz_N)
{
    const double key[3] = { f_N, fz_N, p->surface_changed ? 1.0 : 0.0 };

    if (memo_hit(m, key, 3))
        return m->out[0];
    double k = tyre_kappa_for_mu(&p->tyre, f_N / fz_N);

    memo_keep(m, key, 3, &k, 1);
    return k;
}

/* @memo: this wheel's two memos, [0] its force demand and [1] its slip. */
static double wheel_force(plant_t *p, double *omega, bool *sliding, plant_memo_t *memo, double fz_N,
                          double drive_torque_Nm, double brake_torque_Nm, double dt_s, double *slip_out)
{
    const double r = p->cfg.veh.wheel_radius_m;
    const tyre_mf_t *ty = &p->tyre;
    double v = p->v_mps;
    double f_cap = ty->mu_peak * fz_N;
    double f_demand; /* + forward */
    const double key[2] = { drive_torque_Nm, brake_torque_Nm };

    if (memo_hit(&memo[0], key, 2)) {
        f_demand = memo[0].out[0];
    } else {
        f_demand = (drive_torque_Nm - brake_torque_Nm) / r;
        memo_keep(&memo[0], key, 2, &f_demand, 1);
    }

    if (v <= 0.0) {
        /* Standing: brakes hold, the drive pushes up to the friction limit. */
        *omega = 0.0;
        *sliding = false;
        *slip_out = 0.0;
        return f_demand > 0.0 ? minmax_fmin(f_demand, f_cap) : 0.0;
    }
    if (f_demand >= 0.0) {
        /* Traction: the rear controller's traction control keeps the force under the limit. */
        double f = minmax_fmin(f_demand, f_cap);
        double k = p->cfg.tyre_slip ? slip_for_force(p, &memo[1], f, fz_N) : 0.0;

        *sliding = false;
        *omega = v * (1.0 + k) / r;
        *slip_out = -k;
        return f;
    }
    double f_brake = -f_demand;

    if (!*sliding && f_brake <= f_cap) {
        double k = p->cfg.tyre_slip ? slip_for_force(p, &memo[1], f_brake, fz_N) : 0.0;

        *omega = v * (1.0 - k) / r;
        *slip_out = k;
        return -f_brake;
    }
    /*
     * Past the peak the wheel decelerates on its own: J dw/dt = F_x r - T_b,
     * with F_x from the falling branch of the curve. It recovers when the
     * brake torque falls below what the tyre transmits at the peak.
     */
    if (!*sliding) {
        *sliding = true;
        *omega = v * (1.0 - ty->kappa_peak) / r;
    }
    double k = clampd(1.0 - *omega * r / v, 0.0, 1.0);
    double fx = tyre_mu(ty, k) * fz_N;

    *omega += (fx * r - brake_torque_Nm) * dt_s / p->cfg.wheel_inertia_kgm2;
    if (*omega < 0.0)
        *omega = 0.0;
    k = clampd(1.0 - *omega * r / v, 0.0, 1.0);
    if (f_brake < f_cap && k <= ty->kappa_peak)
        *sliding = false;
    *slip_out = k;
    return -tyre_mu(ty, k) * fz_N;
}

/* What the nodes' commands and the rider's hands ask of the actuators: the same in every substep of a tick.
 */
typedef enum { REAR_OFF, REAR_REGEN, REAR_DRIVE } rear_demand_t;

typedef struct {
    double hyd_target_N; /* the hydraulic force to follow, >= 0 */
    double gen_set_A;    /* the generator's phase current setpoint while there is a pack to charge */
    rear_demand_t rear;  /* with a pack on the discharge bus: */
    double rear_Nm;      /* REAR_REGEN: the (negative) torque; REAR_DRIVE: before the power limit */
} tick_demand_t;

static void tick_demand(const plant_t *p, const plant_in_t *in, const plant_rider_t *rider, tick_demand_t *d)
{
    const plant_cfg_t *c = &p->cfg;
    double lever_pct = 0.5 * (rider->lever1_pct + rider->lever2_pct);

    /* Hydraulic brake: the EBC's modulator, or the lever's mechanical path when the EBC is silent. */
    /* A silent EBC, or one in FAULT (lever not trusted), leaves the rider's mechanical path braking. */
    double hyd_target = (in->brake_status == RX_OK && !in->brake_fault)
                            ? in->hyd_force_req_N
                            : lever_pct / 100.0 * c->hyd_lever_full_N;

    d->hyd_target_N = minmax_fmax(hyd_target, 0.0);
    /* Front generator: the power stage follows the setpoint while there is a pack to charge. */
    d->gen_set_A = (in->gen_cmd_status == RX_OK && in->gen_enable)
                       ? minmax_fmax(in->gen_phase_current_setpoint_A, 0.0)
                       : 0.0;
    /* Rear motor: throttle demand under the EBC's limit; no valid limit, no torque. */
    d->rear = REAR_OFF;
    d->rear_Nm = 0.0;
    if (in->rear_status == RX_OK) {
        if (in->rear_mode == ECBS_EBC_REAR_MOTOR_LIMIT_REAR_MODE_REGEN) {
            d->rear = REAR_REGEN;
            d->rear_Nm = -minmax_fmax(in->rear_regen_torque_req_Nm, 0.0);
        } else if (in->rear_mode != ECBS_EBC_REAR_MOTOR_LIMIT_REAR_MODE_CUTOFF) {
            double t = clampd(rider->throttle_pct, 0.0, 100.0) / 100.0 * c->rear_torque_max_Nm;

            d->rear = REAR_DRIVE;
            d->rear_Nm = minmax_fmin(t, minmax_fmax(in->rear_torque_limit_Nm, 0.0));
        }
    }
}

static void substep(plant_t *p, const plant_in_t *in, const tick_demand_t *dem, double dt_s)
{
    const plant_cfg_t *c = &p->cfg;
    const vehicle_params_t *veh = &c->veh;
    const double r = veh->wheel_radius_m;
    plant_truth_t *tr = &p->truth;

    follow_switch_commands(p, in, dt_s);
    int chg = pack_on_bus(p, ECBS_BMS_PACK_SWITCH_CMD_PACK_A_SWITCH_CHARGE_BUS);
    int dsg = pack_on_bus(p, ECBS_BMS_PACK_SWITCH_CMD_PACK_A_SWITCH_DISCHARGE_BUS);

    /* Weight transfer (eq. 11) from the deceleration of the last substep. */
    double ff;

    if (memo_hit(&p->memo_ff, &p->a_mps2, 1)) {
        ff = p->memo_ff.out[0];
    } else {
        ff = clampd(phys_front_load_fraction(veh->static_front_fraction, veh->cg_height_m, veh->wheelbase_m,
                                             -p->a_mps2),
                    0.0, 1.0);
        memo_keep(&p->memo_ff, &p->a_mps2, 1, &ff, 1);
    }
    double w_N = p->weight_N;

    tr->front_load_fraction = ff;

    /* The hydraulic force and its torque at each wheel. */
    const double hyd_key[4] = { p->hyd_force_N, dem->hyd_target_N, ff, dt_s };
    double hyd[3]; /* the force, the front and the rear torque */

    if (memo_hit(&p->memo_hyd, hyd_key, 4)) {
        memcpy(hyd, p->memo_hyd.out, sizeof(hyd));
    } else {
        hyd[0] = lag(p->hyd_force_N, dem->hyd_target_N, c->hyd_tau_s, dt_s);
        hyd[1] = phys_wheel_torque_Nm(hyd[0] * ff, r);
        hyd[2] = phys_wheel_torque_Nm(hyd[0] * (1.0 - ff), r);
        memo_keep(&p->memo_hyd, hyd_key, 4, hyd, 3);
    }
    p->hyd_force_N = hyd[0];
    double hyd_front_Nm = hyd[1], hyd_rear_Nm = hyd[2];

    double i_set = dem->gen_set_A;

    if (chg < 0 || p->omega_f <= 0.0)
        i_set = 0.0;
    p->gen_phase_A = lag_memo(&p->memo_lag[0], p->gen_phase_A, i_set, c->gen_tau_s, dt_s);
    double gen[2]; /* the generator's torque and its force at the wheel */

    if (memo_hit(&p->memo_gen, &p->gen_phase_A, 1)) {
        memcpy(gen, p->memo_gen.out, sizeof(gen));
    } else {
        gen[0] = phys_torque_Nm(veh->kt_Nm_per_A, p->gen_phase_A);
        gen[1] = phys_wheel_force_N(gen[0], r);
        memo_keep(&p->memo_gen, &p->gen_phase_A, 1, gen, 2);
    }
    double gen_T = gen[0];

    double rear_target = 0.0;

    if (dem->rear != REAR_OFF && dsg >= 0) {
        rear_target = dem->rear_Nm;
        if (dem->rear == REAR_DRIVE && p->omega_r > 0.0)
            rear_target = minmax_fmin(rear_target, c->rear_power_max_W / p->omega_r);
    }
    if (p->omega_r <= 0.0 && rear_target < 0.0)
        rear_target = 0.0;
    p->rear_torque_Nm = lag_memo(&p->memo_lag[1], p->rear_torque_Nm, rear_target, c->rear_tau_s, dt_s);

    /* Tyres. */
    double omega_f0 = p->omega_f, omega_r0 = p->omega_r;
    double slip_f = 0.0, slip_r = 0.0;
    bool front_was_sliding = p->front_sliding, rear_was_sliding = p->rear_sliding;
    double fx_f = wheel_force(p, &p->omega_f, &p->front_sliding, p->memo_wheel[0], ff * w_N, 0.0,
                              gen_T + hyd_front_Nm, dt_s, &slip_f);
    double rear_drive = minmax_fmax(p->rear_torque_Nm, 0.0),
           rear_brake = hyd_rear_Nm + minmax_fmax(-p->rear_torque_Nm, 0.0);
    double fx_r = wheel_force(p, &p->omega_r, &p->rear_sliding, p->memo_wheel[1], (1.0 - ff) * w_N,
                              rear_drive, rear_brake, dt_s, &slip_r);

    if (p->front_sliding && !front_was_sliding)
        tr->front_locks++;
    if (p->rear_sliding && !rear_was_sliding)
        tr->rear_locks++;

    /* Longitudinal dynamics. */
    double v = p->v_mps;
    double resist = 0.0;

    if (v > 0.0)
        resist = c->crr * w_N + 0.5 * c->air_density_kg_m3 * c->cda_m2 * v * v;
    double grade = p->grade_N;
    double f_net = fx_f + fx_r - resist - grade;
    const double accel_key[2] = { f_net, dt_s };
    double accel[2]; /* the acceleration and the speed it adds in the substep */

    if (memo_hit(&p->memo_accel, accel_key, 2)) {
        memcpy(accel, p->memo_accel.out, sizeof(accel));
    } else {
        accel[0] = f_net / veh->mass_kg;
        accel[1] = accel[0] * dt_s;
        memo_keep(&p->memo_accel, accel_key, 2, accel, 2);
    }
    double a = accel[0];
    double v_new = v + accel[1];

    if (v_new <= 0.0) {
        v_new = 0.0;
        a = v > 0.0 ? -v / dt_s : 0.0;
        if (v <= 0.0 && f_net <= 0.0)
            a = 0.0;
    }
    p->x_m += 0.5 * (v + v_new) * dt_s;
    p->v_mps = v_new;
    p->a_mps2 = a;
    /* Rolling wheels turn with the vehicle at the new speed (slip is + braking, - driving). */
    if (!p->front_sliding)
        p->omega_f = v_new * (1.0 - slip_f) / r;
    if (!p->rear_sliding)
        p->omega_r = v_new * (1.0 - slip_r) / r;

    /* Power flows. Mechanical power at the generator shaft and at the rear motor. */
    /* Mean shaft speeds over the substep: the trapezoid makes eq. 2 exact for a linear stop. */
    bool paper = c->profile == PLANT_PROFILE_PAPER;
    double w_f = 0.5 * (omega_f0 + p->omega_f), w_r = 0.5 * (omega_r0 + p->omega_r);
    double gen_mech_W = gen_T * w_f;
    const phys_machine_t *gen_m = &p->gen_m, *rear_m = &p->rear_m;
    /* paper: constant eta_g; physical: copper, iron and friction losses of the machine */
    double gen_elec_W = paper ? veh->eta_g * gen_mech_W : phys_machine_regen_W(gen_m, gen_T, w_f);
    double gen_bus_W =
        minmax_fmax(veh->eta_c * gen_elec_W, 0.0); /* after the voltage regulator (charging path) */
    double rear_mech_W = p->rear_torque_Nm * w_r;
    double rear_bus_W; /* + drawn from the discharge bus */

    if (rear_mech_W >= 0.0) {
        double shaft_W = paper ? rear_mech_W : phys_machine_drive_W(rear_m, p->rear_torque_Nm, w_r);

        /* x / 1 is x, exactly (the paper profile's lossless inverter): no division */
        rear_bus_W = c->rear_inverter_eta == 1.0 ? shaft_W : shaft_W / c->rear_inverter_eta;
    } else if (paper)
        rear_bus_W = veh->baseline_eta * veh->eta_c * rear_mech_W; /* baseline regen: negative draw */
    else /* regen through the same charging electronics as the generator's */
        rear_bus_W = -veh->eta_c * minmax_fmax(phys_machine_regen_W(rear_m, -p->rear_torque_Nm, w_r), 0.0);

    double solar_W = (chg >= 0) ? c->solar_power_W : 0.0;
    double i_pack[2] = { 0.0, 0.0 };
    double gen_bus_A = 0.0;

    if (chg >= 0) {
        double chg_W = gen_bus_W + solar_W;

        gen_bus_A = pack_current_for_power(&c->pack, &p->pack[chg], gen_bus_W);
        /* no sun: the same power to the same pack, the same current (a pure function, no second division) */
        i_pack[chg] += memcmp(&chg_W, &gen_bus_W, sizeof(chg_W)) == 0
                           ? gen_bus_A
                           : pack_current_for_power(&c->pack, &p->pack[chg], chg_W);
    }
    if (dsg >= 0)
        i_pack[dsg] += pack_current_for_power(&c->pack, &p->pack[dsg], -rear_bus_W);
    for (int i = 0; i < 2; i++)
        pack_step(&c->pack, &p->pack[i], i_pack[i], dt_s);

    /* Generator copper heating (physical profile). */
    if (c->profile == PLANT_PROFILE_PHYSICAL && c->gen_heat_capacity_J_K > 0.0) {
        double heat = p->gen_phase_A * p->gen_phase_A * veh->gen_phase_R_ohm;

        p->gen_temp_C +=
            (heat - c->gen_cooling_W_K * (p->gen_temp_C - c->ambient_C)) * dt_s / c->gen_heat_capacity_J_K;
    }

    p->t_s += dt_s;
    tr->t_s = p->t_s;
    tr->x_m = p->x_m;
    tr->v_mps = p->v_mps;
    tr->a_mps2 = p->a_mps2;
    tr->f_regen_N = gen[1];
    tr->f_hyd_N = p->hyd_force_N;
    tr->f_front_N = -fx_f;
    tr->f_rear_N = fx_r;
    tr->gen_torque_Nm = gen_T;
    tr->gen_bus_power_W = gen_bus_W;
    tr->gen_bus_current_A = gen_bus_A;
    tr->rear_torque_Nm = p->rear_torque_Nm;
    tr->front_slip = slip_f;
    tr->rear_slip = slip_r;
    tr->rear_regen_torque_Nm = minmax_fmax(-p->rear_torque_Nm, 0.0);
    double brake_front_Nm = gen_T + hyd_front_Nm, brake_rear_Nm = rear_brake;

    const double work_key[5] = { brake_front_Nm, brake_rear_Nm, w_f, w_r, dt_s };

    if (fabs(brake_front_Nm) <= 0x1p-1064 && fabs(brake_rear_Nm) <= 0x1p-1064 && fabs(w_f) <= 256.0 &&
        fabs(w_r) <= 256.0 && dt_s <= 0x1p-9) {
        /*
         * Only the settled subnormal residue of the brakes, the wheels below 256 rad/s: rounding is
         * monotone, so |T w| <= 2^-1056 each, their sum <= 2^-1055, times dt <= 2^-1064, over 3600
         * below 2^-1075, half the smallest subnormal: the term rounds to +-0, and adding +-0 leaves
         * the sum as it is (it starts at +0 and so is never -0). Nothing to add, nothing to compute.
         */
    } else if (memo_hit(&p->memo_work, work_key, 5)) {
        tr->brake_work_Wh += p->memo_work.out[0];
    } else {
        double work_Wh = phys_J_to_Wh((brake_front_Nm * w_f + brake_rear_Nm * w_r) * dt_s);

        memo_keep(&p->memo_work, work_key, 5, &work_Wh, 1);
        tr->brake_work_Wh += work_Wh;
    }
    /* "braking": more than a residue of torque (the hydraulic lag decays towards 0, never to it) */
    if (brake_front_Nm + brake_rear_Nm > PLANT_BRAKING_MIN_Nm && v_new < v) {
        tr->brake_kinetic_Wh +=
            phys_J_to_Wh(phys_kinetic_energy_J(veh->mass_kg, v) - phys_kinetic_energy_J(veh->mass_kg, v_new));
        tr->front_brake_Ns += minmax_fmax(-fx_f, 0.0) * dt_s;
        tr->rear_brake_Ns += minmax_fmax(-fx_r, 0.0) * dt_s;
    }
    tr->regen_energy_Wh += phys_J_to_Wh(gen_bus_W * dt_s);
    tr->regen_charge_Ah += gen_bus_A * dt_s / 3600.0;
    tr->rear_regen_bus_W = 0.0;
    tr->rear_regen_bus_A = 0.0;
    if (rear_bus_W < 0.0 && dsg >= 0) {
        tr->rear_regen_bus_W = -rear_bus_W;
        tr->rear_regen_bus_A = pack_current_for_power(&c->pack, &p->pack[dsg], -rear_bus_W);
        tr->rear_regen_energy_Wh += phys_J_to_Wh(-rear_bus_W * dt_s);
        tr->regen_charge_Ah += tr->rear_regen_bus_A * dt_s / 3600.0;
    } else if (dsg >= 0)
        tr->drive_energy_Wh += phys_J_to_Wh(rear_bus_W * dt_s);
    tr->solar_energy_Wh += phys_J_to_Wh(solar_W * dt_s);
}

void plant_step(plant_t *p, const plant_in_t *in, const plant_rider_t *rider, plant_out_t *out)
{
    const plant_cfg_t *c = &p->cfg;
    int n = c->substeps > 0 ? c->substeps : 1;
    double dt = c->tick_s / n;

    if (c->surface_change_s > 0.0 && !p->surface_changed && p->t_s >= c->surface_change_s) {
        p->tyre = tyre_for_surface(c->surface_after);
        p->surface_changed = true;
    }
    tick_demand_t dem;

    tick_demand(p, in, rider, &dem);
    for (int i = 0; i < n; i++)
        substep(p, in, &dem, dt);

    const double r = c->veh.wheel_radius_m;
    int chg = pack_on_bus(p, ECBS_BMS_PACK_SWITCH_CMD_PACK_A_SWITCH_CHARGE_BUS);

    memset(out, 0, sizeof(*out));
    out->lever1_pct = rider->lever1_pct;
    out->lever2_pct = rider->lever2_pct;
    out->throttle_pct = rider->throttle_pct;
    out->front_wheel_kmh = phys_mps_to_kmh(p->omega_f * r);
    out->rear_wheel_kmh = phys_mps_to_kmh(p->omega_r * r);
    out->accel_mps2 = p->a_mps2;
    out->gen_phase_current_A = p->gen_phase_A;
    out->gen_bus_V = chg >= 0 ? p->pack[chg].voltage_V : 0.0;
    out->gen_bus_A = p->truth.gen_bus_current_A;
    out->gen_rotor_rpm = p->omega_f * 60.0 / PLANT_TWO_PI;
    out->gen_temp_C = p->gen_temp_C;
    for (int i = 0; i < 2; i++) {
        out->pack[i].voltage_V = p->pack[i].voltage_V;
        out->pack[i].current_A = p->pack[i].current_A;
        out->pack[i].temp_C = p->pack[i].temp_C;
        out->pack[i].switch_fb = p->contactor[i];
    }
    if (c->solar_power_W > 0.0) {
        out->mppt_state = chg >= 0 ? 1 : 2;
        out->solar_V = chg >= 0 ? p->pack[chg].voltage_V : 0.0;
        out->solar_A = chg >= 0 ? phys_current_for_power_A(c->solar_power_W, out->solar_V) : 0.0;
    }
}
