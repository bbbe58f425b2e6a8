/*
 * ebc.c - EBC logic. See ebc.h for the contract and docs/EBC.md for the
 * behaviour, the parameters and the safe-reaction table.
 */
#include "ebc.h"

#include <math.h>
#include <string.h>

#include "ebc_alloc.h"
#include "ecbs_assert.h"
#include "exact_math.h"
#include "lazy_pow.h"
#include "physics.h"

/* The inputs the start-up grace follows (common/startup_grace.h). */
enum { EBC_IN_RIDER, EBC_IN_WHEEL, EBC_IN_GEN, EBC_IN_BMS };

/* Brake levels behind the braking modes. */
enum { LVL_NONE = 0, LVL_LIGHT = 1, LVL_MEDIUM = 2, LVL_EMERGENCY = 3 };

/* The slip reference may exceed the faster wheel by at most this ratio (+1 km/h). */
#define V_EST_MAX_RATIO 1.5

/* A lever channel may read slightly above 100 % from sensor spread; beyond that it is broken. */
#define LEVER_RANGE_SLACK_pct 0.5

static double clamp(double x, double lo, double hi)
{
    if (x < lo)
        return lo;
    if (x > hi)
        return hi;
    return x;
}

static double min2(double a, double b)
{
    return a < b ? a : b;
}

static double ms_to_us(double ms)
{
    return ms * 1000.0;
}

static bool elapsed(uint64_t now_us, uint64_t since_us, double ms)
{
    return (double)(now_us - since_us) >= ms_to_us(ms);
}

static void sat_inc(uint16_t *c)
{
    if (*c < UINT16_MAX)
        (*c)++;
}

void ebc_init(ebc_t *s, const ebc_cfg_t *cfg)
{
    ECBS_ASSERT(s != NULL && cfg != NULL);
    memset(s, 0, sizeof(*s));
    s->cfg = cfg;
    startup_grace_init(&s->grace);
    s->mode = ECBS_EBC_BRAKE_CMD_MODE_CRUISING;
    s->slip_ceiling_Nm =
        cfg->single_motor_baseline ? cfg->rear_regen_torque_max_Nm : cfg->regen_torque_max_Nm;
    s->rear_slip_ceiling_Nm = cfg->rear_regen_torque_max_Nm;
}

/*
 * One latch: a fault latches when its input goes bad (unless @excused: never
 * received yet, within the start-up grace, common/startup_grace.h) and clears
 * only after the input has been healthy for fault_recover_ms with the lever
 * released, so regen never comes back in the middle of a stop.
 */
static void latch_update(ebc_t *s, ecbs_ebc_heartbeat_fault_code_t kind, bool ok, bool released, bool excused,
                         uint64_t now_us)
{
    ebc_latch_t *l = &s->latch[kind];

    if (ok) {
        if (!l->healthy)
            l->healthy_since_us = now_us;
        l->healthy = true;
        l->seen_ok = true;
    } else {
        l->healthy = false;
        if (!l->latched && !excused) {
            l->latched = true;
            sat_inc(&s->fault_counts[kind]);
            sat_inc(&s->fault_total);
        }
    }
    if (l->latched && l->healthy && released &&
        elapsed(now_us, l->healthy_since_us, s->cfg->fault_recover_ms))
        l->latched = false;
}

/* The reaction applies while the input is bad now or its fault is still latched. */
static bool active(const ebc_t *s, ecbs_ebc_heartbeat_fault_code_t kind)
{
    return s->latch[kind].latched || !s->latch[kind].healthy;
}

static bool finite_in(double x, double lo, double hi)
{
    return isfinite(x) && x >= lo && x <= hi;
}

static bool lever_channel_valid(double pct)
{
    return finite_in(pct, 0.0, 100.0 + LEVER_RANGE_SLACK_pct);
}

/* Lever travel -> demanded deceleration: dead band, then x^exp up to decel_max.
 * With the default exponent 1 that is x itself, which is what libm's pow(x, 1)
 * returns (test_exact_math checks it bit for bit), so the linear lever needs
 * no libm; another exponent loads it (lazy_pow.h, checked by ebc_cfg_check). */
