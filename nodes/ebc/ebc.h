/*
 * ebc.h - the electronic brake controller (EBC): brake lever to regenerative
 * torque, the operating modes of the paper's Table II, weight-transfer brake
 * force allocation (eq. 7, eq. 11), hydraulic blending, slip guard and the
 * safe reactions of docs/EBC.md.
 *
 * Pure logic: ebc_step() never touches sockets, clocks, files, heap or logs.
 * Inputs arrive decoded, in physical units, each source with the receive
 * status the E2E layer reported; outputs leave in physical units and the I/O
 * layer (ebc_io.c) packs them into EBC_BrakeCmd, EBC_RearMotorLimit and
 * EBC_Heartbeat.
 *
 * Time is the caller's monotonic now_us. ebc_step() may be called at any rate:
 * on the 10 ms cycle, once per lockstep tick, and additionally whenever a
 * PLANT_RiderInput frame arrives (so a lever change is answered at once, see
 * ebc_out_t.brake_cmd_event). Every time-dependent part (filter, slew, timers)
 * uses the elapsed time between calls.
 */
#ifndef ECBS_EBC_H
#define ECBS_EBC_H

#include <stdbool.h>
#include <stdint.h>

#include "ecbs_msgs.h"
#include "rx_status.h"
#include "startup_grace.h"
#include "vehicle.h"

/* [ebc] allocation: how braking is split between the machines and the hydraulic brake. */
typedef enum {
    EBC_ALLOC_PAPER = 0,      /* the paper's: front regen = k * Wf/W * F_total, the rear motor only cut */
    EBC_ALLOC_LOSS_AWARE = 1, /* both machines regenerate at their best operating points (ebc_alloc.h) */
} ebc_allocation_t;

/*
 * The EBC's enums are the DBC's VAL_ tables (ecbs_msgs.h), used as they are:
 *   operating mode, ecbs_ebc_brake_cmd_mode_t (EBC_BrakeCmd.Mode): ACCELERATION
 *     (throttle, no lever: rear traction, front idle), CRUISING (neither),
 *     LIGHT_BRAKING (rear reduced, low regen), MEDIUM_BRAKING (rear cutoff,
 *     moderate regen), EMERGENCY_BRAKING (rear cutoff, maximum regen +
 *     hydraulic), FAULT (lever fault: regen off, rear cut);
 *   rear motor mode, ecbs_ebc_rear_motor_limit_rear_mode_t: TRACTION (full
 *     traction torque), REDUCED (a fraction of it), CUTOFF (0), REGEN (the
 *     single-motor baseline brakes with the rear motor);
 *   heartbeat state, ecbs_ebc_heartbeat_state_t: INIT (an input not seen yet
 *     within the start-up grace), RUNNING, DEGRADED (a fault latched that
 *     limits regen), FAULT (lever fault: mode FAULT);
 *   fault code, ecbs_ebc_heartbeat_fault_code_t, the highest-priority latched
 *     fault: LEVER_MISMATCH (channels disagree too long, or one out of range),
 *     GEN_TIMEOUT / BMS_TIMEOUT / SENSOR_TIMEOUT (GEN_Status / BMS_Limits /
 *     PLANT_WheelSpeed timed out, failing E2E or out of range), LEVER_TIMEOUT
 *     (PLANT_RiderInput timed out or failing E2E), GEN_FAULT (GEN_Status.State
 *     FAULT). E2E_ERROR and INTERNAL are not used (an E2E error is a lost input
 *     here). Priority is the order of ebc_fault_priority[], not the number.
 */

/* Array size for arrays indexed by the fault code (the highest code the EBC uses, plus one). */
#define EBC_FAULT_KINDS (ECBS_EBC_HEARTBEAT_FAULT_CODE_GEN_FAULT + 1)

/* The latched faults in priority order (the lever first: it decides the mode),
 * ECBS_EBC_HEARTBEAT_FAULT_CODE_NONE-terminated. */
extern const ecbs_ebc_heartbeat_fault_code_t ebc_fault_priority[];

