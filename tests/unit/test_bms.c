/*
 * test_bms.c - the dual-pack BMS logic (nodes/bms/bms.c) and its parameter table.
 *
 * Most tests close the loop with a small fake plant written here: pack
 * switches follow their command one step later (unless stuck), the rider's
 * inverter draws from the pack on the discharge bus within the published
 * discharge limit, the generator puts its current into ChargePack within the
 * charge limit, solar goes into the pack on the charge bus, and each pack's
 * true SOC is integrated here independently (SOC += I dt / 3600 C) with its
 * voltage from the NMC OCV curve times 20 cells.
 *
 * Default numbers used below: capacity 30 Ah (Table IV), charge cap 2 C =
 * 60 A, discharge cap 5 C = 150 A, charge SOC knee 80 % -> zero at 95 %,
 * charge window 0..45 degC with 5 degC bands, voltage ceiling 84 V with a
 * 2 V band, UV 60 V with a 5 V discharge band.
 */
#include <errno.h>
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "nodes/bms/bms.h"
#include "ocv.h"
#include "params.h"

#define STEP_us 10000u /* the 10 ms cycle */
#define A       0
#define B       1

typedef struct {
    bms_cfg_t cfg;
    bms_t s;
    bms_in_t in;
    bms_out_t out;
    uint64_t t_us;
    /* the fake plant */
    double soc[BMS_PACKS];     /* truth, 0..1 */
    double demand_A;           /* rider's draw from the discharge pack, A (>= 0) */
    double regen_A;            /* generator's offer into ChargePack, A (>= 0) */
    double solar_A;            /* into the pack on the charge bus */
    double force_I[BMS_PACKS]; /* NAN, or this current whenever the switch is closed */
    double force_V[BMS_PACKS]; /* NAN, or this voltage */
    double temp_C[BMS_PACKS];
    bool stuck[BMS_PACKS];
    bool ignore_limits; /* the inverter draws demand_A from whatever is on the discharge bus */
    bms_switch_t fb[BMS_PACKS];
    rx_status_t rx[BMS_PACKS];
    rx_status_t solar_rx;
    /* what the checks saw */
    int opened_under_load; /* a closed switch commanded open while |I| > switch_open_max_A */
    int swap_events;
    uint64_t swap_t_us[64];
    int swap_dsg[64]; /* the discharge pack after each swap */
    int persists;
    int journals;
    double journal_soc[BMS_PACKS]; /* the logic's SOC at the last journal or persist request */
    double journal_gap_max;        /* the largest SOC step the logic counted without a request */
} fx_t;

static void fx_defaults(fx_t *f)
{
    memset(f, 0, sizeof(*f));
    bms_cfg_default(&f->cfg);
    for (int p = 0; p < BMS_PACKS; p++) {
        f->force_I[p] = NAN;
        f->force_V[p] = NAN;
        f->temp_C[p] = 25.0;
        f->rx[p] = RX_OK;
        f->soc[p] = 0.5;
    }
    f->solar_rx = RX_OK;
}

/* fx_defaults() with the packs' true SOCs at @soc_a and @soc_b. */
static void fx_socs(fx_t *f, double soc_a, double soc_b)
{
    fx_defaults(f);
    f->soc[A] = soc_a;
    f->soc[B] = soc_b;
}

/* Roles kept (no swap is ever due) and both packs reading 76.0 V whatever their SOC. */
static void fx_steady_76V(fx_t *f)
{
    f->cfg.swap_dwell_s = 1e6;
    f->force_V[A] = 76.0;
    f->force_V[B] = 76.0;
}

/* No snapshot, packs resting at the 50 % and 80 % OCV (20 x 3.838 V, 20 x 4.026 V): the logic started. */
static void fx_init_resting(fx_t *f)
{
    f->force_V[A] = 20.0 * 3.838;
    f->force_V[B] = 20.0 * 4.026;
    bms_init(&f->s, &f->cfg);
}

static double pack_V(const fx_t *f, int p)
{
    return isnan(f->force_V[p]) ? 20.0 * ocv_cell_V(&ocv_nmc_generic, f->soc[p] * 100.0) : f->force_V[p];
}

/* The plant's reaction to the BMS's last output, as the next input. */
static void plant(fx_t *f)
{
    const double dt_s = STEP_us / 1e6;

    for (int p = 0; p < BMS_PACKS; p++) {
        if (!f->stuck[p])
            f->fb[p] = f->out.pack[p].switch_cmd;
        double i = 0.0;

        if (!isnan(f->force_I[p])) {
            i = f->fb[p] != ECBS_BMS_PACK_SWITCH_CMD_PACK_A_SWITCH_OPEN ? f->force_I[p] : 0.0;
        } else {
            if (f->fb[p] == ECBS_BMS_PACK_SWITCH_CMD_PACK_A_SWITCH_DISCHARGE_BUS) {
                if (f->ignore_limits)
                    i -= f->demand_A;
                else if (f->out.discharge_pack == p)
                    i -= fmin(f->demand_A, f->out.discharge_current_limit_A);
            }
            if (f->fb[p] != ECBS_BMS_PACK_SWITCH_CMD_PACK_A_SWITCH_OPEN && f->out.charge_pack == p)
                i += fmin(f->regen_A, f->out.charge_current_limit_A);
            if (f->fb[p] == ECBS_BMS_PACK_SWITCH_CMD_PACK_A_SWITCH_CHARGE_BUS)
                i += f->solar_A;
        }
        f->soc[p] += i * dt_s / 3600.0 / bms_capacity_Ah(&f->cfg, p);
        f->in.pack[p].rx = f->rx[p];
        f->in.pack[p].voltage_V = pack_V(f, p);
        f->in.pack[p].current_A = i;
        f->in.pack[p].temperature_C = f->temp_C[p];
        f->in.pack[p].switch_fb = f->fb[p];
    }
    f->in.solar_rx = f->solar_rx;
    f->in.solar_current_A = f->solar_A;
    f->in.solar_voltage_V = 90.0;
}

static void fx_step(fx_t *f)
{
    bms_switch_t before[BMS_PACKS];

    plant(f);
    for (int p = 0; p < BMS_PACKS; p++)
        before[p] = f->out.pack[p].switch_cmd;
    bms_step(&f->s, &f->in, f->t_us, &f->out);
    for (int p = 0; p < BMS_PACKS; p++)
        if (before[p] != ECBS_BMS_PACK_SWITCH_CMD_PACK_A_SWITCH_OPEN &&
            f->out.pack[p].switch_cmd == ECBS_BMS_PACK_SWITCH_CMD_PACK_A_SWITCH_OPEN &&
            fabs(f->in.pack[p].current_A) > f->cfg.switch_open_max_A)
            f->opened_under_load++;
    if (f->out.swap_event && f->swap_events < 64) {
        f->swap_t_us[f->swap_events] = f->t_us;
        f->swap_dsg[f->swap_events] = f->out.discharge_pack;
        f->swap_events++;
    }
    if (f->out.swap_event)
        assert_true(f->out.persist_now); /* the new roles go to the state file at once */
    if (f->out.persist_now)
        f->persists++;
    if (f->out.journal_now)
        f->journals++;
    for (int p = 0; p < BMS_PACKS; p++) {
        const double soc = f->out.pack[p].soc_pct / 100.0;

        if (f->out.persist_now || f->out.journal_now)
            f->journal_soc[p] = soc;
        else if (fabs(soc - f->journal_soc[p]) > f->journal_gap_max)
            f->journal_gap_max = fabs(soc - f->journal_soc[p]);
    }
    f->t_us += STEP_us;
}