static double lever_to_decel(const ebc_cfg_t *c, double lever_pct)
{
    if (lever_pct <= c->lever_deadband_pct)
        return 0.0;
    double x = clamp((lever_pct - c->lever_deadband_pct) / (100.0 - c->lever_deadband_pct), 0.0, 1.0);
    return c->decel_max_mps2 * (c->lever_curve_exp == 1.0 ? x : lazy_pow(x, c->lever_curve_exp));
}

/* Table II level from the demanded deceleration, each boundary with its own hysteresis band. */
static int brake_level(const ebc_cfg_t *c, int prev, double d, bool emergency_hold)
{
    if (d >= c->emergency_on_mps2 || emergency_hold)
        return LVL_EMERGENCY;
    if (prev == LVL_EMERGENCY && d > c->emergency_off_mps2)
        return LVL_EMERGENCY;
    if (d >= c->medium_on_mps2)
        return LVL_MEDIUM;
    if (prev >= LVL_MEDIUM && d > c->medium_off_mps2)
        return LVL_MEDIUM;
    if (d >= c->brake_on_mps2)
        return LVL_LIGHT;
    if (prev >= LVL_LIGHT && d > c->brake_off_mps2)
        return LVL_LIGHT;
    return LVL_NONE;
}

static double slew(double prev, double target, double up_per_s, double down_per_s, double dt_s)
{
    if (target > prev)
        return min2(target, prev + up_per_s * dt_s);
    double floor_v = prev - down_per_s * dt_s;
    return target > floor_v ? target : floor_v;
}

/* Linear low-speed fade: 1 at or above fade_start, 0 at or below fade_end. */
static double fade_factor(const ebc_cfg_t *c, double v_kmh)
{
    if (v_kmh >= c->fade_start_kmh)
        return 1.0;
    if (v_kmh <= c->fade_end_kmh)
        return 0.0;
    return (v_kmh - c->fade_end_kmh) / (c->fade_start_kmh - c->fade_end_kmh);
}

/*
 * The BMS charge acceptance as a wheel torque: P_bus = V * I (eq. 3), the
 * mechanical power that produces it P_bus / (eta_chain), and the force at the
 * wheel P / v, with v floored so the cap stays finite towards standstill
 * (where the low-speed fade takes regen away anyway).
 */
static double bms_torque_cap_Nm(const ebc_cfg_t *c, double i_chg_A, double v_bus_V, double eta_chain,
                                double v_mps)
{
    double p_bus_W = phys_power_W(v_bus_V, i_chg_A);
    double p_mech_W = p_bus_W / eta_chain;
    double v = v_mps > c->bms_v_floor_mps ? v_mps : c->bms_v_floor_mps;
    return phys_wheel_torque_Nm(p_mech_W / v, c->veh.wheel_radius_m);
}

/* Friction-limited regen force on a wheel carrying @load_fraction of the weight, as torque. */
static double traction_torque_cap_Nm(const ebc_cfg_t *c, double load_fraction)
{
    double f_N = c->traction_margin * c->mu_est * load_fraction * c->veh.mass_kg * PHYS_G_MPS2;
    return phys_wheel_torque_Nm(f_N, c->veh.wheel_radius_m);
}

static ecbs_ebc_brake_cmd_mode_t mode_of(int level, bool accelerating)
{
    switch (level) {
    case LVL_LIGHT:
        return ECBS_EBC_BRAKE_CMD_MODE_LIGHT_BRAKING;
    case LVL_MEDIUM:
        return ECBS_EBC_BRAKE_CMD_MODE_MEDIUM_BRAKING;
    case LVL_EMERGENCY:
        return ECBS_EBC_BRAKE_CMD_MODE_EMERGENCY_BRAKING;
    default:
        return accelerating ? ECBS_EBC_BRAKE_CMD_MODE_ACCELERATION : ECBS_EBC_BRAKE_CMD_MODE_CRUISING;
    }
}

static void rear_for_mode(const ebc_cfg_t *c, ecbs_ebc_brake_cmd_mode_t mode, ebc_out_t *out)
{
    switch (mode) {
    case ECBS_EBC_BRAKE_CMD_MODE_ACCELERATION:
    case ECBS_EBC_BRAKE_CMD_MODE_CRUISING:
        out->rear_mode = ECBS_EBC_REAR_MOTOR_LIMIT_REAR_MODE_TRACTION;
        out->rear_torque_limit_Nm = c->rear_torque_full_Nm;
        break;
    case ECBS_EBC_BRAKE_CMD_MODE_LIGHT_BRAKING:
        out->rear_mode = ECBS_EBC_REAR_MOTOR_LIMIT_REAR_MODE_REDUCED;
        out->rear_torque_limit_Nm = c->rear_reduced_fraction * c->rear_torque_full_Nm;
        break;
    default:
        out->rear_mode = ECBS_EBC_REAR_MOTOR_LIMIT_REAR_MODE_CUTOFF;
        out->rear_torque_limit_Nm = 0.0;
        break;
    }
}