typedef struct {
    vehicle_params_t veh; /* [vehicle]: Table IV, shared with every node */

    /* [ebc] lever */
    double lever_deadband_pct;      /* lever travel that gives no demand */
    double lever_curve_exp;         /* characteristic exponent, 1 = linear */
    double decel_max_mps2;          /* demand at full lever */
    double lever_filter_ms;         /* first-order filter time constant, 0 = off */
    double lever_filter_bypass_pct; /* a change larger than this passes the filter at once */
    double lever_tolerance_pct;     /* allowed channel disagreement */
    double lever_disagree_ms;       /* disagreement longer than this is a lever fault */
    double throttle_on_pct;         /* ACCELERATION above */
    double throttle_off_pct;        /* back to CRUISING below */
    /* [ebc] modes, on the demanded deceleration */
    double brake_on_mps2;            /* LIGHT above */
    double brake_off_mps2;           /* not braking below */
    double medium_on_mps2;           /* MEDIUM above */
    double medium_off_mps2;          /* back to LIGHT below */
    double emergency_on_mps2;        /* EMERGENCY above */
    double emergency_off_mps2;       /* back to MEDIUM below */
    double emergency_rate_pct_per_s; /* lever rate that triggers EMERGENCY */
    double emergency_hold_ms;        /* how long a rate trigger holds EMERGENCY */
    /* [ebc] rear motor */
    double rear_torque_full_Nm;   /* TRACTION limit */
    double rear_reduced_fraction; /* REDUCED limit = fraction * full */
    /* [ebc] allocation */
    double alloc_margin_k;           /* regen share = k * Wf/W(a) */
    double regen_torque_max_Nm;      /* front generator request ceiling */
    double mu_est;                   /* tyre-road friction estimate */
    double traction_margin;          /* regen force <= margin * mu * wheel load */
    double fade_start_kmh;           /* regen fades out below this speed ... */
    double fade_end_kmh;             /* ... and is zero below this one */
    double bms_v_floor_mps;          /* speed floor of the BMS current -> force conversion */
    double regen_slew_up_Nm_per_s;   /* rider-feel slew of demand increases */
    double regen_slew_down_Nm_per_s; /* and of demand decreases (caps act at once) */
    /* [ebc] slip guard */
    double slip_threshold;        /* (v_ref - v_wheel) / v_ref above: cut regen */
    double slip_release;          /* below: restore regen gradually */
    double slip_min_speed_kmh;    /* no slip computed below this reference speed */
    double slip_ref_margin_mps2;  /* the slip reference falls at the measured decel + this */
    double slip_restore_Nm_per_s; /* ramp of the regen ceiling after a cut */
    double slip_learn_fraction;   /* the ramp stops at this fraction of the torque at the cut ... */
    double slip_learn_hold_ms;    /* ... for this long after the last slip, then goes on to the max */
    /* [ebc] faults */
    double fault_recover_ms; /* healthy this long (and lever released) to clear a fault */
    double startup_grace_ms; /* an input never received yet is no fault before this */
    /* [ebc] event-triggered command */
    double event_delta_pct; /* lever change that sends EBC_BrakeCmd at once */
    /* [ebc] single-motor baseline (Fig. 5) */
    bool single_motor_baseline;      /* regen through the rear motor, front generator off */
    double rear_regen_torque_max_Nm; /* rear regen request ceiling */
    /* [ebc] loss-aware allocation */
    int allocation;                  /* ebc_allocation_t */
    double rear_regen_current_max_A; /* the discharge pack's charge acceptance, bus side (not on the bus) */
} ebc_cfg_t;

typedef struct {
    /* PLANT_RiderInput */
    rx_status_t rider_rx;
    double lever1_pct, lever2_pct; /* redundant lever channels, 0..100 */
    double throttle_pct;           /* 0..100 */
    /* PLANT_WheelSpeed */
    rx_status_t wheel_rx;
    double front_speed_kmh, rear_speed_kmh; /* >= 0 */
    double accel_mps2;                      /* vehicle acceleration, negative when braking */
    /* GEN_Status */
    rx_status_t gen_rx;
    double gen_torque_actual_Nm;    /* what the generator delivers now */
    double gen_torque_available_Nm; /* what it could deliver now */
    int gen_state;                  /* GEN_Status.State */
    /* GEN_BusStatus (optional: without it the BMS cap uses the nominal v_bus_V) */
    rx_status_t gen_bus_rx;
    double gen_bus_voltage_V;
    /* BMS_Limits */
    rx_status_t bms_rx;
    double bms_charge_current_limit_A; /* charge acceptance, bus side */
    int bms_charge_pack;               /* BMS_Limits.ChargePack, 0 = none */
} ebc_in_t;