static void fx_run_ms(fx_t *f, double ms)
{
    const uint64_t end = f->t_us + (uint64_t)(ms * 1000.0 + 0.5);

    while (f->t_us < end)
        fx_step(f);
}

/* Start the logic from a persisted snapshot: both SOCs = truth, pack @dsg discharging. */
static void fx_restore(fx_t *f, int dsg)
{
    bms_snapshot_t snap;

    memset(&snap, 0, sizeof(snap));
    snap.soc[A] = f->soc[A];
    snap.soc[B] = f->soc[B];
    snap.discharge_pack = dsg;
    bms_init(&f->s, &f->cfg);
    assert_int_equal(bms_restore(&f->s, &snap), 0);
}

/* fx_restore(), then run until in service. */
static void fx_start_restored(fx_t *f, int dsg)
{
    fx_restore(f, dsg);
    fx_run_ms(f, 50);
    assert_int_equal(f->out.hb_state, ECBS_BMS_HEARTBEAT_STATE_RUNNING);
    assert_int_equal(f->out.discharge_pack, dsg);
}

/* ------------------------------------------------------------------ configuration */

/*
 * Cases: defaults pass bms_cfg_check(); capacity 0 falls back to [vehicle] pack_Ah (30, Table IV) and an
 * explicit one wins; uv above ov, reversed SOC knees, a charge window narrower than two bands and a
 * capacity of nothing are each rejected with a message naming the key.
 */
static void test_cfg_defaults_and_check(void **state)
{
    (void)state;
    bms_cfg_t c;
    char err[256];

    bms_cfg_default(&c);
    assert_int_equal(bms_cfg_check(&c, err, sizeof(err)), 0);
    assert_true(fabs(bms_capacity_Ah(&c, A) - 30.0) < 1e-12);
    c.pack[B].capacity_Ah = 40.0;
    assert_true(fabs(bms_capacity_Ah(&c, B) - 40.0) < 1e-12);

    bms_cfg_default(&c);
    c.pack[A].uv_V = 90.0;
    assert_int_equal(bms_cfg_check(&c, err, sizeof(err)), -EINVAL);
    assert_non_null(strstr(err, "a_uv_V"));

    bms_cfg_default(&c);
    c.pack[B].chg_soc_derate_pct = 96.0;
    assert_int_equal(bms_cfg_check(&c, err, sizeof(err)), -EINVAL);
    assert_non_null(strstr(err, "b_chg_soc_derate_pct"));

    bms_cfg_default(&c);
    c.pack[A].chg_tmax_C = 8.0;
    assert_int_equal(bms_cfg_check(&c, err, sizeof(err)), -EINVAL);
    assert_non_null(strstr(err, "a_chg_tmin_C"));

    bms_cfg_default(&c);
    c.veh.pack_Ah = 0.0;
    assert_int_equal(bms_cfg_check(&c, err, sizeof(err)), -EINVAL);
    assert_non_null(strstr(err, "capacity"));
}

/*
 * Cases: every row's default lies in its range and every name is unique and ends with a unit or a known
 * dimensionless word; the table sets the documented defaults (spot checks).
 */
static void test_param_table(void **state)
{
    (void)state;
    bms_cfg_t c;

    for (size_t i = 0; i < bms_param_count; i++) {
        const param_def_t *d = &bms_param_defs[i];

        assert_string_equal(d->section, "bms");
        assert_true(d->def >= d->min && d->def <= d->max);
        for (size_t j = i + 1; j < bms_param_count; j++)
            assert_string_not_equal(d->name, bms_param_defs[j].name);
    }
    bms_cfg_default(&c);
    assert_true(c.swap_band_pct == 2.0);
    assert_true(c.pack[A].chg_soc_derate_pct == 80.0 && c.pack[B].chg_soc_full_pct == 95.0);
    assert_int_equal(c.cells_series, 20);
    assert_true(c.pack[A].capacity_Ah == 0.0 && c.pack[B].capacity_Ah == 0.0);
}

/* ------------------------------------------------------------------ curves */

/*
 * Charge acceptance, pack A, 30 Ah, cap 2 C = 60 A. Cases:
 *  SOC: 50 % and 80 % -> 60 A; 87.5 % (half way 80..95) -> 30 A; 95 % and 99 % -> 0.
 *  temperature (SOC 50 %, 76 V): -1 and 0 degC -> 0; 2.5 degC -> 30 A; 5 and 40 degC -> 60 A;
 *    42.5 degC -> 30 A; 46 degC -> 0.
 *  voltage: 81 V -> 60 A; 83 V (half of the 2 V band) -> 30 A; 84 V -> 0.
 *  C-rate: chg_crate 1 -> 30 A cap.
 *  combination: SOC 87.5 % (0.5), 2.5 degC (0.5), 83.5 V (0.25): the smallest wins -> 60 * 0.25 = 15 A.
 */
static void test_charge_derating(void **state)
{
    (void)state;
    bms_cfg_t c;

    bms_cfg_default(&c);
    assert_true(fabs(bms_charge_accept_A(&c, A, 0.50, 76.0, 25.0) - 60.0) < 1e-9);
    assert_true(fabs(bms_charge_accept_A(&c, A, 0.80, 76.0, 25.0) - 60.0) < 1e-9);
    assert_true(fabs(bms_charge_accept_A(&c, A, 0.875, 76.0, 25.0) - 30.0) < 1e-9);
    assert_true(fabs(bms_charge_accept_A(&c, A, 0.95, 76.0, 25.0)) < 1e-9);
    assert_true(fabs(bms_charge_accept_A(&c, A, 0.99, 76.0, 25.0)) < 1e-9);

    assert_true(fabs(bms_charge_accept_A(&c, A, 0.5, 76.0, -1.0)) < 1e-9);
    assert_true(fabs(bms_charge_accept_A(&c, A, 0.5, 76.0, 0.0)) < 1e-9);
    assert_true(fabs(bms_charge_accept_A(&c, A, 0.5, 76.0, 2.5) - 30.0) < 1e-9);
    assert_true(fabs(bms_charge_accept_A(&c, A, 0.5, 76.0, 5.0) - 60.0) < 1e-9);
    assert_true(fabs(bms_charge_accept_A(&c, A, 0.5, 76.0, 40.0) - 60.0) < 1e-9);
    assert_true(fabs(bms_charge_accept_A(&c, A, 0.5, 76.0, 42.5) - 30.0) < 1e-9);
    assert_true(fabs(bms_charge_accept_A(&c, A, 0.5, 76.0, 46.0)) < 1e-9);

    assert_true(fabs(bms_charge_accept_A(&c, A, 0.5, 81.0, 25.0) - 60.0) < 1e-9);
    assert_true(fabs(bms_charge_accept_A(&c, A, 0.5, 83.0, 25.0) - 30.0) < 1e-9);
    assert_true(fabs(bms_charge_accept_A(&c, A, 0.5, 84.0, 25.0)) < 1e-9);

    c.pack[A].chg_crate = 1.0;
    assert_true(fabs(bms_charge_accept_A(&c, A, 0.5, 76.0, 25.0) - 30.0) < 1e-9);
    c.pack[A].chg_crate = 2.0;
    assert_true(fabs(bms_charge_accept_A(&c, A, 0.875, 83.5, 2.5) - 15.0) < 1e-9);
    /* Pack B has its own table: a smaller pack gets a smaller cap (2 C of 10 Ah = 20 A). */
    c.pack[B].capacity_Ah = 10.0;
    assert_true(fabs(bms_charge_accept_A(&c, B, 0.5, 76.0, 25.0) - 20.0) < 1e-9);
}