const ecbs_ebc_heartbeat_fault_code_t ebc_fault_priority[] = {
    ECBS_EBC_HEARTBEAT_FAULT_CODE_LEVER_MISMATCH, ECBS_EBC_HEARTBEAT_FAULT_CODE_LEVER_TIMEOUT,
    ECBS_EBC_HEARTBEAT_FAULT_CODE_SENSOR_TIMEOUT, ECBS_EBC_HEARTBEAT_FAULT_CODE_GEN_TIMEOUT,
    ECBS_EBC_HEARTBEAT_FAULT_CODE_GEN_FAULT,      ECBS_EBC_HEARTBEAT_FAULT_CODE_BMS_TIMEOUT,
    ECBS_EBC_HEARTBEAT_FAULT_CODE_NONE,
};

static ecbs_ebc_heartbeat_fault_code_t top_fault(const ebc_t *s)
{
    for (const ecbs_ebc_heartbeat_fault_code_t *k = ebc_fault_priority;
         *k != ECBS_EBC_HEARTBEAT_FAULT_CODE_NONE; k++)
        if (s->latch[*k].latched)
            return *k;
    return ECBS_EBC_HEARTBEAT_FAULT_CODE_NONE;
}

/* What the loss-aware step needs from ebc_step(), and what it returns. */
typedef struct {
    bool braking, blocked;
    double f_total_N, wf_demand, wf_meas, v_ref_kmh, i_chg_A, v_bus_V, dt_s;
    double prev_front_cmd_Nm; /* the front command of the last step */
    double front_cap_Nm;      /* the front generator's caps, as the paper path computes them */
    double front_cmd_Nm, rear_cmd_Nm;
} loss_aware_t;

/*
 * The rear wheel's slip guard for loss_aware: the same threshold, release
 * and restore ramp as the front's, on the rear wheel against the vehicle
 * speed estimate. A cut is immediate.
 */
static double rear_slip_guard(ebc_t *s, const ebc_in_t *in, bool wheel_ok, double v_ref_kmh, double dt_s,
                              ebc_out_t *out)
{
    const ebc_cfg_t *c = s->cfg;
    double slip = 0.0;

    if (wheel_ok && v_ref_kmh >= c->slip_min_speed_kmh && s->v_est_kmh > 0.0)
        slip = (s->v_est_kmh - in->rear_speed_kmh) / s->v_est_kmh;
    out->rear_slip = slip;
    if (slip > c->slip_threshold) {
        s->rear_slip_active = true;
        s->rear_slip_ceiling_Nm = 0.0;
    } else {
        if (slip < c->slip_release)
            s->rear_slip_active = false;
        if (!s->rear_slip_active)
            s->rear_slip_ceiling_Nm =
                min2(c->rear_regen_torque_max_Nm, s->rear_slip_ceiling_Nm + c->slip_restore_Nm_per_s * dt_s);
    }
    return s->rear_slip_ceiling_Nm;
}

/*
 * loss_aware: the whole braking demand goes to ebc_alloc_loss_aware() with
 * each machine's caps (torque ceilings, slip guards, traction, the
 * generator's availability) and each pack's acceptance; no fixed low-speed
 * fade: the allocation stops a machine where its net power ends. Its
 * torques then pass the same rider-feel slew as the paper's command. The
 * rear motor's share never exceeds the ideal distribution's, with the
 * larger of the demanded and measured weight transfer (the conservative
 * side for the rear).
 */