typedef struct {
    /* EBC_BrakeCmd */
    ecbs_ebc_brake_cmd_mode_t mode;
    double regen_torque_req_Nm;   /* front generator torque request */
    double force_total_N;         /* eq. 7 F_total = m * a_demand */
    double force_hydraulic_req_N; /* F_total - F_regen_actual */
    double regen_share;           /* commanded regen force / F_total (0 when not braking) */
    bool brake_cmd_event;         /* lever change: send EBC_BrakeCmd now, besides the cycle */
    /* EBC_RearMotorLimit */
    ecbs_ebc_rear_motor_limit_rear_mode_t rear_mode;
    double rear_torque_limit_Nm;
    double rear_regen_torque_req_Nm; /* the rear motor's regen torque: baseline and loss_aware, else 0 */
    /* EBC_Heartbeat (RxErrorCount comes from the I/O layer) */
    ecbs_ebc_heartbeat_state_t hb_state;
    ecbs_ebc_heartbeat_fault_code_t fault_code;
    uint16_t fault_count;
    /* diagnostics (not on the bus) */
    double decel_demand_mps2;
    double share_target; /* k * Wf/W(a_demand), or 1 - fw in the baseline */
    double slip;         /* of the regenerating wheel (the front one with loss_aware) */
    double rear_slip;    /* of the rear wheel (loss_aware) */
    double alloc_pack_W; /* loss_aware: the electrical power its split expects, before eta_c */
} ebc_out_t;

/* One fault's latch. */
typedef struct {
    bool latched;
    bool seen_ok; /* the input has been healthy at least once */
    bool healthy; /* healthy in the last step */
    uint64_t healthy_since_us;
} ebc_latch_t;

typedef struct {
    const ebc_cfg_t *cfg; /* not owned; must outlive the state */
    bool started;
    uint64_t prev_us;
    startup_grace_t grace; /* from the first step: inputs never received yet are no fault */
    /* lever */
    double lever_filt_pct;
    double lever_prev_pct; /* raw, for the rate */
    bool disagreeing;
    uint64_t disagree_since_us;
    /* mode */
    int brake_level; /* 0 none, 1 light, 2 medium, 3 emergency */
    bool accelerating;
    uint64_t emergency_hold_until_us;
    bool emergency_hold;
    ecbs_ebc_brake_cmd_mode_t mode;
    /* allocation */
    double regen_cmd_Nm;         /* last command (front, or rear in the baseline) */
    double rear_cmd_Nm;          /* loss_aware: last rear regen command */
    double rear_slip_ceiling_Nm; /* loss_aware: the rear wheel's slip guard ceiling */
    bool rear_slip_active;
    double slip_ceiling_Nm; /* slip guard ceiling */
    double v_est_kmh;       /* vehicle speed estimate for the slip */
    bool slip_active;
    double slip_learned_Nm;       /* restore ceiling after a cut: learn_fraction * torque at the cut */
    uint64_t slip_learn_until_us; /* ... until then (refreshed while slipping) */
    /* event */
    double event_lever_pct;
    uint64_t event_last_us;
    bool event_sent_once;
    /* faults */
    ebc_latch_t latch[EBC_FAULT_KINDS];
    uint16_t fault_counts[EBC_FAULT_KINDS]; /* per kind, saturating */
    uint16_t fault_total;                   /* all kinds, saturating */
    uint16_t slip_events;                   /* slip-guard cuts (not faults) */
} ebc_t;

/* ebc_init() - reset @s to start-up; @cfg must be valid (ebc_cfg_check()) and outlive @s. */
void ebc_init(ebc_t *s, const ebc_cfg_t *cfg);

/*
 * ebc_step() - one controller step at monotonic time @now_us (µs, never
 * decreasing). Reads @in, updates @s, fills every field of @out.
 */
void ebc_step(ebc_t *s, const ebc_in_t *in, uint64_t now_us, ebc_out_t *out);

/* Parameter table of the [ebc] section (ebc_cfg.c), offsets into ebc_cfg_t. */
extern const param_def_t ebc_param_defs[];
extern const size_t ebc_param_count;

/* ebc_cfg_default() - Table IV vehicle numbers and the [ebc] defaults. */
void ebc_cfg_default(ebc_cfg_t *cfg);

/*
 * ebc_cfg_check() - the constraints between parameters that a single row's
 * range cannot express (thresholds in order, hysteresis bands the right way
 * round). Return 0 or -EINVAL with one line in @err naming the keys.
 */
int ebc_cfg_check(const ebc_cfg_t *cfg, char *err, size_t err_len);

#endif /* ECBS_EBC_H */
