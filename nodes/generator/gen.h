/*
 * gen.h - front-generator node logic: torque request -> phase-current
 * setpoint, capability and limits, power reporting, safe ramp-down.
 *
 * The front BLDC machine sits in the front wheel hub, so its shaft torque is
 * the front wheel's electrical braking torque and its rotor speed is the wheel
 * speed divided by the rolling radius. The EBC asks for a torque; this node
 * turns it into a phase-current setpoint I = T / Kt (eq. 5), capped by
 *   - the phase-current limit,
 *   - a mechanical power limit P = T * omega (constant power above base speed),
 *   - the BMS's charge acceptance, a bus current: bus power V * I_chg
 *     (eq. 3/6) = eta_g * eta_c * T * omega, solved for T,
 *   - the low-speed capability (no regen below the rotor speed whose back-EMF
 *     Ke * omega, Ke = Kt in SI, is too low for the converter, a linear fade
 *     above it),
 *   - bus over-voltage derating and temperature derating (linear, then cut),
 * and slew-limited upward and downward, except that every cap applies at
 * once (a fault or a limit never waits for the slew).
 *
 * The step function is pure: no sockets, clocks, files, malloc or logs.
 * docs/GENERATOR.md has the behaviour, the parameters and the reaction table.
 */
#ifndef ECBS_GEN_H
#define ECBS_GEN_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "ecbs_msgs.h"
#include "params.h"
#include "rx_status.h"
#include "startup_grace.h"
#include "vehicle.h"

/*
 * The operating modes (EBC_BrakeCmd.Mode, the paper's Table II) and this
 * node's states (GEN_Status.State) are the DBC's VAL_ tables, used as they
 * are: ECBS_EBC_BRAKE_CMD_MODE_* and ECBS_GEN_STATUS_STATE_* (ecbs_msgs.h).
 * States: IDLE in acceleration or, within the start-up grace, while the
 * sensed values have never arrived (stage off, no torque); STANDBY when cruising
 * or after a command loss (armed, zero torque); REGENERATING while braking or
 * ramping a setpoint down; FAULT with the stage off (sensing lost,
 * over-temperature cut, over-current).
 */

/* GEN_Status.Faults bits. Bit n of the word is counted in gen_t.fault_events[n]. */
enum {
    GEN_FAULT_CMD_LOST = 1u << 0,    /* EBC_BrakeCmd timed out or failed E2E: ramp down, standby */
    GEN_FAULT_CMD_INVALID = 1u << 1, /* EBC_BrakeCmd arrived but is implausible (mode, torque): as lost */
    GEN_FAULT_SENSE_LOST = 1u << 2,  /* PLANT_GenSense lost or implausible: setpoint zero, FAULT */
    GEN_FAULT_BMS_LOST = 1u << 3,    /* BMS_Limits lost: charge acceptance falls to bms_lost_charge_A */
    GEN_FAULT_OVERVOLT = 1u << 4,    /* bus voltage in or above the over-voltage band: current reduced */
    GEN_FAULT_OVERTEMP = 1u << 5,    /* temperature above temp_derate_C: torque derated */
    GEN_FAULT_TEMP_CUT = 1u << 6,    /* temperature reached temp_cut_C: FAULT until it cools by temp_hyst_C */
    GEN_FAULT_OVERCURRENT = 1u << 7, /* sensed phase current above phase_current_trip_A: FAULT */
};
#define GEN_FAULT_BITS 8

/* The protocol's range of EBC_BrakeCmd.RegenTorqueReq (the DBC's); a request above it is an invalid command.
 */
#define GEN_TORQUE_REQ_MAX_Nm ECBS_EBC_BRAKE_CMD_REGEN_TORQUE_REQ_MAX

/* Faults that switch the power stage off (state FAULT). */
#define GEN_FAULTS_FATAL (GEN_FAULT_SENSE_LOST | GEN_FAULT_TEMP_CUT | GEN_FAULT_OVERCURRENT)

