/*
 * recorder.c - trace rows and run summaries. See recorder.h.
 */
#include "recorder.h"

#include <errno.h>
#include <math.h>
#include <string.h>

#include "fmt_fixed.h"
#include "physics.h"

void recorder_init(recorder_t *r, FILE *trace, const char *scenario, const char *mode,
                   const vehicle_params_t *veh)
{
    memset(r, 0, sizeof(*r));
    r->trace = trace;
    snprintf(r->sum.scenario, sizeof(r->sum.scenario), "%s", scenario);
    snprintf(r->sum.mode, sizeof(r->sum.mode), "%s", mode);
    r->kt_Nm_per_A = veh->kt_Nm_per_A;
    r->pack_Ah = veh->pack_Ah;
    r->e_avg_Wh_per_km = veh->e_avg_Wh_per_km;
    r->eta_c = veh->eta_c;
    r->brake_x0_m = -1.0;
    if (trace)
        fputs("t_s,v_kmh,lever_pct,throttle_pct,mode,f_total_N,f_regen_N,f_hyd_N,machine_torque_req_Nm,"
              "machine_torque_Nm,gen_bus_V,gen_bus_A,gen_power_W,kt_bus_torque_Nm,soc_a_pct,soc_b_pct,i_a_A,"
              "i_b_A,charge_pack,front_slip,faults,rear_machine_torque_Nm,rear_regen_W,f_front_N,f_rear_N,"
              "rear_slip\n",
              trace);
}

/* A trace row being written: a small buffer passed on to the FILE whenever one more number might not fit. */
typedef struct {
    FILE *trace;
    char *end;
    char buf[2 * FMT_FIXED_MAX + 2];
} row_t;

static void row_room(row_t *w)
{
    if ((size_t)(w->end - w->buf) + FMT_FIXED_MAX + 2 > sizeof(w->buf)) {
        fwrite(w->buf, 1, (size_t)(w->end - w->buf), w->trace);
        w->end = w->buf;
    }
}

/* One "%.<decimals>f," field. */
static void row_fixed(row_t *w, double x, unsigned decimals)
{
    row_room(w);
    w->end = fmt_fixed(w->end, x, decimals);
    *w->end++ = ',';
}

static void track_max(double *m, double v)
{
    if (v > *m)
        *m = v;
}

