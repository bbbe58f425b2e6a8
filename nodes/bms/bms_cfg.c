/*
 * bms_cfg.c - the [bms] parameter table, its defaults and cross-checks.
 *
 * Pack-specific keys carry the pack's letter as prefix (a_ov_V, b_ov_V), so
 * packs of different capacity or chemistry limits can be mixed. The Table IV
 * numbers (pack capacity) are not repeated here: a capacity of 0 means
 * "[vehicle] pack_Ah".
 */
#include <errno.h>
#include <stddef.h>
#include <stdio.h>

#include "bms.h"
#include "errmsg.h"
#include "startup_grace.h"

#define GEN_ROW(nm, field, dflt, lo, hi, lo_open, hlp)                                            \
    {                                                                                             \
        .section = "bms", .name = nm, .type = PARAM_DOUBLE, .offset = offsetof(bms_cfg_t, field), \
        .def = dflt, .min = lo, .max = hi, .min_open = lo_open, .help = hlp                       \
    }
#define INT_ROW(nm, field, dflt, lo, hi, hlp)                                                               \
    {                                                                                                       \
        .section = "bms", .name = nm, .type = PARAM_INT, .offset = offsetof(bms_cfg_t, field), .def = dflt, \
        .min = lo, .max = hi, .help = hlp                                                                   \
    }

/* One pack's rows; P is the letter prefix as a string, I its index. */
#define PACK_ROW(P, I, nm, field, dflt, lo, hi, lo_open, hlp)                                               \
    {                                                                                                       \
        .section = "bms", .name = P nm, .type = PARAM_DOUBLE, .offset = offsetof(bms_cfg_t, pack[I].field), \
        .def = dflt, .min = lo, .max = hi, .min_open = lo_open, .help = hlp                                 \
    }
#define PACK_ROWS(P, I, L)                                                                                   \
    PACK_ROW(P, I, "capacity_Ah", capacity_Ah, 0, 0, 1000, false,                                            \
             "pack " L " capacity, Ah; 0 = [vehicle] pack_Ah"),                                              \
        PACK_ROW(P, I, "ov_V", ov_V, 85.0, 0, 1000, true, "pack " L " over-voltage trip, V"),                \
        PACK_ROW(P, I, "uv_V", uv_V, 60.0, 0, 1000, true, "pack " L " under-voltage trip, V"),               \
        PACK_ROW(P, I, "v_hyst_V", v_hyst_V, 1.0, 0, 100, false, "pack " L " voltage trip hysteresis, V"),   \
        PACK_ROW(P, I, "oc_chg_A", oc_chg_A, 90.0, 0, 1000, true, "pack " L " charge over-current trip, A"), \
        PACK_ROW(P, I, "oc_dsg_A", oc_dsg_A, 250.0, 0, 1000, true,                                           \
                 "pack " L " discharge over-current trip, A"),                                               \
        PACK_ROW(P, I, "i_hyst_A", i_hyst_A, 10.0, 0, 500, false, "pack " L " current trip hysteresis, A"),  \
        PACK_ROW(P, I, "ot_C", ot_C, 60.0, -50, 150, false, "pack " L " over-temperature trip, degC"),       \
        PACK_ROW(P, I, "ut_C", ut_C, -20.0, -50, 150, false, "pack " L " under-temperature trip, degC"),     \
        PACK_ROW(P, I, "t_hyst_C", t_hyst_C, 5.0, 0, 50, false,                                              \
                 "pack " L " temperature trip hysteresis, degC"),                                            \
        PACK_ROW(P, I, "chg_crate", chg_crate, 2.0, 0, 20, false, "pack " L " charge C-rate cap, 1/h"),      \
        PACK_ROW(P, I, "chg_soc_derate_pct", chg_soc_derate_pct, 80.0, 0, 100, false,                        \
                 "pack " L " full charge acceptance up to this SOC, %"),                                     \
        PACK_ROW(P, I, "chg_soc_full_pct", chg_soc_full_pct, 95.0, 0, 100, false,                            \
                 "pack " L " charge acceptance zero at this SOC, %"),                                        \
        PACK_ROW(P, I, "chg_max_V", chg_max_V, 84.0, 0, 1000, true,                                          \
                 "pack " L " charge voltage ceiling (ChargeVoltageMax), V"),                                 \
        PACK_ROW(P, I, "chg_band_V", chg_band_V, 2.0, 0, 100, true,                                          \
                 "pack " L " acceptance tapers to zero over this last stretch below chg_max_V, V"),          \
        PACK_ROW(P, I, "chg_tmin_C", chg_tmin_C, 0.0, -50, 150, false,                                       \
                 "pack " L " charge window low edge, degC"),                                                 \
        PACK_ROW(P, I, "chg_tmax_C", chg_tmax_C, 45.0, -50, 150, false,                                      \
                 "pack " L " charge window high edge, degC"),                                                \
        PACK_ROW(P, I, "dsg_crate", dsg_crate, 5.0, 0, 50, false, "pack " L " discharge C-rate cap, 1/h"),   \
        PACK_ROW(P, I, "dsg_soc_min_pct", dsg_soc_min_pct, 5.0, 0, 100, false,                               \
                 "pack " L " discharge limit zero at and below this SOC, %"),                                \
        PACK_ROW(P, I, "dsg_soc_derate_pct", dsg_soc_derate_pct, 10.0, 0, 100, false,                        \
                 "pack " L " full discharge limit from this SOC up, %"),                                     \
        PACK_ROW(P, I, "dsg_band_V", dsg_band_V, 5.0, 0, 100, true,                                          \
                 "pack " L " discharge limit tapers to zero over this stretch above uv_V, V"),               \
        PACK_ROW(P, I, "dsg_tmin_C", dsg_tmin_C, -15.0, -50, 150, false,                                     \
                 "pack " L " discharge window low edge, degC"),                                              \
        PACK_ROW(P, I, "dsg_tmax_C", dsg_tmax_C, 55.0, -50, 150, false,                                      \
                 "pack " L " discharge window high edge, degC"),                                             \
        PACK_ROW(P, I, "t_band_C", t_band_C, 5.0, 0, 50, true,                                               \
                 "pack " L " limits taper to zero over this far inside each window edge, degC")