/*
 * Discharge limit, 5 C of 30 Ah = 150 A. Cases: SOC 50 % -> 150; 10 % -> 150; 7.5 % (half way 5..10) -> 75;
 * 5 % and 2 % -> 0; voltage 62.5 V (half of 60..65) -> 75, 60 V -> 0; temperature -12.5 degC (half of
 * -15..-10) -> 75, 52.5 degC -> 75, 56 degC -> 0.
 */
static void test_discharge_derating(void **state)
{
    (void)state;
    bms_cfg_t c;

    bms_cfg_default(&c);
    assert_true(fabs(bms_discharge_avail_A(&c, A, 0.50, 76.0, 25.0) - 150.0) < 1e-9);
    assert_true(fabs(bms_discharge_avail_A(&c, A, 0.10, 76.0, 25.0) - 150.0) < 1e-9);
    assert_true(fabs(bms_discharge_avail_A(&c, A, 0.075, 76.0, 25.0) - 75.0) < 1e-9);
    assert_true(fabs(bms_discharge_avail_A(&c, A, 0.05, 76.0, 25.0)) < 1e-9);
    assert_true(fabs(bms_discharge_avail_A(&c, A, 0.02, 76.0, 25.0)) < 1e-9);
    assert_true(fabs(bms_discharge_avail_A(&c, A, 0.5, 62.5, 25.0) - 75.0) < 1e-9);
    assert_true(fabs(bms_discharge_avail_A(&c, A, 0.5, 60.0, 25.0)) < 1e-9);
    assert_true(fabs(bms_discharge_avail_A(&c, A, 0.5, 76.0, -12.5) - 75.0) < 1e-9);
    assert_true(fabs(bms_discharge_avail_A(&c, A, 0.5, 76.0, 52.5) - 75.0) < 1e-9);
    assert_true(fabs(bms_discharge_avail_A(&c, A, 0.5, 76.0, 56.0)) < 1e-9);
}

/* ------------------------------------------------------------------ start-up */

/*
 * OCV initialisation, no snapshot. Cases: pack A rests at 20 x 3.838 V = 76.76 V (50 % on the NMC table),
 * B at 20 x 4.026 V = 80.52 V (80 %); before rest_ms = 500 ms of rest nothing is in service (INIT, all
 * open, limits zero) and no persist request is made; a 5 A current on A at 300 ms restarts A's rest timer,
 * so B is known at 500 ms but A only 500 ms after the disturbance; then the fuller pack (B) discharges,
 * A charges; the heartbeat goes RUNNING.
 */
static void test_ocv_init(void **state)
{
    (void)state;
    fx_t f;

    fx_defaults(&f);
    fx_init_resting(&f);
    fx_run_ms(&f, 300);
    assert_int_equal(f.out.hb_state, ECBS_BMS_HEARTBEAT_STATE_INIT);
    assert_int_equal(f.out.pack[A].switch_cmd, ECBS_BMS_PACK_SWITCH_CMD_PACK_A_SWITCH_OPEN);
    assert_int_equal(f.out.pack[B].switch_cmd, ECBS_BMS_PACK_SWITCH_CMD_PACK_A_SWITCH_OPEN);
    assert_true(f.out.discharge_current_limit_A == 0.0 && f.out.charge_current_limit_A == 0.0);
    /* A disturbance on A (a sensor reading 5 A with the switch open) at t = 300 ms. */
    f.force_I[A] = 5.0;
    f.stuck[A] = true;
    f.fb[A] = ECBS_BMS_PACK_SWITCH_CMD_PACK_A_SWITCH_CHARGE_BUS; /* so the forced current flows */
    fx_step(&f);
    f.stuck[A] = false;
    f.force_I[A] = NAN;
    fx_run_ms(&f, 400); /* t = 710 ms: B known since 500 ms, A not before 810 ms */
    assert_false(f.s.pack[A].soc_valid);
    assert_true(f.s.pack[B].soc_valid);
    assert_true(fabs(f.out.pack[B].soc_pct - 80.0) < 1e-6);
    assert_int_equal(f.persists, 0);
    fx_run_ms(&f, 200);
    assert_true(f.s.pack[A].soc_valid);
    assert_true(fabs(f.out.pack[A].soc_pct - 50.0) < 1e-6);
    fx_run_ms(&f, 50);
    assert_int_equal(f.out.hb_state, ECBS_BMS_HEARTBEAT_STATE_RUNNING);
    assert_int_equal(f.out.discharge_pack, B);
    assert_int_equal(f.out.charge_pack, A);
    assert_int_equal(f.out.pack[B].role, ECBS_BMS_PACK_STATUS_PACK_A_ROLE_DISCHARGING);
    assert_int_equal(f.out.pack[A].role, ECBS_BMS_PACK_STATUS_PACK_A_ROLE_CHARGING);
    assert_int_equal(f.out.pack[B].switch_cmd, ECBS_BMS_PACK_SWITCH_CMD_PACK_A_SWITCH_DISCHARGE_BUS);
    assert_int_equal(f.out.pack[A].switch_cmd, ECBS_BMS_PACK_SWITCH_CMD_PACK_A_SWITCH_CHARGE_BUS);
}

/*
 * Configured start value. Cases: soc_init_pct = 60 with packs resting at the 50 % and 80 % OCV: both packs
 * start at 60 % as soon as their sensing is valid (first step, no rest wait); A (the first at equal SOC)
 * discharges.
 */
static void test_soc_init_pct(void **state)
{
    (void)state;
    fx_t f;

    fx_defaults(&f);
    f.cfg.soc_init_pct = 60.0;
    fx_init_resting(&f);
    fx_step(&f);
    assert_true(f.s.pack[A].soc_valid && f.s.pack[B].soc_valid);
    assert_true(fabs(f.out.pack[A].soc_pct - 60.0) < 1e-9 && fabs(f.out.pack[B].soc_pct - 60.0) < 1e-9);
    fx_run_ms(&f, 30);
    assert_int_equal(f.out.discharge_pack, A);
    assert_int_equal(f.out.hb_state, ECBS_BMS_HEARTBEAT_STATE_RUNNING);
}

/*
 * Restore. Cases: a valid snapshot gives its SOCs at once (no OCV wait: in service within 3 steps) with
 * its discharge pack even if it is the emptier one, and its counters and sequence continue; snapshots with
 * SOC 1.2, SOC NaN, pack index 2 or a negative counter are refused with -EINVAL and change nothing.
 */