void recorder_tick(recorder_t *r, const plant_t *p, const plant_rider_t *hands, const plant_obs_t *obs,
                   int braking_for_stop)
{
    const plant_truth_t *t = &p->truth;
    run_summary_t *s = &r->sum;

    r->ticks++;
    /* Peaks from the bus (GEN_Status); the baseline's rear regen is not on the bus, so from the plant. */
    track_max(&s->peak_power_W, obs->gen_power_W);
    track_max(&s->peak_power_W, t->rear_regen_bus_W);
    track_max(&s->peak_current_A, obs->gen_bus_A);
    track_max(&s->peak_current_A, t->rear_regen_bus_A);
    track_max(&s->peak_machine_torque_Nm, obs->gen_torque_Nm);
    track_max(&s->peak_machine_torque_Nm, -t->rear_torque_Nm);
    track_max(&s->peak_rear_A, t->rear_regen_bus_A);

    /* a stop begins while moving: standing with the brake held is not another stop */
    if (braking_for_stop && r->brake_x0_m < 0.0 && t->v_mps > 0.0)
        r->brake_x0_m = t->x_m;
    if (r->brake_x0_m >= 0.0 && t->v_mps <= 0.0) {
        r->stop_dist_sum_m += t->x_m - r->brake_x0_m;
        r->stops++;
        r->brake_x0_m = -1.0;
    }

    if (r->trace == NULL)
        return;
    /* Fixed formats: the lockstep and in-process traces must match byte for byte. The row is what
     * fprintf(trace,
     * "%.3f,%.3f,%.2f,%.2f,%d,%.1f,%.1f,%.1f,%.2f,%.2f,%.2f,%.2f,%.1f,%.2f,%.3f,%.3f,%.3f,%.3f,
     * %d,%.4f,%u,%.2f,%.1f,%.1f,%.1f,%.4f\n", ...) writes, formatted by fmt_fixed.h (printf's float code
     * was a third of a traced ecbs-sim run). */
    row_t w;

    w.trace = r->trace;
    w.end = w.buf;

    row_fixed(&w, t->t_s, 3);
    row_fixed(&w, phys_mps_to_kmh(t->v_mps), 3);
    row_fixed(&w, 0.5 * (hands->lever1_pct + hands->lever2_pct), 2);
    row_fixed(&w, hands->throttle_pct, 2);
    row_room(&w);
    w.end = fmt_int(w.end, obs->mode);
    *w.end++ = ',';
    row_fixed(&w, obs->f_total_N, 1);
    row_fixed(&w, t->f_regen_N, 1);
    row_fixed(&w, t->f_hyd_N, 1);
    row_fixed(&w, obs->regen_torque_req_Nm, 2);
    row_fixed(&w, obs->gen_torque_Nm, 2);
    row_fixed(&w, obs->gen_bus_V, 2);
    row_fixed(&w, obs->gen_bus_A, 2);
    row_fixed(&w, obs->gen_power_W, 1);
    row_fixed(&w, phys_torque_Nm(r->kt_Nm_per_A, obs->gen_bus_A), 2);
    row_fixed(&w, obs->soc_pct[0], 3);
    row_fixed(&w, obs->soc_pct[1], 3);
    row_fixed(&w, p->pack[0].current_A, 3);
    row_fixed(&w, p->pack[1].current_A, 3);
    row_room(&w);
    w.end = fmt_int(w.end, obs->charge_pack);
    *w.end++ = ',';
    row_fixed(&w, t->front_slip, 4);
    row_room(&w);
    w.end = fmt_uint(w.end, (unsigned)obs->faults);
    *w.end++ = ',';
    row_fixed(&w, t->rear_torque_Nm, 2);
    row_fixed(&w, t->rear_regen_bus_W, 1);
    row_fixed(&w, t->f_front_N, 1);
    row_fixed(&w, t->f_rear_N, 1);
    row_room(&w);
    w.end = fmt_fixed(w.end, t->rear_slip, 4);
    *w.end++ = '\n';
    fwrite(w.buf, 1, (size_t)(w.end - w.buf), w.trace);
}

void recorder_finish(recorder_t *r, const plant_t *p)
{
    const plant_truth_t *t = &p->truth;
    run_summary_t *s = &r->sum;

    s->energy_Wh = t->regen_energy_Wh + t->rear_regen_energy_Wh;
    s->peak_kt_bus_torque_Nm = phys_torque_Nm(r->kt_Nm_per_A, s->peak_current_A);
    s->soc_gain_pct = r->pack_Ah > 0.0 ? 100.0 * t->regen_charge_Ah / r->pack_Ah : 0.0;
    s->soc_gain_total_pct = 0.5 * s->soc_gain_pct;
    s->range_gain_km = phys_range_gain_km(s->energy_Wh, r->e_avg_Wh_per_km);
    s->distance_km = t->x_m / 1000.0;
    s->duration_s = t->t_s;
    s->consumption_Wh_per_km = s->distance_km > 0.0 ? t->drive_energy_Wh / s->distance_km : 0.0;
    s->stop_distance_m = r->stops > 0 ? r->stop_dist_sum_m / r->stops : 0.0;
    s->events = r->stops;
    s->solar_Wh = t->solar_energy_Wh;
    s->switch_under_load = t->switch_under_load;
    s->front_energy_Wh = t->regen_energy_Wh;
    s->rear_energy_Wh = t->rear_regen_energy_Wh;
    s->brake_work_Wh = t->brake_work_Wh;
    s->lossless_bound_Wh = r->eta_c * t->brake_work_Wh;
    s->brake_kinetic_Wh = t->brake_kinetic_Wh;
    s->drive_energy_Wh = t->drive_energy_Wh;
    double impulse = t->front_brake_Ns + t->rear_brake_Ns;
    s->front_brake_share = impulse > 0.0 ? t->front_brake_Ns / impulse : 0.0;
    s->front_locks = t->front_locks;
    s->rear_locks = t->rear_locks;
    for (int k = 0; k < 2; k++)
        s->soc_true_pct[k] = 100.0 * p->pack[k].soc;
    if (r->trace)
        fflush(r->trace);
}

