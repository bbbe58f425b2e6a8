/*
 * bms.c - dual-pack BMS logic. See bms.h and docs/BMS.md.
 *
 * One step: sense -> protection latches -> SOC and energy counting ->
 * which configuration is wanted (roles, swap) -> break-before-make
 * transition towards it -> limits of the packs in service -> outputs.
 */
#include <errno.h>
#include <math.h>
#include <string.h>

#include "bms.h"
#include "ecbs_assert.h"
#include "exact_math.h"
#include "ocv.h"
#include "physics.h"

/* The protocol's PLANT_PackSense ranges: a value outside is not a measurement. */
#define SENSE_V_MIN 0.0
#define SENSE_V_MAX 150.0
#define SENSE_I_MAX 500.0
#define SENSE_T_MIN (-40.0)
#define SENSE_T_MAX 120.0
#define SOLAR_I_MAX 20.0

enum { K_OV, K_UV, K_OC_CHG, K_OC_DSG, K_OT, K_UT, K_SENSE, K_SWITCH };
enum { A_ = 0, B_ = 1 };

static uint64_t ms_us(double ms)
{
    return ms <= 0 ? 0 : (uint64_t)(ms * 1000.0 + 0.5);
}

static double clamp(double x, double lo, double hi)
{
    return x < lo ? lo : (x > hi ? hi : x);
}

/* 0 at @zero_at, 1 at @full_at, linear between and clamped outside (either direction). */
static double ramp(double x, double zero_at, double full_at)
{
    if (zero_at == full_at)
        return x >= full_at ? 1.0 : 0.0;
    return clamp((x - zero_at) / (full_at - zero_at), 0.0, 1.0);
}

static double fmin3(double a, double b, double c)
{
    return ecbs_fmin(a, ecbs_fmin(b, c));
}

double bms_capacity_Ah(const bms_cfg_t *cfg, int pack)
{
    ECBS_ASSERT(pack >= 0 && pack < BMS_PACKS);
    return cfg->pack[pack].capacity_Ah > 0 ? cfg->pack[pack].capacity_Ah : cfg->veh.pack_Ah;
}

double bms_charge_accept_A(const bms_cfg_t *cfg, int pack, double soc, double voltage_V, double temperature_C)
{
    const bms_pack_cfg_t *p = &cfg->pack[pack];
    const double cap_A = p->chg_crate * bms_capacity_Ah(cfg, pack);
    const double f_soc = ramp(soc * 100.0, p->chg_soc_full_pct, p->chg_soc_derate_pct);
    const double f_t = ecbs_fmin(ramp(temperature_C, p->chg_tmin_C, p->chg_tmin_C + p->t_band_C),
                                 ramp(temperature_C, p->chg_tmax_C, p->chg_tmax_C - p->t_band_C));
    const double f_v = ramp(voltage_V, p->chg_max_V, p->chg_max_V - p->chg_band_V);

    return cap_A * fmin3(f_soc, f_t, f_v);
}

double bms_discharge_avail_A(const bms_cfg_t *cfg, int pack, double soc, double voltage_V,
                             double temperature_C)
{
    const bms_pack_cfg_t *p = &cfg->pack[pack];
    const double cap_A = p->dsg_crate * bms_capacity_Ah(cfg, pack);
    const double f_soc = ramp(soc * 100.0, p->dsg_soc_min_pct, p->dsg_soc_derate_pct);
    const double f_t = ecbs_fmin(ramp(temperature_C, p->dsg_tmin_C, p->dsg_tmin_C + p->t_band_C),
                                 ramp(temperature_C, p->dsg_tmax_C, p->dsg_tmax_C - p->t_band_C));
    const double f_v = ramp(voltage_V, p->uv_V, p->uv_V + p->dsg_band_V);

    return cap_A * fmin3(f_soc, f_t, f_v);
}

double bms_ocv_soc(const bms_cfg_t *cfg, double voltage_V)
{
    const double cell_V = voltage_V / (cfg->cells_series > 0 ? cfg->cells_series : 1);

    return ocv_soc_pct(&ocv_nmc_generic, cell_V) / 100.0;
}

