/*
 * bms.h - the dual-pack battery management system (paper §III-E, §III-F).
 *
 * Two packs, A and B. One discharges for propulsion (on the discharge bus),
 * the other takes the generator's regenerative charge and the solar charger's
 * trickle (on the charge bus). SOC is coulomb counted per pack (eq. 4); the
 * roles swap when the discharge pack's SOC has fallen a band below the charge
 * pack's, only after the load current has been low for a hold time and never
 * within a minimum dwell after the last swap. Every change of the switches is
 * break-before-make: the limits of the packs that move go to zero, their
 * switches open only once their sensed current is low, then close in the new
 * positions. Each pack has its own protection (OV, UV, OC charge/discharge,
 * OT, UT, lost sensing, switch feedback) with debounce, hysteresis and latched
 * faults; a faulted pack is isolated and the other one carries on (degraded).
 *
 * Pure logic: bms_step() never touches sockets, clocks, files, heap or logs.
 * Persistence is the caller's: bms_snapshot() gives what must survive a
 * restart, bms_out_t.persist_now says when to write it (bms_state.c), and
 * bms_restore() puts it back at start. Without a valid snapshot each pack's
 * SOC comes from its rested open-circuit voltage (common/ocv.h).
 *
 * Physical model the limits assume (docs/BMS.md): the generator's bus current
 * goes into BMS_Limits.ChargePack, the rear inverter draws from
 * DischargePack, the solar charger feeds the pack whose switch is on the
 * charge bus and regulates its voltage to ChargeVoltageMax (CC/CV).
 */
#ifndef ECBS_BMS_H
#define ECBS_BMS_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "ecbs_msgs.h"
#include "rx_status.h"
#include "startup_grace.h"
#include "vehicle.h"

#define BMS_PACKS 2 /* index 0 = pack A, 1 = pack B */
#define BMS_NONE  (-1)

/*
 * Switch positions and pack roles are the DBC's VAL_ enums, used as they are:
 * ecbs_bms_pack_switch_cmd_pack_a_switch_t (OPEN, DISCHARGE_BUS, CHARGE_BUS)
 * and ecbs_bms_pack_status_pack_a_role_t (STANDBY: healthy, not in service,
 * at start-up or moving during a swap; DISCHARGING: on the discharge bus,
 * carries propulsion; CHARGING: on the charge bus, takes regen and solar;
 * ISOLATED: a fault is latched, switch open). The DBC gives pack B's signals
 * the same tables; test_bms_io checks that they agree.
 */
typedef ecbs_bms_pack_switch_cmd_pack_a_switch_t bms_switch_t;
typedef ecbs_bms_pack_status_pack_a_role_t bms_role_t;

/* Pack fault bits (BMS_PackStatus.Faults): the first six are the protocol plan's. */
enum {
    BMS_F_OV = 1u << 0,     /* over-voltage */
    BMS_F_UV = 1u << 1,     /* under-voltage */
    BMS_F_OC_CHG = 1u << 2, /* charge over-current */
    BMS_F_OC_DSG = 1u << 3, /* discharge over-current */
    BMS_F_OT = 1u << 4,     /* over-temperature */
    BMS_F_UT = 1u << 5,     /* under-temperature */
    BMS_F_SENSE = 1u << 6,  /* PLANT_PackSense lost or failing E2E, or values out of range */
    BMS_F_SWITCH = 1u << 7, /* switch feedback did not follow the command */
};
#define BMS_FAULT_KINDS 8

/*
 * Heartbeat state and fault code: the DBC's VAL_ enums ecbs_bms_heartbeat_state_t
 * (INIT: SOC not initialised yet or the first switch-on in progress; RUNNING:
 * both packs in service; DEGRADED: one pack isolated, the other carries
 * propulsion and takes charge; FAULT: no pack in service, limits zero) and
 * ecbs_bms_heartbeat_fault_code_t (PACK_A_FAULT / PACK_B_FAULT: that pack
 * isolated; BOTH_PACKS_FAULT; SENSE_TIMEOUT: one pack isolated only because its
 * PLANT_PackSense is lost or invalid; E2E_ERROR and INTERNAL are not raised).
 */

