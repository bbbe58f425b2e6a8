/*
 * gen.c - front-generator node logic. See gen.h for the contract and
 * docs/GENERATOR.md for the reasoning behind each limit and default.
 */
#include "gen.h"

#include <math.h>

#include "ecbs_assert.h"
#include "physics.h"

#define PI_D 3.14159265358979323846

/*
 * The divisions by rotor speed (power limit, BMS cap) use at least this
 * speed, rad/s. Below the back-EMF cut-in the low-speed factor is 0 anyway,
 * so the floor only keeps the numbers finite at standstill and when
 * emf_min_V is configured as 0.
 */
#define OMEGA_FLOOR_rad_per_s 0.1

/*
 * Energy integration: a gap between steps longer than this (a paused
 * process, a lockstep stall) is integrated as this long, so a late step does
 * not add a spike of energy that was never measured.
 */
#define ENERGY_MAX_DT_us 100000u

static double rpm_to_rad_per_s(double rpm)
{
    return rpm * 2.0 * PI_D / 60.0;
}

/* Rotor speed at which a back-EMF of @emf_V is reached: E = Ke * omega with Ke = Kt (SI units). */
static double emf_speed_rad_per_s(const gen_cfg_t *cfg, double emf_V)
{
    return emf_V / cfg->veh.kt_Nm_per_A;
}

/* 1 at or below @x0, 0 at or above @x1, linear between (x1 > x0). */
static double fade_out(double x, double x0, double x1)
{
    if (x <= x0)
        return 1.0;
    if (x >= x1)
        return 0.0;
    return (x1 - x) / (x1 - x0);
}

static double min2(double a, double b)
{
    return a < b ? a : b;
}

/* 0 at or below the back-EMF cut-in, 1 from the end of the fade band up. */
static double low_speed_factor(const gen_cfg_t *cfg, double omega)
{
    double w0 = emf_speed_rad_per_s(cfg, cfg->emf_min_V);
    double w1 = emf_speed_rad_per_s(cfg, cfg->emf_min_V + cfg->emf_fade_V);

    if (omega <= w0)
        return 0.0;
    if (omega >= w1)
        return 1.0;
    return (omega - w0) / (w1 - w0);
}

static double omega_floored(const gen_cfg_t *cfg, double omega)
{
    double w = emf_speed_rad_per_s(cfg, cfg->emf_min_V);

    if (w < OMEGA_FLOOR_rad_per_s)
        w = OMEGA_FLOOR_rad_per_s;
    return omega > w ? omega : w;
}

/* Phase-current, power and low-speed limits at rotor speed @omega (rad/s), N*m. */
static double capability_Nm(const gen_cfg_t *cfg, double omega)
{
    double t_phase = phys_torque_Nm(cfg->veh.kt_Nm_per_A, cfg->phase_current_max_A);
    /* Constant power above base speed: P = T * omega, so T = P / omega. */
    double t_power = cfg->power_max_W / omega_floored(cfg, omega);

    return min2(t_phase, t_power) * low_speed_factor(cfg, omega);
}

double gen_torque_capability_Nm(const gen_cfg_t *cfg, double rotor_speed_rpm)
{
    ECBS_ASSERT(cfg != NULL);
    return capability_Nm(cfg, rpm_to_rad_per_s(rotor_speed_rpm));
}

void gen_init(gen_t *s, const gen_cfg_t *cfg)
{
    ECBS_ASSERT(s != NULL && cfg != NULL);
    ECBS_ASSERT(cfg->veh.kt_Nm_per_A > 0.0);
    *s = (gen_t){ 0 };
    s->cfg = *cfg;
    startup_grace_init(&s->grace);
    s->state = ECBS_GEN_STATUS_STATE_IDLE;
}

static bool mode_is_braking(int mode)
{
    return mode == ECBS_EBC_BRAKE_CMD_MODE_LIGHT_BRAKING || mode == ECBS_EBC_BRAKE_CMD_MODE_MEDIUM_BRAKING ||
           mode == ECBS_EBC_BRAKE_CMD_MODE_EMERGENCY_BRAKING;
}