static void loss_aware_step(ebc_t *s, const ebc_in_t *in, bool wheel_ok, loss_aware_t *la, ebc_out_t *out)
{
    const ebc_cfg_t *c = s->cfg;
    const vehicle_params_t *veh = &c->veh;
    double r = veh->wheel_radius_m;
    double rear_cap_Nm = rear_slip_guard(s, in, wheel_ok, la->v_ref_kmh, la->dt_s, out);
    double wf_hi = la->wf_demand > la->wf_meas ? la->wf_demand : la->wf_meas;

    rear_cap_Nm = min2(rear_cap_Nm, traction_torque_cap_Nm(c, 1.0 - la->wf_meas));
    ebc_alloc_in_t ai = {
        .demand_Nm = la->braking ? phys_wheel_torque_Nm(la->f_total_N, r) : 0.0,
        .omega_front_rad_s = wheel_ok ? phys_kmh_to_mps(in->front_speed_kmh) / r : 0.0,
        .omega_rear_rad_s = wheel_ok ? phys_kmh_to_mps(in->rear_speed_kmh) / r : 0.0,
        .front_cap_Nm = la->front_cap_Nm,
        .rear_cap_Nm = rear_cap_Nm,
        .front_pack_W_max = phys_power_W(la->v_bus_V, la->i_chg_A) / veh->eta_c,
        .rear_pack_W_max = phys_power_W(la->v_bus_V, c->rear_regen_current_max_A) / veh->eta_c,
        .front_load_fraction = clamp(wf_hi, 0.0, 1.0),
        .front = vehicle_gen_machine(veh),
        .rear = vehicle_rear_machine(veh),
    };
    ebc_alloc_out_t ao;

    ebc_alloc_loss_aware(&ai, &ao);
    out->alloc_pack_W = ao.front_W + ao.rear_W;
    double f = slew(la->prev_front_cmd_Nm, ao.front_Nm, c->regen_slew_up_Nm_per_s,
                    c->regen_slew_down_Nm_per_s, la->dt_s);
    double rr =
        slew(s->rear_cmd_Nm, ao.rear_Nm, c->regen_slew_up_Nm_per_s, c->regen_slew_down_Nm_per_s, la->dt_s);
    /* caps act at once, past the slew; the balance holds on the slewed commands too */
    f = min2(f, ai.front_cap_Nm);
    rr = min2(rr, ai.rear_cap_Nm);
    rr = min2(rr, f * (wf_hi > 0.0 ? (1.0 - wf_hi) / wf_hi : 0.0));
    if (la->blocked || f < 0.0)
        f = 0.0;
    if (la->blocked || rr < 0.0)
        rr = 0.0;
    s->rear_cmd_Nm = rr;
    la->front_cmd_Nm = f;
    la->rear_cmd_Nm = rr;
}

