/*
 * plant.h - the rest of the motorcycle, as one pure step function.
 *
 * The plant closes the loop of the suite: it plays the vehicle (longitudinal
 * dynamics, weight transfer per eq. 11, front and rear wheels on a Magic
 * Formula tyre), the hydraulic brake, the rear traction motor and its
 * controller, the front generator machine and its power stage, the charging
 * path, two battery packs behind the BMS's pack switches, and a solar
 * charger. It reads the nodes' command frames (decoded into plant_in_t) and
 * produces what the sensors would measure (plant_out_t); the rider's lever
 * and throttle come in separately (rider.h), so a test can drive either.
 *
 * Two profiles: PAPER makes the plant what the paper's closed form assumes
 * (no drag, no rolling resistance, a rigid tyre, constant eta_g and eta_c,
 * ideal 72 V packs, no lags, no solar); PHYSICAL adds the losses, the OCV
 * curve, internal resistance, tyre slip, actuator lags and the sun.
 *
 * No I/O, no clock: time advances by cfg->tick_s per plant_step().
 */
#ifndef ECBS_PLANT_H
#define ECBS_PLANT_H

#include <stdbool.h>
#include <stdint.h>

#include "ecbs_msgs.h"

#include "pack.h"
#include "rx_status.h"
#include "tyre.h"
#include "vehicle.h"

typedef enum {
    PLANT_PROFILE_PAPER = 0,
    PLANT_PROFILE_PHYSICAL = 1,
} plant_profile_t;

/*
 * Pack switch positions as the BMS commands them and rear-motor modes as the
 * EBC commands them: the DBC's VAL_ enums (BMS_PackSwitchCmd, the same table
 * for both packs; EBC_RearMotorLimit.RearMode), used as they are.
 */
typedef ecbs_bms_pack_switch_cmd_pack_a_switch_t plant_switch_t;
typedef ecbs_ebc_rear_motor_limit_rear_mode_t plant_rear_mode_t;

typedef struct {
    vehicle_params_t veh;
    plant_profile_t profile;
    surface_t surface;
    surface_t surface_after; /* the road from surface_change_s on */
    double surface_change_s; /* 0: the surface never changes */
    double tick_s;           /* one control tick, 0.010 */
    int substeps;            /* integration steps per tick */
    bool tyre_slip;          /* false: rigid tyre (wheel speed = v) until the friction limit */
    double crr;              /* rolling resistance coefficient */
    double cda_m2;           /* aerodynamic drag area Cd*A */
    double air_density_kg_m3;
    double grade_pct;          /* road grade, + uphill */
    double wheel_inertia_kgm2; /* each wheel, used while a wheel slides */

    double hyd_tau_s; /* hydraulic actuator time constant (0 = immediate) */
    double
        hyd_lever_full_N; /* mechanical path: total hydraulic force at 100 % lever when the EBC is silent */

    double gen_tau_s; /* phase-current loop time constant */
    /* (physical: the generator's and the rear motor's losses are veh's machine models) */
    double gen_heat_capacity_J_K, gen_cooling_W_K, ambient_C;

    double rear_torque_max_Nm; /* rear motor peak torque at full throttle */
    double rear_power_max_W;
    double rear_inverter_eta; /* drive electronics, pack -> machine (the machine's losses are veh's) */
    double rear_tau_s;

    pack_cfg_t pack;       /* both packs alike */
    double soc_a0, soc_b0; /* initial SOC, 0..1 */

    double solar_power_W;    /* MPPT output into the standby pack (0 = off) */
    double switch_timeout_s; /* contactors open when no valid switch command for this long */
} plant_cfg_t;

/* What the nodes command, decoded from their frames by plant_io, with receive status. */
typedef struct {
    rx_status_t brake_status; /* EBC_BrakeCmd */
    double hyd_force_req_N;
    bool brake_fault; /* EBC_BrakeCmd.Mode = FAULT: the lever is not trusted, the mechanical path brakes */
    rx_status_t rear_status; /* EBC_RearMotorLimit */
    plant_rear_mode_t rear_mode;
    double rear_torque_limit_Nm;
    double rear_regen_torque_req_Nm;
    rx_status_t gen_cmd_status; /* GEN_PowerStageCmd */
    double gen_phase_current_setpoint_A;
    bool gen_enable;
    rx_status_t switch_status; /* BMS_PackSwitchCmd */
    plant_switch_t switch_cmd[2];
} plant_in_t;

/* The rider's hands, from rider.h or a test. */
typedef struct {
    double lever1_pct, lever2_pct, throttle_pct;
} plant_rider_t;