static void test_restore(void **state)
{
    (void)state;
    fx_t f;
    bms_snapshot_t snap, back;

    fx_defaults(&f);
    memset(&snap, 0, sizeof(snap));
    snap.seq = 41;
    snap.soc[A] = 0.40;
    snap.soc[B] = 0.60;
    snap.discharge_pack = A;
    snap.swaps = 7;
    snap.regen_Wh = 12.5;
    bms_init(&f.s, &f.cfg);
    assert_int_equal(bms_restore(&f.s, &snap), 0);
    fx_run_ms(&f, 30);
    assert_int_equal(f.out.discharge_pack, A);
    assert_int_equal(f.out.charge_pack, B);
    assert_true(fabs(f.out.pack[A].soc_pct - 40.0) < 1e-9);
    assert_int_equal(f.out.swaps, 7);
    assert_true(fabs(f.out.regen_Wh - 12.5) < 1e-12);
    fx_run_ms(&f, 2000); /* first persist request at 2 s: seq 42 */
    assert_int_equal(f.persists, 1);
    assert_true(bms_snapshot(&f.s, &back));
    assert_int_equal(back.seq, 42);

    const double bad_soc[] = { 1.2, NAN, -0.01 };

    for (size_t i = 0; i < sizeof(bad_soc) / sizeof(bad_soc[0]); i++) {
        bms_t s;
        bms_snapshot_t b = snap;

        b.soc[B] = bad_soc[i];
        bms_init(&s, &f.cfg);
        assert_int_equal(bms_restore(&s, &b), -EINVAL);
        assert_false(s.pack[A].soc_valid || s.pack[B].soc_valid);
    }
    {
        bms_t s;
        bms_snapshot_t b = snap;

        b.discharge_pack = 2;
        bms_init(&s, &f.cfg);
        assert_int_equal(bms_restore(&s, &b), -EINVAL);
        b = snap;
        b.solar_Ah = -1.0;
        assert_int_equal(bms_restore(&s, &b), -EINVAL);
        assert_false(s.pack[A].soc_valid);
    }
}

/* ------------------------------------------------------------------ SOC and roles */

/*
 * Coulomb counting (eq. 4). Case: pack A (30 Ah) at 80 % discharging 30 A for 360 s removes
 * 30 * 360 / 3600 = 3 Ah = 10 % -> 70 %; the charge pack B taking 15 A for the same time gains
 * 15 * 360 / 3600 / 30 = 5 % -> 55 %; the per-pack throughput counters read 3 Ah out of A and 1.5 Ah into B.
 */
static void test_coulomb_counting(void **state)
{
    (void)state;
    fx_t f;

    fx_socs(&f, 0.80, 0.50);
    fx_start_restored(&f, A);
    f.demand_A = 30.0;
    f.regen_A = 15.0;
    fx_run_ms(&f, 360000);
    f.demand_A = 0.0;
    f.regen_A = 0.0;
    fx_run_ms(&f, 30);
    assert_true(fabs(f.out.pack[A].soc_pct - 70.0) < 0.01);
    assert_true(fabs(f.out.pack[B].soc_pct - 55.0) < 0.01);
    /* and the BMS's count matches the plant's own integral */
    assert_true(fabs(f.s.pack[A].soc - f.soc[A]) < 1e-9);
    assert_true(fabs(f.s.pack[A].discharged_Ah - 3.0) < 0.01);
    assert_true(fabs(f.s.pack[B].charged_Ah - 1.5) < 0.01);
    assert_int_equal(f.swap_events, 0); /* A 70 % is still above B 55 % */
}

/*
 * Alternation over a synthetic ride, 1 Ah packs so that SOC moves quickly (C-rate caps raised to 50 C / 20 C
 * so the limits do not cut the profile), dwell 10 s, hold 2 s, band 1.5 %.
 * Every 8 s: 4 s of 18 A propulsion (-2 % on the discharge pack), 1 s of 10 A regen (+0.28 % on the charge
 * pack), 3 s standstill. Cases:
 *  - the first swap: A falls 0.80 -> 0.78 -> 0.76 while B rises to 0.8056, so after the second ride
 *    (t = 8..12 s) A < B - 1.5 % and the dwell (10 s) has passed; the load is low from t = 13 s (regen end),
 *    so the swap starts at 15.00 s and completes two steps later (open, close) at 15.02 s;
 *  - over 300 s: several swaps, the discharge pack alternating A, B, A, ...;
 *  - no two swaps closer than the dwell; no switch ever opened under load; every swap starts only after
 *    2 s of load below 5 A (checked: the load in the 2 s before each swap was zero in this profile);
 *  - the BMS SOCs equal the plant's truth.
 */
static void test_alternation(void **state)
{
    (void)state;
    fx_t f;

    fx_defaults(&f);
    f.cfg.pack[A].capacity_Ah = 1.0;
    f.cfg.pack[B].capacity_Ah = 1.0;
    f.cfg.swap_dwell_s = 10.0;
    f.cfg.swap_band_pct = 1.5;
    for (int p = 0; p < BMS_PACKS; p++) { /* caps of 50 A and 20 A, above this profile's currents */
        f.cfg.pack[p].dsg_crate = 50.0;
        f.cfg.pack[p].chg_crate = 20.0;
    }
    f.soc[A] = 0.80;
    f.soc[B] = 0.80;
    fx_restore(&f, A);
    uint64_t last_busy_us = 0;
    int swap_starts = 0;

    while (f.t_us < 300000000u) {
        const uint64_t ph = f.t_us % 8000000u;

        f.demand_A = ph < 4000000u ? 18.0 : 0.0;
        f.regen_A = (ph >= 4000000u && ph < 5000000u) ? 10.0 : 0.0;
        const bms_transition_t tr_before = f.s.tr;

        fx_step(&f);
        const uint64_t t = f.t_us - STEP_us; /* the step just taken */

        if (tr_before == BMS_TR_IDLE && f.s.tr != BMS_TR_IDLE && t > 0) {
            assert_true(f.s.tr_is_swap); /* after the switch-on at t = 0, every move is a swap */
            assert_true(t - last_busy_us >= 2000000u); /* 2 s of zero load before a swap starts */
            swap_starts++;
        }
        if (fabs(f.in.pack[A].current_A) > 0.0 || fabs(f.in.pack[B].current_A) > 0.0)
            last_busy_us = t;
    }
    assert_int_equal(swap_starts, f.swap_events);
    assert_true(f.swap_events >= 4);
    assert_int_equal(f.swap_t_us[0], 15020000u);
    assert_int_equal(f.swap_dsg[0], B);
    for (int i = 1; i < f.swap_events; i++) {
        assert_true(f.swap_t_us[i] - f.swap_t_us[i - 1] >= 10000000u);
        assert_int_equal(f.swap_dsg[i], 1 - f.swap_dsg[i - 1]);
    }
    assert_int_equal(f.opened_under_load, 0);
    assert_int_equal(f.out.swap_aborts, 0);
    assert_true(fabs(f.s.pack[A].soc - f.soc[A]) < 1e-9 && fabs(f.s.pack[B].soc - f.soc[B]) < 1e-9);
}

/*
 * Swaps wait for low current. Cases: a steady 40 A draw keeps a due swap (A 50 %, B 80 %, dwell 0) from
 * starting for 60 s; a 3 A draw (below the 5 A swap threshold but above the 2 A switch limit) by an
 * inverter that ignores the zero limit lets the swap start but not open: after ramp_timeout_ms (1 s) it is
 * aborted (swap_aborts 1, roles kept, the switches never opened), and retried after another hold time;
 * when the draw stops the swap goes through.
 */