/* Parameters: Table IV from [vehicle], the rest from [generator] (gen_param_defs). */
typedef struct {
    vehicle_params_t veh;        /* Kt, eta_g, eta_c are used here */
    double phase_current_max_A;  /* phase-current limit (setpoint cap) */
    double phase_current_trip_A; /* sensed phase current above this: over-current FAULT */
    double power_max_W;          /* mechanical (shaft) power limit, T * omega */
    double emf_min_V;            /* back-EMF below which the converter cannot regenerate */
    double emf_fade_V;           /* width of the linear fade-in above emf_min_V (0: a step) */
    double bus_voltage_max_V;    /* bus over-voltage limit (the BMS's ChargeVoltageMax may lower it) */
    double ov_band_V;            /* linear current reduction over this band below the limit */
    double temp_derate_C;        /* linear torque derating starts here ... */
    double temp_cut_C;           /* ... reaches zero here, and the stage is cut */
    double temp_hyst_C;          /* the cut is left only below temp_cut_C - temp_hyst_C */
    double slew_A_per_s;         /* setpoint slew limit, both directions (caps apply at once) */
    double cmd_loss_ramp_ms;     /* command lost/invalid: setpoint reaches zero within this */
    double fault_recover_ms;     /* FAULT is left after its causes have been clear this long */
    double bms_lost_charge_A;    /* charge acceptance assumed while BMS_Limits is lost */
    double startup_grace_ms;     /* an input never received yet is no fault before this */
} gen_cfg_t;

/* [generator] section rows over gen_cfg_t (gen_cfg.c). The [vehicle] rows are vehicle_param_defs over .veh.
 */
extern const param_def_t gen_param_defs[];
extern const size_t gen_param_count;

/* gen_cfg_default() - Table IV in .veh and the [generator] defaults. */
void gen_cfg_default(gen_cfg_t *cfg);

/*
 * gen_cfg_check() - the constraints between parameters that one row's range
 * cannot express (temp_derate_C < temp_cut_C, phase_current_trip_A >
 * phase_current_max_A, a hysteresis smaller than the derating span, ...).
 * Return: 0, or -EINVAL with one line naming the keys and values in @err
 * (@err may be NULL).
 */
int gen_cfg_check(const gen_cfg_t *cfg, char *err, size_t err_len);

/* Decoded inputs, physical units, one receive status per source. */
typedef struct {
    /* EBC_BrakeCmd */
    rx_status_t cmd_rx;
    int mode;                   /* ECBS_EBC_BRAKE_CMD_MODE_*; anything else (-1: out of range) is invalid */
    double regen_torque_req_Nm; /* requested braking torque at the front wheel, 0..200 */

    /* PLANT_GenSense (the power stage's sensed values) */
    rx_status_t sense_rx;
    double phase_current_A; /* 0..400 */
    double bus_voltage_V;   /* at the pack bus, after the charging path, 0..150 */
    double bus_current_A;   /* into the pack bus, + = charging, -300..300 */
    double rotor_speed_rpm; /* = front wheel speed (hub machine), 0..10000 */
    double temperature_C;   /* machine temperature, -40..200 */

    /* BMS_Limits */
    rx_status_t bms_rx;
    double charge_current_limit_A; /* bus current the charge pack accepts now, 0..300 */
    double charge_voltage_max_V;   /* bus voltage the charge pack tolerates, 0..150 (0: not given) */
} gen_in_t;