/* What the sensors measure at the end of a tick (becomes the PLANT_* frames). */
typedef struct {
    double lever1_pct, lever2_pct, throttle_pct;
    double front_wheel_kmh, rear_wheel_kmh, accel_mps2;
    double gen_phase_current_A, gen_bus_V, gen_bus_A, gen_rotor_rpm, gen_temp_C;
    struct {
        double voltage_V, current_A, temp_C;
        plant_switch_t switch_fb;
    } pack[2];
    double solar_A, solar_V;
    int mppt_state; /* 0 off, 1 tracking, 2 limited (no pack to take it) */
} plant_out_t;

/* Ground truth for traces and summaries (not on the bus). */
typedef struct {
    double t_s, x_m, v_mps, a_mps2;
    double f_regen_N, f_hyd_N;  /* brake forces asked of the tyres: generator, hydraulic */
    double f_front_N, f_rear_N; /* tyre forces on the road: front braking +, rear drive + */
    double gen_torque_Nm, gen_bus_power_W, gen_bus_current_A;
    double rear_torque_Nm; /* + drive, - regen */
    double front_slip, rear_slip;
    double regen_energy_Wh;      /* into the packs from the front generator */
    double rear_regen_energy_Wh; /* into the packs from the rear motor (baseline) */
    double regen_charge_Ah;      /* charge into the packs from regeneration (front and rear) */
    double rear_regen_bus_W;     /* baseline: the rear motor's regen power into its pack, now */
    double rear_regen_bus_A;     /* ... and its current */
    double solar_energy_Wh;
    double drive_energy_Wh; /* out of the packs for propulsion */
    double front_load_fraction;
    uint32_t switch_under_load; /* contactor opened with current flowing: a BMS bug */
    /* braking balance and the bound on recovery */
    double rear_regen_torque_Nm; /* the rear motor's braking torque now (>= 0) */
    double brake_work_Wh; /* work of every brake torque at its wheel: what lossless machines could recover */
    double brake_kinetic_Wh;          /* kinetic energy lost while any brake acts */
    double front_brake_Ns;            /* impulse of the front tyre's braking force */
    double rear_brake_Ns;             /* ... and of the rear tyre's */
    uint32_t front_locks, rear_locks; /* a wheel passed the tyre's friction peak while moving */
} plant_truth_t;

/*
 * The last inputs (their bits) and results of one pure computation of the
 * substep, to reuse when the next substep brings the same inputs (plant.c).
 */
typedef struct {
    double in[5];
    double out[3];
    bool valid;
} plant_memo_t;

typedef struct {
    plant_cfg_t cfg;
    tyre_mf_t tyre;
    pack_t pack[2];
    plant_switch_t contactor[2];
    double switch_lost_s;
    double v_mps, x_m, a_mps2, t_s;
    double omega_f, omega_r; /* wheel speeds, rad/s */
    bool front_sliding, rear_sliding;
    bool surface_changed; /* surface_after has taken over */
    double hyd_force_N;
    double gen_phase_A, gen_temp_C;
    double rear_torque_Nm;
    plant_truth_t truth;
    /* what plant_init() derives once from cfg (cfg does not change after it) */
    double weight_N;              /* mass * g */
    double grade_N;               /* the weight's component along the road */
    phys_machine_t gen_m, rear_m; /* the two machines of cfg.veh */
    /* see plant.c: the load split, the hydraulic force and torques, the generator's and the rear motor's
     * lags, the generator torque, per wheel its force demand and its slip, the acceleration, the brake work
     */
    plant_memo_t memo_ff, memo_hyd, memo_lag[2], memo_gen, memo_wheel[2][2], memo_accel, memo_work;
} plant_t;

/* plant_default_cfg() - Table IV vehicle in the chosen profile with documented defaults. */
void plant_default_cfg(plant_cfg_t *cfg, plant_profile_t profile);

/*
 * plant_init() - start at @v0_mps (wheels rolling with it), packs at their
 * initial SOC, contactors open until the BMS closes them. The plant keeps a
 * copy of @cfg and what follows from it: change a parameter with a new
 * plant_init(), not in p->cfg.
 */
void plant_init(plant_t *p, const plant_cfg_t *cfg, double v0_mps);

/* plant_step() - advance one tick with the nodes' commands and the rider's hands; fill @out. */
void plant_step(plant_t *p, const plant_in_t *in, const plant_rider_t *rider, plant_out_t *out);

#endif /* ECBS_PLANT_H */