void bms_init(bms_t *s, const bms_cfg_t *cfg)
{
    ECBS_ASSERT(s != NULL && cfg != NULL);
    memset(s, 0, sizeof(*s));
    s->cfg = cfg;
    startup_grace_init(&s->grace);
    s->cur_dsg = s->cur_chg = BMS_NONE;
    s->tgt_dsg = s->tgt_chg = BMS_NONE;
    for (int p = 0; p < BMS_PACKS; p++)
        s->pack[p].sw_cmd = ECBS_BMS_PACK_SWITCH_CMD_PACK_A_SWITCH_OPEN;
}

static bool soc_ok(double soc)
{
    return isfinite(soc) && soc >= 0.0 && soc <= 1.0;
}

static bool count_ok(double x)
{
    return isfinite(x) && x >= 0.0;
}

static void mark_saved(bms_t *s);

int bms_restore(bms_t *s, const bms_snapshot_t *snap)
{
    if (!soc_ok(snap->soc[0]) || !soc_ok(snap->soc[1]))
        return -EINVAL;
    if (snap->discharge_pack != 0 && snap->discharge_pack != 1)
        return -EINVAL;
    if (!count_ok(snap->regen_Ah) || !count_ok(snap->regen_Wh) || !count_ok(snap->solar_Ah) ||
        !count_ok(snap->solar_Wh))
        return -EINVAL;
    for (int p = 0; p < BMS_PACKS; p++)
        if (!count_ok(snap->charged_Ah[p]) || !count_ok(snap->discharged_Ah[p]))
            return -EINVAL;
    for (int p = 0; p < BMS_PACKS; p++) {
        s->pack[p].soc = snap->soc[p];
        s->pack[p].soc_valid = true;
        s->pack[p].charged_Ah = snap->charged_Ah[p];
        s->pack[p].discharged_Ah = snap->discharged_Ah[p];
    }
    s->pref_dsg = snap->discharge_pack;
    s->pref_set = true;
    s->seq = snap->seq;
    s->swaps = snap->swaps;
    s->fault_total = snap->fault_count > UINT16_MAX ? UINT16_MAX : (uint16_t)snap->fault_count;
    s->regen_Ah = snap->regen_Ah;
    s->regen_Wh = snap->regen_Wh;
    s->solar_Ah = snap->solar_Ah;
    s->solar_Wh = snap->solar_Wh;
    mark_saved(s); /* what was restored is on disk already */
    return 0;
}

bool bms_snapshot(const bms_t *s, bms_snapshot_t *snap)
{
    memset(snap, 0, sizeof(*snap));
    snap->seq = s->seq;
    for (int p = 0; p < BMS_PACKS; p++) {
        snap->soc[p] = s->pack[p].soc;
        snap->charged_Ah[p] = s->pack[p].charged_Ah;
        snap->discharged_Ah[p] = s->pack[p].discharged_Ah;
    }
    snap->discharge_pack = s->pref_dsg;
    snap->swaps = s->swaps;
    snap->fault_count = s->fault_total;
    snap->regen_Ah = s->regen_Ah;
    snap->regen_Wh = s->regen_Wh;
    snap->solar_Ah = s->solar_Ah;
    snap->solar_Wh = s->solar_Wh;
    return s->pack[0].soc_valid && s->pack[1].soc_valid;
}

/* ------------------------------------------------------------------ protection */

static bool sense_valid(const bms_pack_in_t *in)
{
    return in->rx == RX_OK && isfinite(in->voltage_V) && isfinite(in->current_A) &&
           isfinite(in->temperature_C) && in->voltage_V >= SENSE_V_MIN && in->voltage_V <= SENSE_V_MAX &&
           fabs(in->current_A) <= SENSE_I_MAX && in->temperature_C >= SENSE_T_MIN &&
           in->temperature_C <= SENSE_T_MAX &&
           (in->switch_fb == ECBS_BMS_PACK_SWITCH_CMD_PACK_A_SWITCH_OPEN ||
            in->switch_fb == ECBS_BMS_PACK_SWITCH_CMD_PACK_A_SWITCH_DISCHARGE_BUS ||
            in->switch_fb == ECBS_BMS_PACK_SWITCH_CMD_PACK_A_SWITCH_CHARGE_BUS);
}