const param_def_t bms_param_defs[] = {
    GEN_ROW("swap_band_pct", swap_band_pct, 2.0, 0, 50, true,
            "swap when SOC(discharge) < SOC(charge) - band, %"),
    GEN_ROW("swap_current_max_A", swap_current_max_A, 5.0, 0, 500, true,
            "a swap waits for the load current to stay below this, A"),
    GEN_ROW("swap_hold_ms", swap_hold_ms, 2000, 0, 600000, false, "... for this long, ms"),
    GEN_ROW("swap_dwell_s", swap_dwell_s, 60, 0, 86400, false,
            "minimum time between swaps (and after start), s"),
    GEN_ROW("switch_open_max_A", switch_open_max_A, 2.0, 0, 100, true,
            "a switch opens only below this current, A"),
    GEN_ROW("ramp_timeout_ms", ramp_timeout_ms, 1000, 0, 60000, true,
            "swap aborted if the current has not fallen within this, ms"),
    GEN_ROW("fault_open_timeout_ms", fault_open_timeout_ms, 200, 0, 60000, false,
            "a faulted pack's switch opens after this even under load, ms"),
    GEN_ROW("switch_timeout_ms", switch_timeout_ms, 500, 0, 60000, true,
            "switch feedback must follow the command within this, ms"),
    GEN_ROW("fallback_min_A", fallback_min_A, 1.0, 0, 100, false,
            "a pack accepting less than this cannot accept: charge falls back to the other, A"),
    GEN_ROW("v_debounce_ms", v_debounce_ms, 500, 0, 60000, false, "OV/UV debounce, ms"),
    GEN_ROW("i_debounce_ms", i_debounce_ms, 100, 0, 60000, false, "over-current debounce, ms"),
    GEN_ROW("t_debounce_ms", t_debounce_ms, 2000, 0, 600000, false, "OT/UT debounce, ms"),
    GEN_ROW("sense_debounce_ms", sense_debounce_ms, 100, 0, 60000, false,
            "pack sensing lost or invalid this long -> SENSE fault, ms"),
    GEN_ROW("fault_recover_ms", fault_recover_ms, 5000, 0, 3600000, false,
            "a latched fault clears after its condition has been clear (pack open) this long, ms"),
    GEN_ROW("sense_recover_ms", sense_recover_ms, 500, 0, 3600000, false,
            "a SENSE fault clears after valid sensing for this long, ms"),
    STARTUP_GRACE_ROW("bms", bms_cfg_t),
    INT_ROW("fault_max_recoveries", fault_max_recoveries, 3, 0, 1000,
            "recoveries per fault kind and pack before it stays latched until restart"),
    INT_ROW("cells_series", cells_series, 20, 1, 1000,
            "cells in series per pack (20 NMC cells = 72 V nominal)"),
    GEN_ROW("rest_current_max_A", rest_current_max_A, 1.0, 0, 100, false,
            "a pack is resting at or below this current (OCV initialisation), A"),
    GEN_ROW("rest_ms", rest_ms, 500, 0, 3600000, false, "... for this long, ms"),
    GEN_ROW("soc_init_pct", soc_init_pct, -1, -1, 100, false,
            "without a valid state file: -1 = SOC from the rested OCV; 0..100 = start both packs here, %"),
    GEN_ROW("persist_interval_ms", persist_interval_ms, 2000, 10, 3600000, false,
            "state file written this often (durable: what a power loss loses at most), ms"),
    GEN_ROW("journal_soc_pct", journal_soc_pct, 0.002, 0, 1, false,
            "journal entry when a SOC moved this much (what a kill -9 loses at most; 0 = every change), %"),
    PACK_ROWS("a_", 0, "A"),
    PACK_ROWS("b_", 1, "B"),
};