/* A command that passed E2E can still be nonsense: an unknown mode, a torque outside the protocol's range. */
static bool cmd_plausible(const gen_in_t *in)
{
    if (in->mode < ECBS_EBC_BRAKE_CMD_MODE_ACCELERATION || in->mode > ECBS_EBC_BRAKE_CMD_MODE_FAULT)
        return false;
    return isfinite(in->regen_torque_req_Nm) && in->regen_torque_req_Nm >= 0.0 &&
           in->regen_torque_req_Nm <= GEN_TORQUE_REQ_MAX_Nm;
}

static bool sense_plausible(const gen_in_t *in)
{
    return isfinite(in->phase_current_A) && in->phase_current_A >= 0.0 && isfinite(in->bus_voltage_V) &&
           in->bus_voltage_V >= 0.0 && isfinite(in->bus_current_A) && isfinite(in->rotor_speed_rpm) &&
           in->rotor_speed_rpm >= 0.0 && isfinite(in->temperature_C) &&
           in->temperature_C >= ECBS_PLANT_GEN_SENSE_TEMPERATURE_MIN &&
           in->temperature_C <= ECBS_PLANT_GEN_SENSE_TEMPERATURE_MAX;
}

static bool bms_plausible(const gen_in_t *in)
{
    return isfinite(in->charge_current_limit_A) && in->charge_current_limit_A >= 0.0 &&
           isfinite(in->charge_voltage_max_V) && in->charge_voltage_max_V >= 0.0;
}

/* The inputs the start-up grace follows (common/startup_grace.h). */
enum { GEN_IN_CMD, GEN_IN_SENSE, GEN_IN_BMS };

/* Move @from toward @to by at most @step. */
static double slew(double from, double to, double step)
{
    if (to > from + step)
        return from + step;
    if (to < from - step)
        return from - step;
    return to;
}

/* The over-temperature latch: set at temp_cut_C, cleared below temp_cut_C - temp_hyst_C. */
static void update_temp_cut(gen_t *s, double temp_C)
{
    const gen_cfg_t *c = &s->cfg;

    if (temp_C >= c->temp_cut_C)
        s->temp_cut = true;
    else if (s->temp_cut && temp_C < c->temp_cut_C - c->temp_hyst_C)
        s->temp_cut = false;
}

/* Setpoint cap of the command-loss ramp: linear from ramp_from_A to 0 over cmd_loss_ramp_ms. */
static double ramp_cap_A(const gen_t *s, uint64_t now_us)
{
    double ramp_us = s->cfg.cmd_loss_ramp_ms * 1000.0;
    double elapsed_us = (double)(now_us - s->ramp_start_us);

    if (ramp_us <= 0.0 || elapsed_us >= ramp_us)
        return 0.0;
    return s->ramp_from_A * (1.0 - elapsed_us / ramp_us);
}

static void count_fault_edges(gen_t *s, uint8_t faults)
{
    uint8_t rising = (uint8_t)(faults & ~s->faults);

    for (int b = 0; b < GEN_FAULT_BITS; b++) {
        if (rising & (1u << b)) {
            s->fault_events[b]++;
            s->fault_count++;
        }
    }
    s->faults = faults;
}