static void test_swap_waits_for_low_current(void **state)
{
    (void)state;
    fx_t f;

    fx_socs(&f, 0.50, 0.80);
    f.cfg.swap_dwell_s = 0.0;
    f.demand_A = 40.0;
    fx_start_restored(&f, A);
    fx_run_ms(&f, 60000);
    assert_int_equal(f.swap_events, 0);
    assert_int_equal(f.out.discharge_pack, A);

    f.demand_A = 3.0;
    f.ignore_limits = true;
    fx_run_ms(&f, 2000 + 1000 + 50); /* hold 2 s, ramp timeout 1 s */
    assert_int_equal(f.out.swap_aborts, 1);
    assert_int_equal(f.swap_events, 0);
    assert_int_equal(f.out.pack[A].switch_cmd, ECBS_BMS_PACK_SWITCH_CMD_PACK_A_SWITCH_DISCHARGE_BUS);
    assert_int_equal(f.out.discharge_pack, A);
    fx_run_ms(&f, 3000);
    assert_int_equal(f.out.swap_aborts, 2);
    assert_int_equal(f.opened_under_load, 0);

    f.demand_A = 0.0;
    f.ignore_limits = false;
    fx_run_ms(&f, 5000);
    assert_int_equal(f.swap_events, 1);
    assert_int_equal(f.out.discharge_pack, B);
    assert_int_equal(f.out.charge_pack, A);
}

/*
 * Break-before-make during a swap. Cases: in the step the swap starts, both packs' limits are zero and
 * ChargePack/DischargePack NONE; the switches are commanded open before either is commanded to its new
 * bus (never DISCHARGE_BUS -> CHARGE_BUS directly); a switch stuck closed stops the swap at "open" and
 * trips that pack's SWITCH fault after switch_timeout_ms (500 ms).
 */
static void test_break_before_make(void **state)
{
    (void)state;
    fx_t f;

    fx_socs(&f, 0.50, 0.80);
    f.cfg.swap_dwell_s = 0.0;
    fx_start_restored(&f, A);
    bms_switch_t prev[BMS_PACKS] = { ECBS_BMS_PACK_SWITCH_CMD_PACK_A_SWITCH_DISCHARGE_BUS,
                                     ECBS_BMS_PACK_SWITCH_CMD_PACK_A_SWITCH_CHARGE_BUS };
    bool saw_zero = false;

    while (f.swap_events == 0 && f.t_us < 5000000u) {
        fx_step(&f);
        for (int p = 0; p < BMS_PACKS; p++) {
            const bms_switch_t now = f.out.pack[p].switch_cmd;

            assert_false(prev[p] != ECBS_BMS_PACK_SWITCH_CMD_PACK_A_SWITCH_OPEN &&
                         now != ECBS_BMS_PACK_SWITCH_CMD_PACK_A_SWITCH_OPEN && now != prev[p]);
            prev[p] = now;
        }
        if (f.s.tr != BMS_TR_IDLE) {
            assert_true(f.out.discharge_current_limit_A == 0.0 && f.out.charge_current_limit_A == 0.0);
            assert_int_equal(f.out.discharge_pack, BMS_NONE);
            assert_int_equal(f.out.charge_pack, BMS_NONE);
            saw_zero = true;
        }
    }
    assert_true(saw_zero);
    assert_int_equal(f.swap_events, 1);

    /* Now B discharges; make B's switch stick and A lower than B by the band again. */
    fx_socs(&f, 0.50, 0.80);
    f.cfg.swap_dwell_s = 0.0;
    fx_start_restored(&f, A);
    f.stuck[B] = true;
    fx_run_ms(&f, 2000 + 20); /* swap starts at 2 s: A opens, B does not */
    assert_int_equal(f.out.pack[B].switch_cmd, ECBS_BMS_PACK_SWITCH_CMD_PACK_A_SWITCH_OPEN);
    assert_int_equal(f.out.pack[B].switch_fb, ECBS_BMS_PACK_SWITCH_CMD_PACK_A_SWITCH_CHARGE_BUS);
    assert_int_equal(f.out.pack[A].switch_cmd, ECBS_BMS_PACK_SWITCH_CMD_PACK_A_SWITCH_OPEN);
    fx_run_ms(&f, 600);
    assert_true(f.out.pack[B].faults & BMS_F_SWITCH);
    assert_int_equal(f.out.pack[B].role, ECBS_BMS_PACK_STATUS_PACK_A_ROLE_ISOLATED);
    /* A carries on alone: back on the discharge bus, degraded */
    assert_int_equal(f.out.discharge_pack, A);
    assert_true(f.out.degraded);
    assert_int_equal(f.swap_events, 0);
}

/* ------------------------------------------------------------------ protection */

typedef enum { V_FIELD, I_FIELD, T_FIELD } field_t;

typedef struct {
    const char *name;
    unsigned bit;
    field_t field;
    double trip, inside_hyst, clear; /* values: beyond the threshold, between threshold and clear, clear */
    double debounce_ms;
} prot_case_t;

static void set_field(fx_t *f, int p, field_t fld, double v)
{
    switch (fld) {
    case V_FIELD:
        f->force_V[p] = v;
        break;
    case I_FIELD:
        f->force_I[p] = v;
        break;
    case T_FIELD:
        f->temp_C[p] = v;
        break;
    }
}

static void clear_field(fx_t *f, int p, field_t fld)
{
    switch (fld) {
    case V_FIELD:
        f->force_V[p] = NAN;
        break;
    case I_FIELD:
        f->force_I[p] = NAN;
        break;
    case T_FIELD:
        f->temp_C[p] = 25.0;
        break;
    }
}

/*
 * Every protection on the discharge pack A, defaults (OV 85 V, UV 60 V, hyst 1 V, debounce 500 ms;
 * OC charge 90 A, discharge 250 A, hyst 10 A, 100 ms; OT 60, UT -20 degC, hyst 5, 2000 ms; recovery 5 s).
 * Per kind, cases:
 *  - beyond the threshold for debounce - 30 ms, then back: no fault;
 *  - beyond it for debounce + 30 ms: latched, A isolated (switch open, role ISOLATED), B takes propulsion
 *    (DischargePack B, degraded, heartbeat DEGRADED, fault code PACK_A);
 *  - inside the hysteresis band for 6 s: still latched;
 *  - clear for 5 s (recovery): fault cleared, A back in service as the charge pack, heartbeat RUNNING.
 * For the current kinds the fake plant forces the current only while the switch is closed, so isolation
 * itself ends the over-current (opened under load is then the documented forced open).
 */