static void since(bool cond, bool *on, uint64_t *since_us, uint64_t now_us)
{
    if (!cond)
        *on = false;
    else if (!*on) {
        *on = true;
        *since_us = now_us;
    }
}

/*
 * One latch: trips when @trip has held for @debounce_us, clears when @clear has held for @recover_us while
 * @may_recover (the pack is open). A kind that counts towards the lockout stays latched once it trips again
 * after fault_max_recoveries recoveries.
 */
static void latch_update(bms_t *s, bms_latch_t *l, bool trip, bool clear, bool may_recover,
                         uint64_t debounce_us, uint64_t recover_us, bool lockout, uint64_t now_us)
{
    if (!l->latched) {
        since(trip, &l->cond_on, &l->cond_since_us, now_us);
        if (l->cond_on && now_us - l->cond_since_us >= debounce_us) {
            l->latched = true;
            l->clear_on = false;
            if (lockout && l->recoveries >= (unsigned)s->cfg->fault_max_recoveries)
                l->locked = true;
            if (s->fault_total < UINT16_MAX)
                s->fault_total++;
        }
        return;
    }
    since(clear && may_recover, &l->clear_on, &l->clear_since_us, now_us);
    if (!l->locked && l->clear_on && now_us - l->clear_since_us >= recover_us) {
        l->latched = false;
        l->cond_on = false;
        if (lockout)
            l->recoveries++;
    }
}

/* The latched kinds as BMS_F_* bits, read from the latches: protect()'s result, kept in pk->faults. */
static unsigned latched_bits(const bms_pack_t *pk)
{
    unsigned bits = 0;

    for (int k = 0; k < BMS_FAULT_KINDS; k++)
        if (pk->latch[k].latched)
            bits |= 1u << k;
    return bits;
}

/* The latches change only in protect(), after which bms_step() sets pk->faults: a step asks a dozen
 * times. */
static unsigned pack_faults(const bms_pack_t *pk)
{
    return pk->faults;
}

/* @sense_excused: the pack's sensing has never been received, within the start-up grace (no SENSE trip). */
static void protect(bms_t *s, int p, bool sense_excused, uint64_t now_us)
{
    const bms_cfg_t *c = s->cfg;
    const bms_pack_cfg_t *pc = &c->pack[p];
    bms_pack_t *pk = &s->pack[p];
    const bms_pack_in_t *m = &pk->last;
    const bool open = pk->sw_cmd == ECBS_BMS_PACK_SWITCH_CMD_PACK_A_SWITCH_OPEN &&
                      m->switch_fb == ECBS_BMS_PACK_SWITCH_CMD_PACK_A_SWITCH_OPEN;
    const uint64_t rec = ms_us(c->fault_recover_ms);

    latch_update(s, &pk->latch[K_SENSE], !pk->sense_ok && !sense_excused, pk->sense_ok, pk->sense_ok && open,
                 ms_us(c->sense_debounce_ms), ms_us(c->sense_recover_ms), false, now_us);
    if (!pk->sense_ok)
        return; /* nothing new to judge the other kinds by */
    const double v = m->voltage_V, i = m->current_A, t = m->temperature_C;

    latch_update(s, &pk->latch[K_OV], v > pc->ov_V, v < pc->ov_V - pc->v_hyst_V, open,
                 ms_us(c->v_debounce_ms), rec, true, now_us);
    latch_update(s, &pk->latch[K_UV], v<pc->uv_V, v> pc->uv_V + pc->v_hyst_V, open, ms_us(c->v_debounce_ms),
                 rec, true, now_us);
    latch_update(s, &pk->latch[K_OC_CHG], i > pc->oc_chg_A, i < pc->oc_chg_A - pc->i_hyst_A, open,
                 ms_us(c->i_debounce_ms), rec, true, now_us);
    latch_update(s, &pk->latch[K_OC_DSG], -i > pc->oc_dsg_A, -i < pc->oc_dsg_A - pc->i_hyst_A, open,
                 ms_us(c->i_debounce_ms), rec, true, now_us);
    latch_update(s, &pk->latch[K_OT], t > pc->ot_C, t < pc->ot_C - pc->t_hyst_C, open,
                 ms_us(c->t_debounce_ms), rec, true, now_us);
    latch_update(s, &pk->latch[K_UT], t<pc->ut_C, t> pc->ut_C + pc->t_hyst_C, open, ms_us(c->t_debounce_ms),
                 rec, true, now_us);
    latch_update(s, &pk->latch[K_SWITCH], m->switch_fb != pk->sw_cmd, m->switch_fb == pk->sw_cmd && open,
                 open, ms_us(c->switch_timeout_ms), rec, true, now_us);
}