/* Limits and protection of one pack ([bms] keys a_* and b_*). */
typedef struct {
    double capacity_Ah; /* 0: [vehicle] pack_Ah (Table IV, 30) */
    /* protection */
    double ov_V, uv_V, v_hyst_V;         /* pack voltage trips and their hysteresis */
    double oc_chg_A, oc_dsg_A, i_hyst_A; /* current trips (magnitudes) */
    double ot_C, ut_C, t_hyst_C;         /* temperature trips */
    /* charge acceptance */
    double chg_crate;              /* C-rate cap: limit <= chg_crate * capacity_Ah */
    double chg_soc_derate_pct;     /* full acceptance up to this SOC ... */
    double chg_soc_full_pct;       /* ... linear to zero here */
    double chg_max_V;              /* voltage the charge must not push the pack above (ChargeVoltageMax) */
    double chg_band_V;             /* acceptance falls linearly to zero over the last chg_band_V volts */
    double chg_tmin_C, chg_tmax_C; /* charge temperature window */
    /* discharge limit */
    double dsg_crate;              /* C-rate cap */
    double dsg_soc_min_pct;        /* zero at and below ... */
    double dsg_soc_derate_pct;     /* ... full from here up */
    double dsg_band_V;             /* linear from zero at uv_V to full at uv_V + dsg_band_V */
    double dsg_tmin_C, dsg_tmax_C; /* discharge temperature window */
    double t_band_C;               /* both windows: linear from zero at an edge to full this far inside */
} bms_pack_cfg_t;

typedef struct {
    vehicle_params_t veh; /* [vehicle]: Table IV, shared with every node */
    bms_pack_cfg_t pack[BMS_PACKS];
    /* roles */
    double swap_band_pct;      /* swap when SOC_dsg < SOC_chg - band */
    double swap_current_max_A; /* load current below which a swap may start ... */
    double swap_hold_ms;       /* ... once it has stayed there this long */
    double swap_dwell_s;       /* no swap sooner than this after the last one (or the start) */
    /* switching */
    double switch_open_max_A;     /* a switch opens only with |I| at or below this */
    double ramp_timeout_ms;       /* swap: current still high after this -> abort the swap */
    double fault_open_timeout_ms; /* isolation: current still high after this -> open anyway */
    double switch_timeout_ms;     /* feedback must follow the command within this */
    double fallback_min_A;        /* a pack accepting less than this "cannot accept" */
    /* protection timing */
    double v_debounce_ms, i_debounce_ms, t_debounce_ms, sense_debounce_ms;
    double fault_recover_ms;  /* condition cleared this long (pack open) -> fault cleared */
    double sense_recover_ms;  /* sensing back this long -> SENSE cleared */
    int fault_max_recoveries; /* after this many recoveries of one kind the fault stays latched */
    /* SOC */
    int cells_series;           /* cells in series per pack, for the OCV table */
    double rest_current_max_A;  /* a pack counts as rested with |I| at or below this ... */
    double rest_ms;             /* ... for this long (OCV initialisation) */
    double soc_init_pct;        /* >= 0: without a valid state, start both packs here instead of OCV */
    double persist_interval_ms; /* bms_out_t.persist_now this often */
    double journal_soc_pct;     /* bms_out_t.journal_now when a SOC moved this much (% of capacity) */
    double startup_grace_ms;    /* a pack's sensing never received yet is not a fault before this */
} bms_cfg_t;

/* PLANT_PackSense, one pack. */
typedef struct {
    rx_status_t rx;
    double voltage_V;
    double current_A; /* + = charge */
    double temperature_C;
    bms_switch_t switch_fb; /* SwitchFeedback */
} bms_pack_in_t;

typedef struct {
    bms_pack_in_t pack[BMS_PACKS];
    /* PLANT_Solar (no E2E: the I/O layer reports RX_TIMEOUT when it stops) */
    rx_status_t solar_rx;
    double solar_current_A; /* MPPT output current, >= 0 */
    double solar_voltage_V;
} bms_in_t;