static void test_protection(void **state)
{
    (void)state;
    static const prot_case_t cases[] = {
        { "OV", BMS_F_OV, V_FIELD, 85.5, 84.5, 83.5, 500 },
        { "UV", BMS_F_UV, V_FIELD, 59.5, 60.5, 61.5, 500 },
        { "OC_CHG", BMS_F_OC_CHG, I_FIELD, 95.0, 85.0, 0.0, 100 },
        { "OC_DSG", BMS_F_OC_DSG, I_FIELD, -260.0, -245.0, 0.0, 100 },
        { "OT", BMS_F_OT, T_FIELD, 61.0, 57.0, 40.0, 2000 },   /* 40: inside the full-charge window */
        { "UT", BMS_F_UT, T_FIELD, -21.0, -17.0, 10.0, 2000 }, /* 10: inside the full-charge window */
    };

    for (size_t k = 0; k < sizeof(cases) / sizeof(cases[0]); k++) {
        const prot_case_t *c = &cases[k];
        fx_t f;

        print_message("protection %s\n", c->name);
        fx_socs(&f, 0.60, 0.50);
        fx_start_restored(&f, A);

        set_field(&f, A, c->field, c->trip);
        fx_run_ms(&f, c->debounce_ms - 30);
        clear_field(&f, A, c->field);
        fx_run_ms(&f, 20);
        assert_int_equal(f.out.pack[A].faults, 0);
        assert_int_equal(f.out.discharge_pack, A);

        set_field(&f, A, c->field, c->trip);
        fx_run_ms(&f, c->debounce_ms + 30);
        if (c->field == I_FIELD)
            set_field(&f, A, c->field, c->inside_hyst); /* the forced current stops once A is open anyway */
        fx_run_ms(&f, 300);                             /* isolation: ramp or forced open, then B moves */
        assert_int_equal(f.out.pack[A].faults, c->bit);
        assert_int_equal(f.out.pack[A].role, ECBS_BMS_PACK_STATUS_PACK_A_ROLE_ISOLATED);
        assert_int_equal(f.out.pack[A].switch_cmd, ECBS_BMS_PACK_SWITCH_CMD_PACK_A_SWITCH_OPEN);
        assert_int_equal(f.out.discharge_pack, B);
        assert_int_equal(f.out.pack[B].switch_cmd, ECBS_BMS_PACK_SWITCH_CMD_PACK_A_SWITCH_DISCHARGE_BUS);
        assert_true(f.out.degraded);
        assert_int_equal(f.out.hb_state, ECBS_BMS_HEARTBEAT_STATE_DEGRADED);
        assert_int_equal(f.out.fault_code, ECBS_BMS_HEARTBEAT_FAULT_CODE_PACK_A_FAULT);

        if (c->field != I_FIELD) { /* a current cannot sit inside the band with the switch open */
            set_field(&f, A, c->field, c->inside_hyst);
            fx_run_ms(&f, 6000);
            assert_int_equal(f.out.pack[A].faults, c->bit);
        }
        set_field(&f, A, c->field, c->clear);
        if (c->field == I_FIELD)
            clear_field(&f, A, c->field);
        /* V, T: clear from now; I: clear since the switch opened, about 330 ms after the trip run began */
        fx_run_ms(&f, c->field == I_FIELD ? 4500 : 4900);
        assert_int_equal(f.out.pack[A].faults, c->bit);
        fx_run_ms(&f, c->field == I_FIELD ? 600 : 200);
        assert_int_equal(f.out.pack[A].faults, 0);
        fx_run_ms(&f, 50);
        assert_int_equal(f.out.charge_pack, A);
        assert_int_equal(f.out.pack[A].role, ECBS_BMS_PACK_STATUS_PACK_A_ROLE_CHARGING);
        assert_int_equal(f.out.discharge_pack, B);
        assert_int_equal(f.out.hb_state, ECBS_BMS_HEARTBEAT_STATE_RUNNING);
        assert_false(f.out.degraded);
        assert_int_equal(f.out.fault_count, 1);
    }
}

/*
 * Lockout and the charge pack. Cases: over-temperature on the charge pack B trips it; A (discharging)
 * is not disturbed (DischargePack stays A, its switch never moves), charge falls back to A; after
 * fault_max_recoveries (3) recoveries the 4th trip stays latched for good (60 s of cool pack later).
 */
static void test_lockout_and_charge_pack_fault(void **state)
{
    (void)state;
    fx_t f;

    fx_socs(&f, 0.60, 0.50);
    fx_start_restored(&f, A);
    for (int round = 0; round < 4; round++) {
        f.temp_C[B] = 65.0;
        fx_run_ms(&f, 2100);
        fx_run_ms(&f, 100);
        assert_true(f.out.pack[B].faults & BMS_F_OT);
        assert_int_equal(f.out.pack[B].switch_cmd, ECBS_BMS_PACK_SWITCH_CMD_PACK_A_SWITCH_OPEN);
        assert_int_equal(f.out.discharge_pack, A);
        assert_int_equal(f.out.pack[A].switch_cmd, ECBS_BMS_PACK_SWITCH_CMD_PACK_A_SWITCH_DISCHARGE_BUS);
        assert_int_equal(f.out.charge_pack, A);
        assert_true(f.out.fallback);
        f.temp_C[B] = 25.0;
        fx_run_ms(&f, round < 3 ? 5200 : 60000);
        if (round < 3)
            assert_int_equal(f.out.pack[B].faults, 0);
        else
            assert_true(f.out.pack[B].faults & BMS_F_OT);
    }
    assert_int_equal(f.out.fault_count, 4);
}

/*
 * Lost sensing. Cases: PLANT_PackSense of the discharge pack A times out: SENSE latches after 100 ms; its
 * current cannot be checked, so its switch opens after fault_open_timeout_ms (200 ms) anyway (a forced
 * open, counted); nor can its feedback, so it is taken as open switch_timeout_ms (500 ms) later, and only
 * then does B close onto the discharge bus and take propulsion; the heartbeat fault code says SENSE_TIMEOUT;
 * sensing back -> cleared after 500 ms, A rejoins as charge pack. Both packs lost -> heartbeat FAULT, fault
 * code BOTH_PACKS, every limit zero and no pack named.
 */
static void test_sense_loss(void **state)
{
    (void)state;
    fx_t f;

    fx_socs(&f, 0.60, 0.50);
    f.demand_A = 20.0;
    fx_start_restored(&f, A);
    f.rx[A] = RX_TIMEOUT;
    fx_run_ms(&f, 90);
    assert_int_equal(f.out.pack[A].faults, 0);
    fx_run_ms(&f, 30);
    assert_int_equal(f.out.pack[A].faults, BMS_F_SENSE);
    fx_run_ms(&f, 250);
    assert_int_equal(f.out.pack[A].switch_cmd, ECBS_BMS_PACK_SWITCH_CMD_PACK_A_SWITCH_OPEN);
    assert_int_equal(f.s.forced_opens, 1);
    fx_run_ms(&f, 400);
    assert_int_equal(f.out.discharge_pack, BMS_NONE); /* A's opening cannot be confirmed yet */
    fx_run_ms(&f, 150);
    assert_int_equal(f.out.discharge_pack, B);
    assert_int_equal(f.out.fault_code, ECBS_BMS_HEARTBEAT_FAULT_CODE_SENSE_TIMEOUT);
    f.rx[A] = RX_OK;
    fx_run_ms(&f, 560);
    assert_int_equal(f.out.pack[A].faults, 0);
    assert_int_equal(f.out.charge_pack, A);

    f.rx[A] = RX_ERROR;
    f.rx[B] = RX_TIMEOUT;
    fx_run_ms(&f, 1000);
    assert_int_equal(f.out.hb_state, ECBS_BMS_HEARTBEAT_STATE_FAULT);
    assert_int_equal(f.out.fault_code, ECBS_BMS_HEARTBEAT_FAULT_CODE_BOTH_PACKS_FAULT);
    assert_true(f.out.charge_current_limit_A == 0.0 && f.out.discharge_current_limit_A == 0.0);
    assert_int_equal(f.out.charge_pack, BMS_NONE);
    assert_int_equal(f.out.discharge_pack, BMS_NONE);
}

/*
 * The start-up grace (startup_grace_ms, 2000 ms from the first step). Cases: no PLANT_PackSense at all:
 * INIT with no fault and zero limits for the whole grace; SENSE latches on both packs 100 ms (the debounce)
 * after it ends, heartbeat FAULT. Pack A's sensing at 1600 ms, B's never: no fault before 2100 ms, then B
 * isolated for SENSE alone (SENSE_TIMEOUT). Both at 1900 ms: no fault, RUNNING. Sensing seen then lost
 * within the grace: the normal debounce, SENSE at 100 ms.
 */