static bool healthy(const bms_t *s, int p)
{
    return p != BMS_NONE && s->pack[p].soc_valid && pack_faults(&s->pack[p]) == 0;
}

/* ------------------------------------------------------------------ counting */

static void count(bms_t *s, double dt_s, double solar_A)
{
    for (int p = 0; p < BMS_PACKS; p++) {
        bms_pack_t *pk = &s->pack[p];

        if (!pk->sense_ok || !pk->soc_valid || dt_s <= 0)
            continue;
        const double i = pk->last.current_A;

        pk->soc = clamp(phys_soc_after(pk->soc, i, dt_s, bms_capacity_Ah(s->cfg, p)), 0.0, 1.0);
        if (i > 0)
            pk->charged_Ah += i * dt_s / 3600.0;
        else
            pk->discharged_Ah += -i * dt_s / 3600.0;
    }
    if (dt_s <= 0)
        return;
    /* Solar and regen share the charge-bus pack: regen is what is left of its current (never negative). */
    const int cb = s->cur_chg;

    if (cb != BMS_NONE && s->pack[cb].sense_ok &&
        s->pack[cb].last.switch_fb == ECBS_BMS_PACK_SWITCH_CMD_PACK_A_SWITCH_CHARGE_BUS) {
        const double v = s->pack[cb].last.voltage_V;
        const double regen_A = ecbs_fmax(0.0, s->pack[cb].last.current_A - solar_A);

        s->solar_Ah += solar_A * dt_s / 3600.0;
        s->solar_Wh += phys_power_W(v, solar_A) * dt_s / 3600.0;
        s->regen_Ah += regen_A * dt_s / 3600.0;
        s->regen_Wh += phys_power_W(v, regen_A) * dt_s / 3600.0;
    }
    /* Fallback: regen went into the discharge pack, netted with propulsion; count the net charge. */
    const int db = s->cur_dsg;

    if (s->fallback && db != BMS_NONE && s->pack[db].sense_ok) {
        const double regen_A = ecbs_fmax(0.0, s->pack[db].last.current_A);

        s->regen_Ah += regen_A * dt_s / 3600.0;
        s->regen_Wh += phys_power_W(s->pack[db].last.voltage_V, regen_A) * dt_s / 3600.0;
    }
}

/* OCV initialisation of a pack whose SOC is unknown, once it has rested. */
static void ocv_init(bms_t *s, int p, uint64_t now_us)
{
    bms_pack_t *pk = &s->pack[p];

    if (pk->soc_valid)
        return;
    if (s->cfg->soc_init_pct >= 0) { /* configured start value (the ideal-voltage paper profile has no OCV) */
        if (pk->sense_ok) {
            pk->soc = clamp(s->cfg->soc_init_pct / 100.0, 0.0, 1.0);
            pk->soc_valid = true;
        }
        return;
    }
    const bool rested = pk->sense_ok && fabs(pk->last.current_A) <= s->cfg->rest_current_max_A;

    since(rested, &pk->rest_on, &pk->rest_since_us, now_us);
    if (pk->rest_on && now_us - pk->rest_since_us >= ms_us(s->cfg->rest_ms)) {
        pk->soc = clamp(bms_ocv_soc(s->cfg, pk->last.voltage_V), 0.0, 1.0);
        pk->soc_valid = true;
    }
}

/* ------------------------------------------------------------------ configuration */

static bms_switch_t wanted(const bms_t *s, int p)
{
    if (s->tgt_dsg == p)
        return ECBS_BMS_PACK_SWITCH_CMD_PACK_A_SWITCH_DISCHARGE_BUS;
    if (s->tgt_chg == p)
        return ECBS_BMS_PACK_SWITCH_CMD_PACK_A_SWITCH_CHARGE_BUS;
    return ECBS_BMS_PACK_SWITCH_CMD_PACK_A_SWITCH_OPEN;
}