const size_t bms_param_count = sizeof(bms_param_defs) / sizeof(bms_param_defs[0]);

void bms_cfg_default(bms_cfg_t *cfg)
{
    vehicle_params_default(&cfg->veh);
    params_defaults(bms_param_defs, bms_param_count, cfg);
}

int bms_cfg_check(const bms_cfg_t *cfg, char *err, size_t err_len)
{
    static const char letter[BMS_PACKS] = { 'a', 'b' };

    for (int i = 0; i < BMS_PACKS; i++) {
        const bms_pack_cfg_t *p = &cfg->pack[i];
        const char c = letter[i];

        if (bms_capacity_Ah(cfg, i) <= 0)
            return errmsg(err, err_len, -EINVAL,
                          "[bms] %c_capacity_Ah = 0 and [vehicle] pack_Ah = %g: no capacity", c,
                          cfg->veh.pack_Ah);
        if (!(p->uv_V + p->v_hyst_V < p->ov_V - p->v_hyst_V))
            return errmsg(err, err_len, -EINVAL,
                          "[bms] %c_uv_V = %g + %c_v_hyst_V must stay below %c_ov_V = %g - %c_v_hyst_V", c,
                          p->uv_V, c, c, p->ov_V, c);
        if (!(p->chg_max_V <= p->ov_V - p->v_hyst_V))
            return errmsg(err, err_len, -EINVAL,
                          "[bms] %c_chg_max_V = %g must not exceed %c_ov_V - %c_v_hyst_V = %g", c,
                          p->chg_max_V, c, c, p->ov_V - p->v_hyst_V);
        if (!(p->chg_max_V - p->chg_band_V > p->uv_V + p->dsg_band_V))
            return errmsg(
                err, err_len, -EINVAL,
                "[bms] %c_chg_max_V - %c_chg_band_V = %g must be above %c_uv_V + %c_dsg_band_V = %g", c, c,
                p->chg_max_V - p->chg_band_V, c, c, p->uv_V + p->dsg_band_V);
        if (!(p->i_hyst_A < p->oc_chg_A && p->i_hyst_A < p->oc_dsg_A))
            return errmsg(err, err_len, -EINVAL,
                          "[bms] %c_i_hyst_A = %g must be below %c_oc_chg_A and %c_oc_dsg_A", c, p->i_hyst_A,
                          c, c);
        if (!(p->ut_C + p->t_hyst_C < p->ot_C - p->t_hyst_C))
            return errmsg(err, err_len, -EINVAL,
                          "[bms] %c_ut_C + %c_t_hyst_C must stay below %c_ot_C - %c_t_hyst_C", c, c, c, c);
        if (!(p->chg_soc_derate_pct < p->chg_soc_full_pct))
            return errmsg(err, err_len, -EINVAL,
                          "[bms] %c_chg_soc_derate_pct = %g must be below %c_chg_soc_full_pct = %g", c,
                          p->chg_soc_derate_pct, c, p->chg_soc_full_pct);
        if (!(p->dsg_soc_min_pct < p->dsg_soc_derate_pct))
            return errmsg(err, err_len, -EINVAL,
                          "[bms] %c_dsg_soc_min_pct = %g must be below %c_dsg_soc_derate_pct = %g", c,
                          p->dsg_soc_min_pct, c, p->dsg_soc_derate_pct);
        if (!(p->chg_tmin_C + 2 * p->t_band_C <= p->chg_tmax_C))
            return errmsg(err, err_len, -EINVAL,
                          "[bms] %c_chg_tmin_C .. %c_chg_tmax_C must be at least 2 * %c_t_band_C wide", c, c,
                          c);
        if (!(p->dsg_tmin_C + 2 * p->t_band_C <= p->dsg_tmax_C))
            return errmsg(err, err_len, -EINVAL,
                          "[bms] %c_dsg_tmin_C .. %c_dsg_tmax_C must be at least 2 * %c_t_band_C wide", c, c,
                          c);
        if (!(p->chg_tmin_C >= p->ut_C && p->chg_tmax_C <= p->ot_C && p->dsg_tmin_C >= p->ut_C &&
              p->dsg_tmax_C <= p->ot_C))
            return errmsg(err, err_len, -EINVAL,
                          "[bms] %c_chg_t*/%c_dsg_t* windows must lie within %c_ut_C .. %c_ot_C", c, c, c, c);
    }
    if (!(cfg->rest_current_max_A <= cfg->switch_open_max_A))
        return errmsg(err, err_len, -EINVAL,
                      "[bms] rest_current_max_A = %g must not exceed switch_open_max_A = %g",
                      cfg->rest_current_max_A, cfg->switch_open_max_A);
    return 0;
}