void recorder_note_bms_soc(recorder_t *r, const plant_obs_t *obs)
{
    r->sum.soc_bms_pct[0] = obs->soc_pct[0];
    r->sum.soc_bms_pct[1] = obs->soc_pct[1];
}

void recorder_print_json(const run_summary_t *s, FILE *out)
{
    fprintf(out,
            "{\"scenario\": \"%s\", \"mode\": \"%s\", \"energy_Wh\": %.4f, \"peak_power_W\": %.1f, "
            "\"peak_current_A\": %.2f, \"peak_kt_bus_torque_Nm\": %.2f, \"peak_machine_torque_Nm\": %.2f, "
            "\"soc_gain_pct\": %.4f, \"soc_gain_total_pct\": %.4f, \"range_gain_km\": %.4f, "
            "\"consumption_Wh_per_km\": %.3f, \"stop_distance_m\": %.3f, \"distance_km\": %.4f, "
            "\"duration_s\": %.2f, \"events\": %d, \"solar_Wh\": %.4f, \"switch_under_load\": %u, "
            "\"front_energy_Wh\": %.4f, \"rear_energy_Wh\": %.4f, \"peak_rear_A\": %.2f, "
            "\"brake_work_Wh\": %.4f, \"lossless_bound_Wh\": %.4f, \"brake_kinetic_Wh\": %.4f, "
            "\"drive_energy_Wh\": %.4f, \"front_brake_share\": %.4f, "
            "\"front_locks\": %u, \"rear_locks\": %u, "
            "\"soc_true_a_pct\": %.4f, \"soc_true_b_pct\": %.4f, \"soc_bms_a_pct\": %.4f, \"soc_bms_b_pct\": "
            "%.4f}",
            s->scenario, s->mode, s->energy_Wh, s->peak_power_W, s->peak_current_A, s->peak_kt_bus_torque_Nm,
            s->peak_machine_torque_Nm, s->soc_gain_pct, s->soc_gain_total_pct, s->range_gain_km,
            s->consumption_Wh_per_km, s->stop_distance_m, s->distance_km, s->duration_s, s->events,
            s->solar_Wh, (unsigned)s->switch_under_load, s->front_energy_Wh, s->rear_energy_Wh,
            s->peak_rear_A, s->brake_work_Wh, s->lossless_bound_Wh, s->brake_kinetic_Wh, s->drive_energy_Wh,
            s->front_brake_share, (unsigned)s->front_locks, (unsigned)s->rear_locks, s->soc_true_pct[0],
            s->soc_true_pct[1], s->soc_bms_pct[0], s->soc_bms_pct[1]);
}

void recorder_print_table_header(FILE *out)
{
    fprintf(out, "%-18s %-14s %10s %9s %8s %8s %9s %8s %8s %8s\n", "scenario", "mode", "energy_Wh", "peak_W",
            "peak_A", "ktI_Nm", "mach_Nm", "soc_%", "range_km", "stop_m");
}

void recorder_print_table_row(const run_summary_t *s, FILE *out)
{
    fprintf(out, "%-18s %-14s %10.4f %9.1f %8.2f %8.2f %9.2f %8.4f %8.4f %8.2f\n", s->scenario, s->mode,
            s->energy_Wh, s->peak_power_W, s->peak_current_A, s->peak_kt_bus_torque_Nm,
            s->peak_machine_torque_Nm, s->soc_gain_pct, s->range_gain_km, s->stop_distance_m);
}

int recorder_report(const run_summary_t *s, FILE *out, const char *json_path)
{
    recorder_print_table_header(out);
    recorder_print_table_row(s, out);
    if (json_path == NULL)
        return 0;
    FILE *f = fopen(json_path, "w");

    if (f == NULL)
        return -errno;
    recorder_print_json(s, f);
    fputc('\n', f);
    return fclose(f) == 0 ? 0 : -errno;
}