static void desired(const bms_t *s, int *dsg, int *chg)
{
    const bool h0 = healthy(s, 0), h1 = healthy(s, 1);

    if (h0 && h1) {
        *dsg = s->pref_dsg;
        *chg = 1 - s->pref_dsg;
    } else if (h0 || h1) {
        *dsg = h0 ? 0 : 1;
        *chg = BMS_NONE;
    } else {
        *dsg = *chg = BMS_NONE;
    }
}

static void start_transition(bms_t *s, int dsg, int chg, bool is_swap, uint64_t now_us)
{
    s->tgt_dsg = dsg;
    s->tgt_chg = chg;
    s->tr = BMS_TR_RAMP;
    s->tr_is_swap = is_swap;
    s->tr_since_us = now_us;
    for (int p = 0; p < BMS_PACKS; p++)
        s->pack[p].moving = wanted(s, p) != s->pack[p].sw_cmd;
}

static bool quiet(const bms_t *s, int p)
{
    const bms_pack_t *pk = &s->pack[p];

    return pk->sw_cmd == ECBS_BMS_PACK_SWITCH_CMD_PACK_A_SWITCH_OPEN ||
           (pk->sense_ok && fabs(pk->last.current_A) <= s->cfg->switch_open_max_A);
}

/*
 * A moving pack's switch is open when its feedback says so; a pack whose sensing is lost cannot say, so
 * it is taken as open once switch_timeout_ms has passed since the command (docs/BMS.md).
 */
static bool confirmed_open(const bms_t *s, int p, uint64_t now_us)
{
    const bms_pack_t *pk = &s->pack[p];

    if (pk->sense_ok)
        return pk->last.switch_fb == ECBS_BMS_PACK_SWITCH_CMD_PACK_A_SWITCH_OPEN;
    return now_us - s->tr_since_us >= ms_us(s->cfg->switch_timeout_ms);
}

/* Advance the break-before-make transition as far as it can go in this step. */
static void transition(bms_t *s, uint64_t now_us)
{
    for (int guard = 0; guard < 4 && s->tr != BMS_TR_IDLE; guard++) {
        bool all = true;

        switch (s->tr) {
        case BMS_TR_RAMP:
            for (int p = 0; p < BMS_PACKS; p++)
                if (s->pack[p].moving && !quiet(s, p))
                    all = false;
            if (!all) {
                const uint64_t waited = now_us - s->tr_since_us;

                if (s->tr_is_swap && waited >= ms_us(s->cfg->ramp_timeout_ms)) {
                    /* The load did not go away: keep the old roles and wait for another quiet spell. */
                    s->pref_dsg = 1 - s->pref_dsg;
                    s->tgt_dsg = s->cur_dsg;
                    s->tgt_chg = s->cur_chg;
                    s->tr = BMS_TR_IDLE;
                    s->low_on = false;
                    s->swap_aborts++;
                    for (int p = 0; p < BMS_PACKS; p++)
                        s->pack[p].moving = false;
                    return;
                }
                if (s->tr_is_swap || waited < ms_us(s->cfg->fault_open_timeout_ms))
                    return;
                s->forced_opens++; /* isolation: protection beats the no-break-under-load rule */
            }
            for (int p = 0; p < BMS_PACKS; p++)
                if (s->pack[p].moving)
                    s->pack[p].sw_cmd = ECBS_BMS_PACK_SWITCH_CMD_PACK_A_SWITCH_OPEN;
            s->tr = BMS_TR_OPEN;
            s->tr_since_us = now_us;
            break;
        case BMS_TR_OPEN:
            for (int p = 0; p < BMS_PACKS; p++)
                if (s->pack[p].moving && !confirmed_open(s, p, now_us))
                    all = false;
            if (!all)
                return; /* a switch that does not open trips K_SWITCH, which retargets */
            for (int p = 0; p < BMS_PACKS; p++)
                if (s->pack[p].moving)
                    s->pack[p].sw_cmd = wanted(s, p);
            s->tr = BMS_TR_CLOSE;
            s->tr_since_us = now_us;
            break;
        case BMS_TR_CLOSE:
            for (int p = 0; p < BMS_PACKS; p++)
                if (s->pack[p].moving &&
                    s->pack[p].sw_cmd !=
                        ECBS_BMS_PACK_SWITCH_CMD_PACK_A_SWITCH_OPEN && /* open ones: confirmed above */
                    !(s->pack[p].sense_ok && s->pack[p].last.switch_fb == s->pack[p].sw_cmd))
                    all = false;
            if (!all)
                return;
            s->cur_dsg = s->tgt_dsg;
            s->cur_chg = s->tgt_chg;
            s->tr = BMS_TR_IDLE;
            for (int p = 0; p < BMS_PACKS; p++)
                s->pack[p].moving = false;
            s->in_service_once = true;
            if (s->tr_is_swap) {
                s->swaps++;
                s->last_swap_us = now_us;
                s->swap_done = true;
            }
            break;
        case BMS_TR_IDLE:
            break;
        }
    }
}