void gen_step(gen_t *s, const gen_in_t *in, uint64_t now_us, gen_out_t *out)
{
    ECBS_ASSERT(s != NULL && in != NULL && out != NULL);
    const gen_cfg_t *c = &s->cfg;
    double kt = c->veh.kt_Nm_per_A;
    uint8_t faults = 0;

    /*
     * Time never runs backwards here: a clock that does (a caller's bug) is
     * held at the last step, so no timer (ramp, FAULT recovery) can wrap
     * round and finish early.
     */
    if (s->started && now_us < s->last_us)
        now_us = s->last_us;
    uint64_t dt_us = s->started ? now_us - s->last_us : 0;
    double dt_s = (double)dt_us / 1e6;

    /*
     * Sources. An invalid command is treated like a lost one: its mode and
     * torque mean nothing. A source never received yet, within the start-up
     * grace, gets the same reaction without the fault (only its absence is
     * excused: a frame with a bad value is a fault at once).
     */
    (void)startup_grace_step(&s->grace, now_us, c->startup_grace_ms);
    bool cmd_ok = false;
    bool cmd_excused = startup_grace_excused(&s->grace, GEN_IN_CMD, in->cmd_rx);
    if (in->cmd_rx != RX_OK) {
        if (!cmd_excused)
            faults |= GEN_FAULT_CMD_LOST;
    } else if (!cmd_plausible(in)) {
        faults |= GEN_FAULT_CMD_INVALID;
    } else {
        cmd_ok = true;
    }

    bool sense_ok = in->sense_rx == RX_OK && sense_plausible(in);
    bool sense_excused = startup_grace_excused(&s->grace, GEN_IN_SENSE, in->sense_rx);
    if (!sense_ok && !sense_excused)
        faults |= GEN_FAULT_SENSE_LOST;

    bool bms_ok = in->bms_rx == RX_OK && bms_plausible(in);
    bool bms_excused = startup_grace_excused(&s->grace, GEN_IN_BMS, in->bms_rx);
    if (!bms_ok && !bms_excused)
        faults |= GEN_FAULT_BMS_LOST;

    double omega = sense_ok ? rpm_to_rad_per_s(in->rotor_speed_rpm) : 0.0;
    double v_bus = sense_ok ? in->bus_voltage_V : 0.0;

    /* Temperature: derate linearly, cut (latched with hysteresis) at the top. */
    double temp_factor = 1.0;
    if (sense_ok) {
        update_temp_cut(s, in->temperature_C);
        temp_factor = fade_out(in->temperature_C, c->temp_derate_C, c->temp_cut_C);
        if (in->temperature_C > c->temp_derate_C)
            faults |= GEN_FAULT_OVERTEMP;
        if (in->phase_current_A > c->phase_current_trip_A)
            faults |= GEN_FAULT_OVERCURRENT;
    }
    if (s->temp_cut) {
        faults |= GEN_FAULT_TEMP_CUT;
        temp_factor = 0.0;
    }

    /* Bus over-voltage: the lower of our limit and the BMS's, current reduced over the band below it. */
    double v_max = c->bus_voltage_max_V;
    if (bms_ok && in->charge_voltage_max_V > 0.0 && in->charge_voltage_max_V < v_max)
        v_max = in->charge_voltage_max_V;
    double ov_factor = sense_ok ? fade_out(v_bus, v_max - c->ov_band_V, v_max) : 1.0;
    if (ov_factor < 1.0)
        faults |= GEN_FAULT_OVERVOLT;

    /*
     * BMS charge acceptance, a bus current: bus power V * I_chg (eq. 3/6) is
     * eta_g * eta_c times the shaft power T * omega, so T = V I / (eta omega).
     */
    double i_chg_A = bms_ok ? in->charge_current_limit_A : c->bms_lost_charge_A;
    double t_bms = phys_power_W(v_bus, i_chg_A) / (c->veh.eta_g * c->veh.eta_c * omega_floored(c, omega));

    double t_cap = min2(capability_Nm(c, omega), t_bms) * temp_factor * ov_factor;
    double i_cap = phys_current_for_torque_A(kt, t_cap);

    /* Setpoint: request -> I = T / Kt (eq. 5), slew-limited; every cap applies at once. */
    bool braking = cmd_ok && mode_is_braking(in->mode);
    double i_req = braking ? phys_current_for_torque_A(kt, in->regen_torque_req_Nm) : 0.0;
    double sp = slew(s->setpoint_A, i_req, c->slew_A_per_s * dt_s);

    /* Command lost, invalid, or the EBC in FAULT: stop following it and ramp to zero. */
    bool ramp = !cmd_ok || in->mode == ECBS_EBC_BRAKE_CMD_MODE_FAULT;
    if (ramp) {
        if (!s->ramping) {
            s->ramping = true;
            s->ramp_from_A = s->setpoint_A;
            s->ramp_start_us = now_us;
        }
        /* The ramp replaces the slew (it is its own rate) and never rises. */
        sp = min2(ramp_cap_A(s, now_us), s->setpoint_A);
    } else {
        s->ramping = false;
    }
    sp = min2(sp, i_cap);
    if (sp < 0.0)
        sp = 0.0;

    /* FAULT: entered at once, left after its causes have been clear for fault_recover_ms. */
    bool in_fault = false;
    if (faults & GEN_FAULTS_FATAL) {
        in_fault = true;
        s->fatal_clear_pending = false;
        s->held_faults = (uint8_t)(faults & GEN_FAULTS_FATAL);
    } else if (s->state == ECBS_GEN_STATUS_STATE_FAULT) {
        if (!s->fatal_clear_pending) {
            s->fatal_clear_pending = true;
            s->fatal_clear_us = now_us;
        }
        in_fault = (double)(now_us - s->fatal_clear_us) < c->fault_recover_ms * 1000.0;
    }

    ecbs_gen_status_state_t state;
    if (in_fault) {
        sp = 0.0;
        state = ECBS_GEN_STATUS_STATE_FAULT;
    } else if (!sense_ok) {
        sp = 0.0; /* only within the start-up grace (else SENSE_LOST is FAULT): the stage stays off */
        state = ECBS_GEN_STATUS_STATE_IDLE;
    } else if (sp > 0.0) {
        state = ECBS_GEN_STATUS_STATE_REGENERATING; /* also while a release or a ramp brings it down */
    } else if (ramp) {
        state = ECBS_GEN_STATUS_STATE_STANDBY;
    } else if (in->mode == ECBS_EBC_BRAKE_CMD_MODE_ACCELERATION) {
        state = ECBS_GEN_STATUS_STATE_IDLE;
    } else if (in->mode == ECBS_EBC_BRAKE_CMD_MODE_CRUISING) {
        state = ECBS_GEN_STATUS_STATE_STANDBY;
    } else {
        state = ECBS_GEN_STATUS_STATE_REGENERATING; /* braking, but nothing to give at this speed or limit */
    }
    if (state != ECBS_GEN_STATUS_STATE_FAULT) {
        s->fatal_clear_pending = false;
        s->held_faults = 0;
    }

    s->state = state;
    s->setpoint_A = sp;
    count_fault_edges(s, faults);

    out->phase_current_setpoint_A = sp;
    out->enable = state == ECBS_GEN_STATUS_STATE_STANDBY || state == ECBS_GEN_STATUS_STATE_REGENERATING;
    out->state = state;
    /* The hold names its cause: a FAULT is never reported without a fault bit. */
    out->faults = faults;
    out->held_faults = s->held_faults;
    out->torque_available_Nm = (in_fault || ramp) ? 0.0 : t_cap;

    if (sense_ok) {
        out->bus_voltage_V = in->bus_voltage_V;
        out->bus_current_A = in->bus_current_A;
        out->power_W = phys_power_W(in->bus_voltage_V, in->bus_current_A);
        out->torque_actual_Nm = phys_torque_Nm(kt, in->phase_current_A);
        uint64_t e_dt_us = dt_us < ENERGY_MAX_DT_us ? dt_us : ENERGY_MAX_DT_us;
        s->energy_J += out->power_W * (double)e_dt_us / 1e6;
    } else {
        out->bus_voltage_V = 0.0;
        out->bus_current_A = 0.0;
        out->power_W = 0.0;
        out->torque_actual_Nm = 0.0;
    }
    out->energy_Wh = phys_J_to_Wh(s->energy_J);

    s->started = true;
    s->last_us = now_us;
}