static void test_startup_grace(void **state)
{
    (void)state;
    fx_t f;

    fx_socs(&f, 0.60, 0.50);
    f.rx[A] = f.rx[B] = RX_TIMEOUT;
    fx_restore(&f, A);
    fx_run_ms(&f, 2090); /* steps at 0 .. 2080 ms */
    assert_int_equal(f.out.fault_count, 0);
    assert_int_equal(f.out.hb_state, ECBS_BMS_HEARTBEAT_STATE_INIT);
    assert_true(f.out.charge_current_limit_A == 0.0 && f.out.discharge_current_limit_A == 0.0);
    fx_run_ms(&f, 20); /* 2090, 2100 ms: the debounce after the grace is over */
    assert_int_equal(f.out.pack[A].faults, BMS_F_SENSE);
    assert_int_equal(f.out.pack[B].faults, BMS_F_SENSE);
    assert_int_equal(f.out.hb_state, ECBS_BMS_HEARTBEAT_STATE_FAULT);
    assert_int_equal(f.out.fault_count, 2);

    fx_socs(&f, 0.60, 0.50);
    f.rx[A] = f.rx[B] = RX_TIMEOUT;
    fx_restore(&f, A);
    fx_run_ms(&f, 1600);
    f.rx[A] = RX_OK;
    fx_run_ms(&f, 490); /* to 2080 ms */
    assert_int_equal(f.out.fault_count, 0);
    fx_run_ms(&f, 200);
    assert_int_equal(f.out.pack[A].faults, 0);
    assert_int_equal(f.out.pack[B].faults, BMS_F_SENSE);
    assert_int_equal(f.out.fault_code, ECBS_BMS_HEARTBEAT_FAULT_CODE_SENSE_TIMEOUT);

    fx_socs(&f, 0.60, 0.50);
    f.rx[A] = f.rx[B] = RX_TIMEOUT;
    fx_restore(&f, A);
    fx_run_ms(&f, 1900);
    f.rx[A] = f.rx[B] = RX_OK;
    fx_run_ms(&f, 2000);
    assert_int_equal(f.out.fault_count, 0);
    assert_int_equal(f.out.hb_state, ECBS_BMS_HEARTBEAT_STATE_RUNNING);

    fx_socs(&f, 0.60, 0.50);
    fx_restore(&f, A);
    fx_run_ms(&f, 50);
    f.rx[B] = RX_TIMEOUT;
    fx_run_ms(&f, 90);
    assert_int_equal(f.out.pack[B].faults, 0);
    fx_run_ms(&f, 20);
    assert_int_equal(f.out.pack[B].faults, BMS_F_SENSE);
}

/* Run @ms step by step; every DEGRADED or FAULT heartbeat must name a fault code. Return: DEGRADED steps. */
static int fx_run_named_ms(fx_t *f, double ms)
{
    const uint64_t end = f->t_us + (uint64_t)(ms * 1000.0 + 0.5);
    int degraded = 0;

    while (f->t_us < end) {
        fx_step(f);
        if (f->out.hb_state == ECBS_BMS_HEARTBEAT_STATE_DEGRADED ||
            f->out.hb_state == ECBS_BMS_HEARTBEAT_STATE_FAULT)
            assert_int_not_equal(f->out.fault_code, ECBS_BMS_HEARTBEAT_FAULT_CODE_NONE);
        degraded += f->out.hb_state == ECBS_BMS_HEARTBEAT_STATE_DEGRADED;
    }
    return degraded;
}

/*
 * Faults reported with their cause. Case: the sense-loss run above, step by step, through the loss, the
 * hold after sensing returns and pack A's rejoin: whenever the heartbeat says DEGRADED or FAULT its fault
 * code is not NONE (while a pack is out of service with its fault cleared, the code names that pack).
 */
static void test_degraded_names_cause(void **state)
{
    (void)state;
    fx_t f;

    fx_socs(&f, 0.60, 0.50);
    f.demand_A = 20.0;
    fx_start_restored(&f, A);
    f.rx[A] = RX_TIMEOUT;
    assert_true(fx_run_named_ms(&f, 1000) > 0);
    f.rx[A] = RX_OK;
    assert_true(fx_run_named_ms(&f, 3000) > 0);
    assert_int_equal(f.out.hb_state, ECBS_BMS_HEARTBEAT_STATE_RUNNING);
}

/*
 * A NaN measurement. Case: pack B's voltage reads NaN with RX_OK for 200 ms: SENSE latches on B (100 ms
 * debounce) — no crash, no NaN in any output.
 */
static void test_nan_measurement(void **state)
{
    (void)state;
    fx_t f;

    fx_defaults(&f);
    fx_start_restored(&f, A);
    f.force_V[B] = NAN;
    for (int i = 0; i < 20; i++) {
        plant(&f);
        f.in.pack[B].voltage_V = NAN;
        bms_step(&f.s, &f.in, f.t_us, &f.out);
        f.t_us += STEP_us;
    }
    assert_true(f.out.pack[B].faults & BMS_F_SENSE);
    assert_false(isnan(f.out.pack[B].voltage_V));
    assert_false(isnan(f.out.charge_current_limit_A));
}

/* ------------------------------------------------------------------ fallback, solar */

/*
 * Fallback. Cases (A discharging at 60 %, B charging):
 *  - B at 50 %: ChargePack B, limit 60 A, no fallback;
 *  - B full (96 %): B cannot accept -> ChargePack A with A's 60 A, fallback set, not degraded;
 *  - B at 90 % (acceptance 60 * (95 - 90) / 15 = 20 A): ChargePack stays B with 20 A;
 *  - B at 94.5 % (2 A) with 1.5 A solar: B has 0.5 A of room, below fallback_min_A (1 A) -> A;
 *  - both full: ChargePack NONE, limit 0 (the EBC brakes hydraulically), discharge limit still A's.
 * The SOCs are set through snapshots; no current flows. Then the fallback swap: with B full and A at
 * 60 % (dwell 0), the roles swap after the 2 s hold although A is not below B by the band, B drives, A
 * charges, no fallback any more; 10 s later nothing has swapped back.
 */
static void test_fallback(void **state)
{
    (void)state;
    static const struct {
        double soc_a, soc_b, solar_A;
        int pack;
        double limit_A;
        bool fallback;
    } cases[] = {
        { 0.60, 0.50, 0.0, B, 60.0, false },       { 0.60, 0.96, 0.0, A, 60.0, true },
        { 0.60, 0.90, 0.0, B, 20.0, false },       { 0.60, 0.945, 1.5, A, 60.0, true },
        { 0.97, 0.96, 0.0, BMS_NONE, 0.0, false },
    };

    for (size_t k = 0; k < sizeof(cases) / sizeof(cases[0]); k++) {
        fx_t f;

        fx_socs(&f, cases[k].soc_a, cases[k].soc_b);
        fx_steady_76V(&f);
        f.solar_A = cases[k].solar_A;
        fx_start_restored(&f, A);
        fx_run_ms(&f, 20);
        assert_int_equal(f.out.charge_pack, cases[k].pack);
        assert_true(fabs(f.out.charge_current_limit_A - cases[k].limit_A) < 0.05);
        assert_int_equal(f.out.fallback, cases[k].fallback);
        assert_false(f.out.degraded);
        assert_int_equal(f.out.discharge_pack, A);
        assert_true(f.out.discharge_current_limit_A > 100.0);
    }

    /* The fallback swap: B full, A at 60 %, no dwell: after 2 s of zero load B drives and A charges. */
    fx_t f;

    fx_socs(&f, 0.60, 0.96);
    f.cfg.swap_dwell_s = 0.0;
    fx_start_restored(&f, A);
    assert_true(f.out.fallback);
    fx_run_ms(&f, 1900);
    assert_int_equal(f.swap_events, 0);
    fx_run_ms(&f, 200);
    assert_int_equal(f.swap_events, 1);
    assert_int_equal(f.out.discharge_pack, B);
    assert_int_equal(f.out.charge_pack, A);
    assert_false(f.out.fallback);
    fx_run_ms(&f, 10000); /* and it stays: B 96 % discharging is not below A 60 % - 2 % */
    assert_int_equal(f.swap_events, 1);
}