/*
 * The swap rule of §III-E: SOC band, low load for the hold time, minimum dwell. A charge pack that cannot
 * accept (full, too hot or cold) while the discharge pack can is a reason too: the fallback publishes the
 * discharge pack as ChargePack at once, and this swap later puts the accepting pack on the charge bus.
 */
static bool swap_due(bms_t *s, double load_A, uint64_t now_us)
{
    const bms_cfg_t *c = s->cfg;

    since(load_A < c->swap_current_max_A, &s->low_on, &s->low_since_us, now_us);
    if (s->tr != BMS_TR_IDLE || s->cur_dsg == BMS_NONE || s->cur_chg == BMS_NONE)
        return false;
    if (!healthy(s, s->cur_dsg) || !healthy(s, s->cur_chg) || s->cur_dsg != s->pref_dsg)
        return false;
    /* Either the §III-E band, or the charge pack cannot take charge while the other could (fallback). */
    const bool band = s->pack[s->cur_dsg].soc < s->pack[s->cur_chg].soc - c->swap_band_pct / 100.0;

    if (!band && !s->fallback)
        return false;
    if (now_us - s->last_swap_us < (uint64_t)(c->swap_dwell_s * 1e6 + 0.5))
        return false;
    return s->low_on && now_us - s->low_since_us >= ms_us(c->swap_hold_ms);
}

static int in_service(const bms_t *s, int p)
{
    if (p == BMS_NONE || s->pack[p].moving || !healthy(s, p) || !s->pack[p].sense_ok)
        return BMS_NONE;
    return s->pack[p].last.switch_fb == s->pack[p].sw_cmd ? p : BMS_NONE;
}

static void limits(bms_t *s, double solar_A, bms_out_t *out)
{
    const bms_cfg_t *c = s->cfg;
    const int db = in_service(s, s->cur_dsg), cb = in_service(s, s->cur_chg);

    out->discharge_pack = db;
    out->discharge_current_limit_A = db != BMS_NONE ? s->pack[db].avail_A : 0.0;
    out->charge_pack = BMS_NONE;
    out->charge_current_limit_A = 0.0;
    out->fallback = false;
    if (cb != BMS_NONE && s->pack[cb].accept_A - solar_A >= c->fallback_min_A) {
        out->charge_pack = cb;
        out->charge_current_limit_A = s->pack[cb].accept_A - solar_A;
    } else if (db != BMS_NONE && s->pack[db].accept_A >= c->fallback_min_A) {
        out->charge_pack = db;
        out->charge_current_limit_A = s->pack[db].accept_A;
        out->fallback = true;
    }
    /* The ceiling holds for every pack in service (the solar charger's CV setpoint too). */
    double v_max = 0.0;

    for (int p = 0; p < BMS_PACKS; p++)
        if (p == db || p == cb)
            v_max = v_max == 0.0 ? c->pack[p].chg_max_V : ecbs_fmin(v_max, c->pack[p].chg_max_V);
    out->charge_voltage_max_V = v_max;
    s->fallback = out->fallback;
}