/* ---- fault reports ---------------------------------------------------- */

/* A lost source: @timeout while it is silent or implausible, @failing while its frames fail their checks. */
static int loss_report(rx_status_t st, int timeout, int failing)
{
    return st == RX_ERROR ? failing : timeout;
}

uint8_t gen_status_faults(uint8_t faults, gen_sources_t src)
{
    const int e2e = ECBS_GEN_STATUS_FAULTS_E2_E_ERROR;
    int bits = 0;

    if (faults & GEN_FAULT_OVERCURRENT)
        bits |= ECBS_GEN_STATUS_FAULTS_OVERCURRENT;
    if (faults & GEN_FAULT_OVERVOLT)
        bits |= ECBS_GEN_STATUS_FAULTS_OVERVOLTAGE;
    if (faults & (GEN_FAULT_OVERTEMP | GEN_FAULT_TEMP_CUT))
        bits |= ECBS_GEN_STATUS_FAULTS_OVERTEMP;
    if (faults & GEN_FAULT_CMD_LOST)
        bits |= loss_report(src.cmd, ECBS_GEN_STATUS_FAULTS_CMD_TIMEOUT, e2e);
    if (faults & GEN_FAULT_CMD_INVALID)
        bits |= e2e;
    if (faults & GEN_FAULT_SENSE_LOST)
        bits |= loss_report(src.sense, ECBS_GEN_STATUS_FAULTS_SENSE_TIMEOUT, e2e);
    if (faults & GEN_FAULT_BMS_LOST)
        bits |= loss_report(src.bms, ECBS_GEN_STATUS_FAULTS_BMS_TIMEOUT, e2e);
    return (uint8_t)bits;
}