/* What the BMS reports per pack (BMS_PackStatus) and commands (BMS_PackSwitchCmd). */
typedef struct {
    double voltage_V, current_A, temperature_C; /* the last sensed values */
    double soc_pct;
    unsigned faults; /* BMS_F_* bits latched */
    bms_switch_t switch_cmd;
    bms_switch_t switch_fb;
    bms_role_t role;
    double charge_accept_A;   /* diagnostics: what this pack could accept now */
    double discharge_avail_A; /* diagnostics: what it could deliver now */
} bms_pack_out_t;

typedef struct {
    /* BMS_Limits (ChargePack / DischargePack: BMS_NONE, 0 = A, 1 = B) */
    double charge_current_limit_A; /* the generator's share: acceptance minus the solar current */
    double discharge_current_limit_A;
    double charge_voltage_max_V;
    int charge_pack, discharge_pack;
    bool degraded;
    bool fallback; /* charge goes to the discharge pack because the charge pack cannot accept */
    /* BMS_PackStatus, BMS_PackSwitchCmd */
    bms_pack_out_t pack[BMS_PACKS];
    /* BMS_Energy */
    double regen_Ah, regen_Wh, solar_Ah, solar_Wh;
    /* BMS_Heartbeat (RxErrorCount comes from the I/O layer) */
    ecbs_bms_heartbeat_state_t hb_state;
    ecbs_bms_heartbeat_fault_code_t fault_code;
    uint16_t fault_count;
    /* events for the shell */
    bool swap_event;  /* a swap completed in this step (the shell reports it) */
    bool persist_now; /* write bms_snapshot() to the state file now (durable, fsync) */
    bool journal_now; /* write bms_snapshot() to the journal now (cheap, no fsync: survives a kill -9) */
    uint32_t swaps;   /* completed swaps, persisted */
    uint32_t swap_aborts;
} bms_out_t;

/* What survives a restart (bms_state.c writes it). */
typedef struct {
    uint64_t seq;          /* +1 per persist request, monotonic across restarts */
    double soc[BMS_PACKS]; /* 0..1 */
    int discharge_pack;    /* preferred discharge pack: 0 or 1 */
    uint32_t swaps;
    uint32_t fault_count;
    double regen_Ah, regen_Wh, solar_Ah, solar_Wh;
    double charged_Ah[BMS_PACKS], discharged_Ah[BMS_PACKS]; /* throughput per pack */
} bms_snapshot_t;

/* One fault kind of one pack. */
typedef struct {
    bool latched;
    bool locked;   /* latched again after fault_max_recoveries recoveries: stays latched */
    bool cond_on;  /* the trip condition holds, since cond_since_us */
    bool clear_on; /* the clear condition holds (while latched), since clear_since_us */
    uint64_t cond_since_us, clear_since_us;
    unsigned recoveries;
} bms_latch_t;

typedef enum {
    BMS_TR_IDLE = 0, /* switches as cur */
    BMS_TR_RAMP,     /* limits of moving packs zero, waiting for their current to fall */
    BMS_TR_OPEN,     /* moving packs commanded open, waiting for feedback */
    BMS_TR_CLOSE,    /* moving packs commanded to their new bus, waiting for feedback */
} bms_transition_t;

typedef struct {
    double soc; /* 0..1 */
    bool soc_valid;
    bool sense_ok; /* this step's PLANT_PackSense is valid */
    bool rest_on;  /* resting (OCV initialisation) since rest_since_us */
    uint64_t rest_since_us;
    bms_latch_t latch[BMS_FAULT_KINDS];
    unsigned faults; /* the latched kinds as BMS_F_* bits, kept by bms_step() after each judgement */
    bms_switch_t sw_cmd;
    bool moving;        /* its switch changes in the transition under way */
    bms_pack_in_t last; /* last valid sensed values */
    double accept_A, avail_A;
    double charged_Ah, discharged_Ah;
} bms_pack_t;