static bms_role_t role(const bms_t *s, int p)
{
    if (pack_faults(&s->pack[p]) != 0)
        return ECBS_BMS_PACK_STATUS_PACK_A_ROLE_ISOLATED;
    if (in_service(s, s->cur_dsg) == p)
        return ECBS_BMS_PACK_STATUS_PACK_A_ROLE_DISCHARGING;
    if (in_service(s, s->cur_chg) == p)
        return ECBS_BMS_PACK_STATUS_PACK_A_ROLE_CHARGING;
    return ECBS_BMS_PACK_STATUS_PACK_A_ROLE_STANDBY;
}

/* What a kill -9 would lose since the last request: a SOC moved by journal_soc_pct, or the preferred
 * discharge pack changed (a swap asks for the state file itself). */
static bool journal_due(const bms_t *s)
{
    const double band = s->cfg->journal_soc_pct / 100.0;

    if (!s->saved_set)
        return true;
    for (int p = 0; p < BMS_PACKS; p++) {
        const double moved = fabs(s->pack[p].soc - s->saved_soc[p]);

        if (band > 0.0 ? moved >= band : moved > 0.0)
            return true;
    }
    return s->pref_dsg != s->saved_pref;
}

/* The state a request (or the restore) carried: journal_due() measures from here. */
static void mark_saved(bms_t *s)
{
    s->saved_set = true;
    for (int p = 0; p < BMS_PACKS; p++)
        s->saved_soc[p] = s->pack[p].soc;
    s->saved_pref = s->pref_dsg;
}

/*
 * Once both SOCs are known: the state file every persist_interval_ms and at once after a swap (the roles a
 * restart closes the switches in), a journal entry in between whenever the state moved (journal_due()). Each
 * request takes the next sequence number, so a restart can tell which copy is the newest.
 */
static void persist_requests(bms_t *s, uint64_t now_us, bms_out_t *out)
{
    out->persist_now = false;
    out->journal_now = false;
    if (!s->pack[0].soc_valid || !s->pack[1].soc_valid)
        return;
    if (now_us - s->last_persist_us >= ms_us(s->cfg->persist_interval_ms) || s->swap_done) {
        s->last_persist_us = now_us;
        out->persist_now = true;
    } else if (journal_due(s)) {
        out->journal_now = true;
    } else {
        return;
    }
    s->seq++;
    mark_saved(s);
}