ecbs_gen_heartbeat_fault_code_t gen_heartbeat_fault_code(uint8_t faults, gen_sources_t src)
{
    const int e2e = ECBS_GEN_HEARTBEAT_FAULT_CODE_E2_E_ERROR;

    if (faults & GEN_FAULT_OVERCURRENT)
        return ECBS_GEN_HEARTBEAT_FAULT_CODE_OVERCURRENT;
    if (faults & (GEN_FAULT_TEMP_CUT | GEN_FAULT_OVERTEMP))
        return ECBS_GEN_HEARTBEAT_FAULT_CODE_OVERTEMP;
    if (faults & GEN_FAULT_SENSE_LOST)
        return loss_report(src.sense, ECBS_GEN_HEARTBEAT_FAULT_CODE_SENSE_TIMEOUT, e2e);
    if (faults & GEN_FAULT_CMD_LOST)
        return loss_report(src.cmd, ECBS_GEN_HEARTBEAT_FAULT_CODE_CMD_TIMEOUT, e2e);
    if (faults & GEN_FAULT_CMD_INVALID)
        return e2e;
    if (faults & GEN_FAULT_BMS_LOST)
        return loss_report(src.bms, ECBS_GEN_HEARTBEAT_FAULT_CODE_BMS_TIMEOUT, e2e);
    if (faults & GEN_FAULT_OVERVOLT)
        return ECBS_GEN_HEARTBEAT_FAULT_CODE_OVERVOLTAGE;
    return ECBS_GEN_HEARTBEAT_FAULT_CODE_NONE;
}

ecbs_gen_heartbeat_state_t gen_heartbeat_state(bool seen_inputs, ecbs_gen_status_state_t state,
                                               uint8_t faults)
{
    if (!seen_inputs)
        return ECBS_GEN_HEARTBEAT_STATE_INIT;
    if (state == ECBS_GEN_STATUS_STATE_FAULT)
        return ECBS_GEN_HEARTBEAT_STATE_FAULT;
    return faults != 0 ? ECBS_GEN_HEARTBEAT_STATE_DEGRADED : ECBS_GEN_HEARTBEAT_STATE_RUNNING;
}