typedef struct {
    const bms_cfg_t *cfg; /* not owned; must outlive the state */
    bool started;
    uint64_t prev_us;
    startup_grace_t grace; /* from the first step; input p: pack p's PLANT_PackSense */
    bms_pack_t pack[BMS_PACKS];
    int pref_dsg;         /* discharge pack when both are healthy */
    int cur_dsg, cur_chg; /* the configuration in service (BMS_NONE when none) */
    int tgt_dsg, tgt_chg; /* the one a transition is heading to */
    bool pref_set;        /* pref_dsg restored or chosen */
    bms_transition_t tr;
    bool tr_is_swap;
    uint64_t tr_since_us; /* start of the current phase */
    bool low_on;          /* load current low since low_since_us */
    uint64_t low_since_us;
    uint64_t last_swap_us; /* or the first step */
    uint64_t last_persist_us;
    /* what the last persist or journal request carried: a journal entry is due when it has moved */
    bool saved_set;
    double saved_soc[BMS_PACKS];
    int saved_pref;
    bool in_service_once; /* a configuration has been completed since start */
    bool fallback;        /* last step's charge went to the discharge pack */
    bool swap_done;       /* a swap completed in this step */
    /* counters */
    uint64_t seq;
    uint32_t swaps, swap_aborts, forced_opens;
    uint16_t fault_total;
    double regen_Ah, regen_Wh, solar_Ah, solar_Wh;
} bms_t;

/* bms_init() - reset @s to start-up (all switches open, SOC unknown); @cfg valid (bms_cfg_check()) and alive.
 */
void bms_init(bms_t *s, const bms_cfg_t *cfg);

/*
 * bms_restore() - continue from a persisted @snap (after bms_init(), before the first step).
 * Return: 0, or -EINVAL if a value is out of range (SOC outside 0..1, NaN, pack index): nothing is taken
 * then and both packs initialise from OCV.
 */
int bms_restore(bms_t *s, const bms_snapshot_t *snap);

/*
 * bms_snapshot() - what must survive a restart, now, into @snap.
 * Return: true when it is worth writing (both SOCs known); false before that, so a start-up that never
 * saw its packs does not overwrite a good state file.
 */
bool bms_snapshot(const bms_t *s, bms_snapshot_t *snap);

/*
 * bms_step() - one step at monotonic time @now_us (µs, never decreasing), normally every 10 ms or once per
 * lockstep tick. Reads @in, updates @s, fills every field of @out.
 */
void bms_step(bms_t *s, const bms_in_t *in, uint64_t now_us, bms_out_t *out);

/*
 * Helpers the step uses, public for the tests and the docs' curves: what pack @pack (0 = A, 1 = B) could
 * accept / deliver, A, at @soc (0..1), @voltage_V and @temperature_C: its C-rate cap times the smallest of
 * its SOC, temperature and voltage derating factors. Faults and switches are not considered here.
 */
double bms_charge_accept_A(const bms_cfg_t *cfg, int pack, double soc, double voltage_V,
                           double temperature_C);
double bms_discharge_avail_A(const bms_cfg_t *cfg, int pack, double soc, double voltage_V,
                             double temperature_C);
/* bms_ocv_soc() - SOC (0..1) of a rested pack at @voltage_V (cells_series cells, common/ocv.h NMC curve). */
double bms_ocv_soc(const bms_cfg_t *cfg, double voltage_V);
/* bms_capacity_Ah() - pack capacity in use: its own, or [vehicle] pack_Ah when 0. */
double bms_capacity_Ah(const bms_cfg_t *cfg, int pack);

/* Parameter table of the [bms] section (bms_cfg.c), offsets into bms_cfg_t. */
extern const param_def_t bms_param_defs[];
extern const size_t bms_param_count;

/* bms_cfg_default() - Table IV vehicle numbers and the [bms] defaults. */
void bms_cfg_default(bms_cfg_t *cfg);

/*
 * bms_cfg_check() - constraints between parameters a single row's range cannot express (uv < ov,
 * chg_V_max below ov, derating knees in order, windows inside the trips).
 * Return 0 or -EINVAL with one line in @err naming the keys.
 */
int bms_cfg_check(const bms_cfg_t *cfg, char *err, size_t err_len);

#endif /* ECBS_BMS_H */