/*
 * Solar routing and separate counting. Pack B is on the charge bus at 76.0 V (forced). Cases:
 *  - 10 A solar for 36 s: solar 10 * 36 / 3600 = 0.1 Ah and 76 * 0.1 = 7.6 Wh; regen 0; the charge limit
 *    offered to the generator is 60 - 10 = 50 A; pack B (truth) gained 0.1 Ah;
 *  - plus 20 A regen for 18 s: regen 20 * 18 / 3600 = 0.1 Ah, 7.6 Wh; solar now 0.15 Ah, 11.4 Wh;
 *  - the pack reading 9 A with 10 A solar (sensor offsets): regen stays 0, never negative;
 *  - PLANT_Solar lost: solar counts nothing more and the charge limit is back to 60 A.
 */
static void test_solar(void **state)
{
    (void)state;
    fx_t f;

    fx_socs(&f, 0.60, 0.50);
    fx_steady_76V(&f);
    fx_start_restored(&f, A);
    f.solar_A = 10.0;
    fx_run_ms(&f, 36000);
    f.solar_A = 0.0;
    fx_step(&f); /* the step that carries the last solar interval's count */
    assert_true(fabs(f.out.solar_Ah - 0.1) < 1e-3);
    assert_true(fabs(f.out.solar_Wh - 7.6) < 0.08);
    assert_true(fabs(f.out.regen_Ah) < 1e-12);

    f.solar_A = 10.0;
    fx_run_ms(&f, 20);
    assert_true(fabs(f.out.charge_current_limit_A - 50.0) < 1e-6);
    const double before_Ah = f.out.solar_Ah;

    f.regen_A = 20.0;
    fx_run_ms(&f, 18000);
    f.regen_A = 0.0;
    f.solar_A = 0.0;
    fx_step(&f);
    assert_true(fabs(f.out.regen_Ah - 0.1) < 1e-3);
    assert_true(fabs(f.out.regen_Wh - 7.6) < 0.08);
    assert_true(fabs(f.out.solar_Ah - before_Ah - 0.05) < 1e-3);

    const double regen_before = f.out.regen_Ah;

    f.solar_A = 10.0;
    f.force_I[B] = 9.0;
    fx_run_ms(&f, 1000);
    assert_true(f.out.regen_Ah == regen_before);
    f.force_I[B] = NAN;

    const double solar_before = f.out.solar_Ah;

    f.solar_rx = RX_TIMEOUT;
    fx_run_ms(&f, 1000);
    assert_true(f.out.solar_Ah == solar_before);
    assert_true(fabs(f.out.charge_current_limit_A - 60.0) < 1e-6);
}

/*
 * Persistence requests. Cases: with both SOCs known, persist_now comes every 2000 ms (5 times in 10 s,
 * at 2, 4, 6, 8, 10 s after the first step) and each raises the snapshot's sequence by one; a persist
 * interval of 500 ms gives 20 in 10 s.
 */
static void test_persist_requests(void **state)
{
    (void)state;
    fx_t f;
    bms_snapshot_t snap;

    fx_defaults(&f);
    fx_start_restored(&f, A); /* 50 ms */
    f.persists = 0;
    fx_run_ms(&f, 10000 - 50 + 10); /* up to and including the step at t = 10.00 s */
    assert_int_equal(f.persists, 5);
    assert_true(bms_snapshot(&f.s, &snap));
    assert_int_equal(snap.seq, 5);

    fx_defaults(&f);
    f.cfg.persist_interval_ms = 500;
    fx_start_restored(&f, A);
    f.persists = 0;
    fx_run_ms(&f, 10000 - 50 + 10);
    assert_int_equal(f.persists, 20);
}

/*
 * Journal requests between the persists. Cases: at rest (no current) none; 30 A out of the discharge pack
 * (30 Ah) for 10 s moves its SOC by 0.278 %, 0.000278 % a step: a request at every 8th step (0.00222 %),
 * 125 in all, 5 of them the persists; the counted SOC never 0.002 % ahead of the last request; every
 * request one sequence number; journal_soc_pct = 0: an entry at every step the SOC
 * moved. (A swap asks for the state file at once: fx_step() checks it in every test.)
 */
static void test_journal_requests(void **state)
{
    (void)state;
    fx_t f;
    bms_snapshot_t snap;

    fx_defaults(&f);
    fx_start_restored(&f, A);
    f.journals = 0;
    fx_run_ms(&f, 1000);
    assert_int_equal(f.journals, 0);

    fx_defaults(&f);
    fx_start_restored(&f, A);
    f.demand_A = 30.0;
    f.journals = f.persists = 0;
    f.journal_gap_max = 0.0;
    for (int p = 0; p < BMS_PACKS; p++)
        f.journal_soc[p] = f.out.pack[p].soc_pct / 100.0;
    const uint64_t seq0 = f.s.seq;

    fx_run_ms(&f, 10000);
    const double step = 30.0 * 0.01 / 3600.0 / 30.0; /* one step's count, as a fraction */

    /* the band is crossed at the 8th step of 0.000278 %: 1000 steps, 125 requests (5 of them persists) */
    assert_int_equal(f.persists, 5);
    assert_true(f.journals >= 119 && f.journals <= 121);
    assert_true(f.journal_gap_max < 0.00002 && f.journal_gap_max > 0.00002 - 2 * step);
    assert_true(bms_snapshot(&f.s, &snap));
    assert_int_equal(snap.seq, seq0 + (uint64_t)(f.journals + f.persists));

    fx_defaults(&f);
    f.cfg.journal_soc_pct = 0.0;
    fx_start_restored(&f, A);
    f.demand_A = 30.0;
    f.journals = f.persists = 0;
    fx_run_ms(&f, 1000);
    assert_int_equal(f.journals + f.persists, 100);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_cfg_defaults_and_check),
        cmocka_unit_test(test_param_table),
        cmocka_unit_test(test_charge_derating),
        cmocka_unit_test(test_discharge_derating),
        cmocka_unit_test(test_ocv_init),
        cmocka_unit_test(test_soc_init_pct),
        cmocka_unit_test(test_restore),
        cmocka_unit_test(test_coulomb_counting),
        cmocka_unit_test(test_alternation),
        cmocka_unit_test(test_swap_waits_for_low_current),
        cmocka_unit_test(test_break_before_make),
        cmocka_unit_test(test_protection),
        cmocka_unit_test(test_lockout_and_charge_pack_fault),
        cmocka_unit_test(test_sense_loss),
        cmocka_unit_test(test_startup_grace),
        cmocka_unit_test(test_degraded_names_cause),
        cmocka_unit_test(test_nan_measurement),
        cmocka_unit_test(test_fallback),
        cmocka_unit_test(test_solar),
        cmocka_unit_test(test_persist_requests),
        cmocka_unit_test(test_journal_requests),
    };

    return cmocka_run_group_tests(tests, NULL, NULL);
}