void bms_step(bms_t *s, const bms_in_t *in, uint64_t now_us, bms_out_t *out)
{
    const bms_cfg_t *c = s->cfg;

    if (!s->started) {
        s->started = true;
        s->prev_us = now_us;
        s->last_swap_us = now_us;
        s->last_persist_us = now_us;
    }
    const double dt_s = (double)(now_us - s->prev_us) / 1e6;

    s->prev_us = now_us;
    s->swap_done = false;

    /* Sense. */
    bool sense_excused[BMS_PACKS];

    (void)startup_grace_step(&s->grace, now_us, c->startup_grace_ms);
    for (int p = 0; p < BMS_PACKS; p++) {
        bms_pack_t *pk = &s->pack[p];

        pk->sense_ok = sense_valid(&in->pack[p]);
        sense_excused[p] = startup_grace_excused(&s->grace, (unsigned)p, in->pack[p].rx);
        if (pk->sense_ok)
            pk->last = in->pack[p];
    }
    const bool solar_ok = in->solar_rx == RX_OK && isfinite(in->solar_current_A) &&
                          in->solar_current_A >= 0 && in->solar_current_A <= SOLAR_I_MAX;
    const double solar_A = solar_ok ? in->solar_current_A : 0.0;

    /* Count with the configuration that carried the current since the last step, then judge. */
    count(s, dt_s, solar_A);
    for (int p = 0; p < BMS_PACKS; p++) {
        ocv_init(s, p, now_us);
        protect(s, p, sense_excused[p], now_us);
        s->pack[p].faults = latched_bits(&s->pack[p]);
    }
    if (!s->pref_set && s->pack[0].soc_valid && s->pack[1].soc_valid) {
        s->pref_dsg = s->pack[1].soc > s->pack[0].soc ? 1 : 0; /* the fuller pack drives first */
        s->pref_set = true;
    }

    /* Roles: a due swap flips the preference; any difference from the target starts (or retargets) a move. */
    double load_A = 0.0;

    if (s->cur_dsg != BMS_NONE && s->pack[s->cur_dsg].sense_ok)
        load_A += fabs(s->pack[s->cur_dsg].last.current_A);
    if (s->cur_chg != BMS_NONE && s->pack[s->cur_chg].sense_ok)
        load_A += fabs(s->pack[s->cur_chg].last.current_A - solar_A);
    const bool swap = swap_due(s, load_A, now_us);

    if (swap)
        s->pref_dsg = 1 - s->pref_dsg;
    int dsg, chg;

    desired(s, &dsg, &chg);
    if (dsg != BMS_NONE && chg == BMS_NONE)
        s->pref_dsg = dsg; /* the survivor keeps propulsion when the other pack comes back */
    if (dsg != s->tgt_dsg || chg != s->tgt_chg) {
        if (s->tr == BMS_TR_IDLE && dsg == s->cur_dsg && chg == s->cur_chg) {
            s->tgt_dsg = dsg;
            s->tgt_chg = chg;
        } else {
            start_transition(s, dsg, chg, swap, now_us);
        }
    }
    transition(s, now_us);

    /* Limits. */
    for (int p = 0; p < BMS_PACKS; p++) {
        bms_pack_t *pk = &s->pack[p];
        const bool usable = pk->sense_ok && healthy(s, p);

        pk->accept_A =
            usable ? bms_charge_accept_A(c, p, pk->soc, pk->last.voltage_V, pk->last.temperature_C) : 0.0;
        pk->avail_A =
            usable ? bms_discharge_avail_A(c, p, pk->soc, pk->last.voltage_V, pk->last.temperature_C) : 0.0;
    }
    limits(s, solar_A, out);

    /* Outputs. */
    int isolated = 0, up = 0;

    for (int p = 0; p < BMS_PACKS; p++) {
        const bms_pack_t *pk = &s->pack[p];
        bms_pack_out_t *po = &out->pack[p];

        po->voltage_V = pk->last.voltage_V;
        po->current_A = pk->last.current_A;
        po->temperature_C = pk->last.temperature_C;
        po->soc_pct = pk->soc_valid ? pk->soc * 100.0 : 0.0;
        po->faults = pack_faults(pk);
        po->switch_cmd = pk->sw_cmd;
        po->switch_fb = pk->last.switch_fb;
        po->role = role(s, p);
        po->charge_accept_A = pk->accept_A;
        po->discharge_avail_A = pk->avail_A;
        if (po->faults != 0)
            isolated |= 1 << p;
        if (healthy(s, p))
            up++;
    }
    out->degraded = s->in_service_once && up < BMS_PACKS;
    out->fault_code = (ecbs_bms_heartbeat_fault_code_t)isolated; /* A = 1, B = 2, both = 3 */
    if (isolated == 1 || isolated == 2) {
        const int p = isolated == 1 ? A_ : B_;

        if (pack_faults(&s->pack[p]) == BMS_F_SENSE)
            out->fault_code =
                ECBS_BMS_HEARTBEAT_FAULT_CODE_SENSE_TIMEOUT; /* the pack is out because it cannot be seen */
    }
    if (!s->in_service_once && isolated == 0)
        out->hb_state = ECBS_BMS_HEARTBEAT_STATE_INIT;
    else if (up == BMS_PACKS)
        out->hb_state = ECBS_BMS_HEARTBEAT_STATE_RUNNING;
    else if (up == 1)
        out->hb_state = ECBS_BMS_HEARTBEAT_STATE_DEGRADED;
    else
        out->hb_state = ECBS_BMS_HEARTBEAT_STATE_FAULT;
    out->fault_count = s->fault_total;
    out->regen_Ah = s->regen_Ah;
    out->regen_Wh = s->regen_Wh;
    out->solar_Ah = s->solar_Ah;
    out->solar_Wh = s->solar_Wh;
    out->swap_event = s->swap_done;
    out->swaps = s->swaps;
    out->swap_aborts = s->swap_aborts;

    persist_requests(s, now_us, out);
}