/* What the node sends. */
typedef struct {
    /* GEN_PowerStageCmd */
    double phase_current_setpoint_A;
    bool enable;

    /* GEN_Status */
    double bus_voltage_V;       /* sensed, 0 while sensing is lost */
    double bus_current_A;       /* sensed, 0 while sensing is lost */
    double power_W;             /* P = V * I (eq. 3/6) of the two above */
    double torque_actual_Nm;    /* Kt * sensed phase current (eq. 5) */
    double torque_available_Nm; /* what the EBC may ask for at the present speed; 0 when not following */
    double energy_Wh;           /* integral of the bus power since start */
    ecbs_gen_status_state_t state;
    uint8_t faults;      /* GEN_FAULT_*: the causes present now */
    uint8_t held_faults; /* GEN_FAULT_*: in FAULT, the fatal causes it was entered or held for (the recovery
                            hold after they cleared still reports them); 0 outside FAULT */
} gen_out_t;

/* The state. Fields are read by tests and by the heartbeat; only gen_step() writes them. */
typedef struct {
    gen_cfg_t cfg;
    ecbs_gen_status_state_t state;
    uint8_t faults;
    double setpoint_A; /* last phase-current setpoint sent */

    bool started; /* a step has run, last_us is valid */
    uint64_t last_us;
    startup_grace_t grace; /* from the first step: inputs never received yet are no fault */

    bool ramping; /* command lost/invalid/EBC FAULT: ramp from ramp_from_A at ramp_start_us */
    double ramp_from_A;
    uint64_t ramp_start_us;

    bool temp_cut;            /* latched over-temperature cut (hysteresis) */
    bool fatal_clear_pending; /* in FAULT with its causes gone since fatal_clear_us */
    uint64_t fatal_clear_us;
    uint8_t held_faults; /* the fatal causes last seen in this FAULT: reported until the hold ends */

    double energy_J;                       /* integrated bus power */
    uint32_t fault_events[GEN_FAULT_BITS]; /* rising edges of each fault bit */
    uint32_t fault_count;                  /* all rising edges */
} gen_t;

/* The receive statuses of the three sources, for the fault reports (a silent source vs a failing one). */
typedef struct {
    rx_status_t cmd, sense, bms;
} gen_sources_t;

/*
 * gen_status_faults() - the GEN_Status.Faults bits (the DBC's VAL_ masks
 * ECBS_GEN_STATUS_FAULTS_*) for the causes @faults (GEN_FAULT_*): derating and
 * cut both OVERTEMP, an implausible command E2E_ERROR, a lost source its
 * *_TIMEOUT bit while silent (or implausible) and E2E_ERROR while its frames
 * fail their checks (RX_ERROR in @src).
 */
uint8_t gen_status_faults(uint8_t faults, gen_sources_t src);

/* gen_heartbeat_fault_code() - GEN_Heartbeat.FaultCode for the causes @faults, most severe first. */
ecbs_gen_heartbeat_fault_code_t gen_heartbeat_fault_code(uint8_t faults, gen_sources_t src);

/*
 * gen_heartbeat_state() - GEN_Heartbeat.State: INIT until the command and the
 * sensed values have both arrived once (@seen_inputs), FAULT in state FAULT,
 * DEGRADED with any cause present, else RUNNING.
 */
ecbs_gen_heartbeat_state_t gen_heartbeat_state(bool seen_inputs, ecbs_gen_status_state_t state,
                                               uint8_t faults);

/* gen_init() - start in IDLE with zero setpoint and energy. @cfg is copied; it must pass gen_cfg_check(). */
void gen_init(gen_t *s, const gen_cfg_t *cfg);

/*
 * gen_step() - one control cycle at monotonic time @now_us (µs, never
 * decreasing). Reads @in, writes every field of @out.
 */
void gen_step(gen_t *s, const gen_in_t *in, uint64_t now_us, gen_out_t *out);

/*
 * gen_torque_capability_Nm() - the torque the machine can take at rotor speed
 * @rotor_speed_rpm given the phase-current, power and low-speed limits only
 * (no BMS, voltage or temperature derating), N*m. For docs and tests.
 */
double gen_torque_capability_Nm(const gen_cfg_t *cfg, double rotor_speed_rpm);

#endif /* ECBS_GEN_H */