void ebc_step(ebc_t *s, const ebc_in_t *in, uint64_t now_us, ebc_out_t *out)
{
    ECBS_ASSERT(s != NULL && s->cfg != NULL && in != NULL && out != NULL);
    const ebc_cfg_t *c = s->cfg;
    const vehicle_params_t *veh = &c->veh;

    memset(out, 0, sizeof(*out));
    if (!s->started) {
        s->started = true;
        s->prev_us = now_us;
    }
    ECBS_ASSERT(now_us >= s->prev_us);
    if (now_us < s->prev_us) /* with NDEBUG: never run time backwards */
        now_us = s->prev_us;
    double dt_s = (double)(now_us - s->prev_us) * 1e-6;
    (void)startup_grace_step(&s->grace, now_us, c->startup_grace_ms);

    /* ---- input plausibility ---- */
    bool rider_ok = in->rider_rx == RX_OK && finite_in(in->throttle_pct, 0.0, 100.0 + LEVER_RANGE_SLACK_pct);
    bool lever_valid = rider_ok && lever_channel_valid(in->lever1_pct) && lever_channel_valid(in->lever2_pct);
    bool lever_agree = false;
    double lever_raw_pct = 0.0, lever_max_pct = 0.0;
    if (lever_valid) {
        lever_raw_pct = clamp(0.5 * (in->lever1_pct + in->lever2_pct), 0.0, 100.0);
        lever_max_pct = clamp(ecbs_fmax(in->lever1_pct, in->lever2_pct), 0.0, 100.0);
        if (fabs(in->lever1_pct - in->lever2_pct) > c->lever_tolerance_pct) {
            if (!s->disagreeing)
                s->disagree_since_us = now_us;
            s->disagreeing = true;
        } else {
            s->disagreeing = false;
        }
        lever_agree = !s->disagreeing || !elapsed(now_us, s->disagree_since_us, c->lever_disagree_ms);
    } else {
        s->disagreeing = false;
    }

    bool wheel_ok = in->wheel_rx == RX_OK && finite_in(in->front_speed_kmh, 0.0, 400.0) &&
                    finite_in(in->rear_speed_kmh, 0.0, 400.0) && finite_in(in->accel_mps2, -50.0, 50.0);
    bool gen_ok = in->gen_rx == RX_OK && finite_in(in->gen_torque_actual_Nm, 0.0, 1000.0) &&
                  finite_in(in->gen_torque_available_Nm, 0.0, 1000.0);
    bool gen_healthy =
        !gen_ok || in->gen_state != ECBS_GEN_STATUS_STATE_FAULT; /* unknown state is the LOST fault */
    bool bms_ok = in->bms_rx == RX_OK && finite_in(in->bms_charge_current_limit_A, 0.0, 10000.0);

    /* ---- lever filter and rate ---- */
    if (lever_valid) {
        /*
         * The filter is for sensor noise; a real lever movement larger than the
         * bypass passes at once, so filtering never delays the rider's command.
         */
        if (!s->latch[ECBS_EBC_HEARTBEAT_FAULT_CODE_LEVER_TIMEOUT].seen_ok || c->lever_filter_ms <= 0.0 ||
            fabs(lever_raw_pct - s->lever_filt_pct) > c->lever_filter_bypass_pct) {
            s->lever_filt_pct = lever_raw_pct;
        } else {
            double alpha = dt_s / (c->lever_filter_ms * 1e-3 + dt_s);
            s->lever_filt_pct += alpha * (lever_raw_pct - s->lever_filt_pct);
        }
    }
    double lever_rate = 0.0;
    if (lever_valid && s->latch[ECBS_EBC_HEARTBEAT_FAULT_CODE_LEVER_TIMEOUT].seen_ok && dt_s > 0.0)
        lever_rate = (lever_raw_pct - s->lever_prev_pct) / dt_s;

    /* "Released" gates every fault recovery: from this frame's channels, both below the dead band. */
    bool released =
        lever_valid && in->lever1_pct <= c->lever_deadband_pct && in->lever2_pct <= c->lever_deadband_pct;

    /* ---- fault latches ---- */
    /* The grace covers only inputs not received yet: a frame with a bad value is a fault at once. */
    latch_update(s, ECBS_EBC_HEARTBEAT_FAULT_CODE_LEVER_TIMEOUT, rider_ok, released,
                 startup_grace_excused(&s->grace, EBC_IN_RIDER, in->rider_rx), now_us);
    latch_update(s, ECBS_EBC_HEARTBEAT_FAULT_CODE_LEVER_MISMATCH, !rider_ok || (lever_valid && lever_agree),
                 released, false, now_us);
    latch_update(s, ECBS_EBC_HEARTBEAT_FAULT_CODE_SENSOR_TIMEOUT, wheel_ok, released,
                 startup_grace_excused(&s->grace, EBC_IN_WHEEL, in->wheel_rx), now_us);
    latch_update(s, ECBS_EBC_HEARTBEAT_FAULT_CODE_GEN_TIMEOUT, gen_ok, released,
                 startup_grace_excused(&s->grace, EBC_IN_GEN, in->gen_rx), now_us);
    latch_update(s, ECBS_EBC_HEARTBEAT_FAULT_CODE_GEN_FAULT, gen_healthy, released, false, now_us);
    latch_update(s, ECBS_EBC_HEARTBEAT_FAULT_CODE_BMS_TIMEOUT, bms_ok, released,
                 startup_grace_excused(&s->grace, EBC_IN_BMS, in->bms_rx), now_us);
    bool lever_fault = active(s, ECBS_EBC_HEARTBEAT_FAULT_CODE_LEVER_TIMEOUT) ||
                       active(s, ECBS_EBC_HEARTBEAT_FAULT_CODE_LEVER_MISMATCH);

    /* ---- demand and mode ---- */
    double decel = 0.0;
    ecbs_ebc_brake_cmd_mode_t mode;
    if (lever_fault) {
        /*
         * The rider's hydraulic path is untouched; if the channels still read,
         * report the larger one's demand so the hydraulic request carries it.
         */
        decel = lever_valid ? lever_to_decel(c, lever_max_pct) : 0.0;
        s->brake_level = LVL_NONE;
        s->accelerating = false;
        s->emergency_hold = false;
        mode = ECBS_EBC_BRAKE_CMD_MODE_FAULT;
    } else {
        decel = lever_to_decel(c, s->lever_filt_pct);
        if (lever_rate >= c->emergency_rate_pct_per_s && decel > c->brake_off_mps2) {
            s->emergency_hold = true;
            s->emergency_hold_until_us = now_us + (uint64_t)ms_to_us(c->emergency_hold_ms);
        }
        if (s->emergency_hold && (now_us >= s->emergency_hold_until_us || decel <= c->brake_off_mps2))
            s->emergency_hold = false;
        s->brake_level = brake_level(c, s->brake_level, decel, s->emergency_hold);
        /* Brake overrides throttle: the throttle only matters with no brake level. */
        if (s->brake_level != LVL_NONE)
            s->accelerating = false;
        else if (in->throttle_pct >= c->throttle_on_pct)
            s->accelerating = true;
        else if (in->throttle_pct <= c->throttle_off_pct)
            s->accelerating = false;
        mode = mode_of(s->brake_level, s->accelerating);
    }
    bool braking = mode == ECBS_EBC_BRAKE_CMD_MODE_LIGHT_BRAKING ||
                   mode == ECBS_EBC_BRAKE_CMD_MODE_MEDIUM_BRAKING ||
                   mode == ECBS_EBC_BRAKE_CMD_MODE_EMERGENCY_BRAKING;
    double f_total_N =
        (braking || mode == ECBS_EBC_BRAKE_CMD_MODE_FAULT) ? phys_brake_force_N(veh->mass_kg, decel) : 0.0;

    /* ---- wheel speeds, slip ---- */
    bool baseline = c->single_motor_baseline;
    double v_ref_kmh = wheel_ok ? ecbs_fmax(in->front_speed_kmh, in->rear_speed_kmh) : 0.0;
    double v_wheel_kmh = wheel_ok ? (baseline ? in->rear_speed_kmh : in->front_speed_kmh) : 0.0;
    /*
     * Vehicle speed for the slip: the faster wheel, or - when both wheels
     * slow down faster than the vehicle can (both slipping on ice) - the last
     * estimate lowered by the measured deceleration plus a margin. Only
     * decelerations are carried and the margin covers accelerometer bias, so
     * the estimate never runs ahead of wheels that slow down normally; the
     * ratio bound keeps it near them in any case.
     */
    if (wheel_ok) {
        double decel_mps2 = ecbs_fmax(-in->accel_mps2, 0.0) + c->slip_ref_margin_mps2;
        double carried_kmh = s->v_est_kmh - phys_mps_to_kmh(decel_mps2 * dt_s);
        s->v_est_kmh = clamp(ecbs_fmax(carried_kmh, v_ref_kmh), v_ref_kmh, V_EST_MAX_RATIO * v_ref_kmh + 1.0);
    } else {
        s->v_est_kmh = 0.0;
    }
    double slip = 0.0;
    if (wheel_ok && v_ref_kmh >= c->slip_min_speed_kmh)
        slip = (s->v_est_kmh - v_wheel_kmh) / s->v_est_kmh;
    double regen_max_Nm = baseline ? c->rear_regen_torque_max_Nm : c->regen_torque_max_Nm;
    if (slip > c->slip_threshold) {
        if (!s->slip_active) {
            sat_inc(&s->slip_events);
            /* The road gave way at this torque: come back only to a fraction of it for a while. */
            s->slip_learned_Nm = c->slip_learn_fraction * s->regen_cmd_Nm;
        }
        s->slip_learn_until_us = now_us + (uint64_t)ms_to_us(c->slip_learn_hold_ms);
        s->slip_active = true;
        s->slip_ceiling_Nm = 0.0;
    } else {
        if (slip < c->slip_release)
            s->slip_active = false;
        double top_Nm =
            now_us < s->slip_learn_until_us ? min2(s->slip_learned_Nm, regen_max_Nm) : regen_max_Nm;
        if (!s->slip_active)
            s->slip_ceiling_Nm = min2(top_Nm, s->slip_ceiling_Nm + c->slip_restore_Nm_per_s * dt_s);
    }

    /* ---- allocation (eq. 11 share, eq. 7 split) ---- */
    double wf_demand =
        clamp(phys_front_load_fraction(veh->static_front_fraction, veh->cg_height_m, veh->wheelbase_m, decel),
              0.0, 1.0);
    double a_meas = wheel_ok && in->accel_mps2 < 0.0 ? -in->accel_mps2 : 0.0;
    double wf_meas = clamp(
        phys_front_load_fraction(veh->static_front_fraction, veh->cg_height_m, veh->wheelbase_m, a_meas), 0.0,
        1.0);
    double share_target = baseline ? 1.0 - veh->fw : clamp(c->alloc_margin_k * wf_demand, 0.0, 1.0);

    double fade = fade_factor(c, v_ref_kmh);
    double prev_front_cmd_Nm = s->regen_cmd_Nm;
    double demand_Nm =
        braking ? phys_wheel_torque_Nm(share_target * f_total_N * fade, veh->wheel_radius_m) : 0.0;
    double cmd_Nm =
        slew(s->regen_cmd_Nm, demand_Nm, c->regen_slew_up_Nm_per_s, c->regen_slew_down_Nm_per_s, dt_s);

    /* Caps act at once, past the slew: they protect, the slew only shapes the rider's feel. */
    bool bus_v_ok = in->gen_bus_rx == RX_OK && finite_in(in->gen_bus_voltage_V, 1.0, 1000.0);
    double v_bus_V = bus_v_ok ? in->gen_bus_voltage_V : veh->v_bus_V;
    double i_chg_A =
        in->bms_charge_pack == ECBS_BMS_LIMITS_CHARGE_PACK_NONE ? 0.0 : in->bms_charge_current_limit_A;
    double eta_chain = (baseline ? veh->baseline_eta : veh->eta_g) * veh->eta_c;
    cmd_Nm = min2(cmd_Nm, regen_max_Nm);
    cmd_Nm = min2(cmd_Nm, s->slip_ceiling_Nm);
    cmd_Nm = min2(cmd_Nm, bms_torque_cap_Nm(c, i_chg_A, v_bus_V, eta_chain, phys_kmh_to_mps(v_ref_kmh)));
    cmd_Nm = min2(cmd_Nm, traction_torque_cap_Nm(c, baseline ? 1.0 - wf_meas : wf_meas));
    if (!baseline)
        cmd_Nm = min2(cmd_Nm, gen_ok ? in->gen_torque_available_Nm : 0.0);
    bool regen_blocked = !braking || lever_fault || active(s, ECBS_EBC_HEARTBEAT_FAULT_CODE_SENSOR_TIMEOUT) ||
                         active(s, ECBS_EBC_HEARTBEAT_FAULT_CODE_BMS_TIMEOUT) ||
                         (!baseline && (active(s, ECBS_EBC_HEARTBEAT_FAULT_CODE_GEN_TIMEOUT) ||
                                        active(s, ECBS_EBC_HEARTBEAT_FAULT_CODE_GEN_FAULT)));
    if (regen_blocked)
        cmd_Nm = 0.0; /* a fault reaction, or the rider let go: immediate */
    if (cmd_Nm < 0.0)
        cmd_Nm = 0.0;
    s->regen_cmd_Nm = cmd_Nm;

    /* loss_aware: the rear motor regenerates too; the split replaces the front command computed above. */
    double rear_cmd_Nm = 0.0;
    if (!baseline && c->allocation == EBC_ALLOC_LOSS_AWARE) {
        loss_aware_t la = { .braking = braking,
                            .blocked = regen_blocked,
                            .f_total_N = f_total_N,
                            .prev_front_cmd_Nm = prev_front_cmd_Nm,
                            .wf_demand = wf_demand,
                            .wf_meas = wf_meas,
                            .v_ref_kmh = v_ref_kmh,
                            .i_chg_A = i_chg_A,
                            .v_bus_V = v_bus_V,
                            .dt_s = dt_s };
        double front_cap_Nm = min2(regen_max_Nm, s->slip_ceiling_Nm);
        front_cap_Nm = min2(front_cap_Nm, traction_torque_cap_Nm(c, wf_meas));
        front_cap_Nm = min2(front_cap_Nm, gen_ok ? in->gen_torque_available_Nm : 0.0);
        la.front_cap_Nm = front_cap_Nm;
        loss_aware_step(s, in, wheel_ok, &la, out);
        cmd_Nm = la.front_cmd_Nm;
        rear_cmd_Nm = la.rear_cmd_Nm;
        s->regen_cmd_Nm = cmd_Nm;
    }

    /* What regen really delivers: the generator's report, or (the rear: no feedback) the command. */
    double f_regen_actual_N = 0.0;
    if (baseline)
        f_regen_actual_N = phys_wheel_force_N(cmd_Nm, veh->wheel_radius_m);
    else if (gen_ok && !active(s, ECBS_EBC_HEARTBEAT_FAULT_CODE_GEN_TIMEOUT))
        f_regen_actual_N = phys_wheel_force_N(in->gen_torque_actual_Nm, veh->wheel_radius_m);
    f_regen_actual_N += phys_wheel_force_N(rear_cmd_Nm, veh->wheel_radius_m);

    /* ---- outputs ---- */
    out->mode = mode;
    out->force_total_N = f_total_N;
    out->force_hydraulic_req_N = phys_hydraulic_force_N(f_total_N, f_regen_actual_N);
    out->regen_share =
        f_total_N > 0.0
            ? clamp(phys_wheel_force_N(cmd_Nm + rear_cmd_Nm, veh->wheel_radius_m) / f_total_N, 0.0, 1.0)
            : 0.0;
    rear_for_mode(c, mode, out);
    if (baseline) {
        out->regen_torque_req_Nm = 0.0;
        out->rear_regen_torque_req_Nm = cmd_Nm;
        if (braking && !regen_blocked) {
            out->rear_mode = ECBS_EBC_REAR_MOTOR_LIMIT_REAR_MODE_REGEN;
            out->rear_torque_limit_Nm = 0.0;
        }
    } else {
        out->regen_torque_req_Nm = cmd_Nm;
        out->rear_regen_torque_req_Nm = rear_cmd_Nm;
        if (rear_cmd_Nm > 0.0) {
            out->rear_mode = ECBS_EBC_REAR_MOTOR_LIMIT_REAR_MODE_REGEN;
            out->rear_torque_limit_Nm = 0.0;
        }
    }

    /*
     * Event-triggered command: a mode change or a lever step since the last
     * event, at most one per the DBC's GenMsgDelayTime of EBC_BrakeCmd (the
     * transmit schedule keeps the same gap from its cyclic sends).
     */
    bool lever_step = lever_valid && fabs(lever_raw_pct - s->event_lever_pct) >= c->event_delta_pct;
    bool gap_ok = !s->event_sent_once || elapsed(now_us, s->event_last_us, ECBS_EBC_BRAKE_CMD_DELAY_TIME_MS);
    if ((mode != s->mode || lever_step) && gap_ok &&
        s->latch[ECBS_EBC_HEARTBEAT_FAULT_CODE_LEVER_TIMEOUT].seen_ok) {
        out->brake_cmd_event = true;
        s->event_sent_once = true;
        s->event_last_us = now_us;
        if (lever_valid)
            s->event_lever_pct = lever_raw_pct;
    }

    bool any_unseen = false;
    for (const ecbs_ebc_heartbeat_fault_code_t *k = ebc_fault_priority;
         *k != ECBS_EBC_HEARTBEAT_FAULT_CODE_NONE; k++)
        if (!s->latch[*k].seen_ok && *k != ECBS_EBC_HEARTBEAT_FAULT_CODE_GEN_FAULT)
            any_unseen = true;
    out->fault_code = top_fault(s);
    out->fault_count = s->fault_total;
    if (lever_fault && (s->latch[ECBS_EBC_HEARTBEAT_FAULT_CODE_LEVER_TIMEOUT].latched ||
                        s->latch[ECBS_EBC_HEARTBEAT_FAULT_CODE_LEVER_MISMATCH].latched))
        out->hb_state = ECBS_EBC_HEARTBEAT_STATE_FAULT;
    else if (out->fault_code != ECBS_EBC_HEARTBEAT_FAULT_CODE_NONE)
        out->hb_state = ECBS_EBC_HEARTBEAT_STATE_DEGRADED;
    else if (any_unseen || lever_fault)
        out->hb_state = ECBS_EBC_HEARTBEAT_STATE_INIT;
    else
        out->hb_state = ECBS_EBC_HEARTBEAT_STATE_RUNNING;

    out->decel_demand_mps2 = decel;
    out->share_target = share_target;
    out->slip = slip;

    s->mode = mode;
    if (lever_valid)
        s->lever_prev_pct = lever_raw_pct;
    s->prev_us = now_us;
}
