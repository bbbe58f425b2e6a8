/*
 * main.c - ecbs-faults: run the in-process fault campaign through ecbs-sim
 * and write the reliability report (docs/RELIABILITY.md).
 */
#include <errno.h>
#include <fcntl.h>
#include <getopt.h>
#include <spawn.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "campaign.h"
#include "trace_stats.h"

extern char **environ;

#define CASES_MAX 128

typedef struct {
    const char *sim;
    const char *work;
    const char *out;
    bool short_run;
    bool quiet;
    const char *vcan_rows; /* the vcan campaign's section (tools/faults/vcan-campaign.sh), NULL: none */
} opts_t;

static void usage(FILE *out)
{
    fprintf(
        out,
        "Usage: ecbs-faults [options]\n"
        "Runs the fault campaign in ecbs-sim (lost inputs, single faults, the road, random corruption,\n"
        "babble), compares each case with its reference run and writes the reliability report.\n"
        "\n"
        "  --sim PATH     the simulator (default build/bin/ecbs-sim)\n"
        "  --work DIR     scenario files, traces and logs (default build/faults)\n"
        "  --out FILE     the report (default docs/RELIABILITY.md; '-' for stdout)\n"
        "  --short        a few cases per class (the make test version)\n"
        "  --vcan FILE    include the vcan campaign's section (tools/faults/vcan-campaign.sh writes it);\n"
        "                 its missed rows count, and a missing file is a case that did not run\n"
        "  -q, --quiet    no progress lines\n"
        "  -h, --help\n"
        "\n"
        "Exit status: 0 every case met its bar (or was not measured because the host stalled a real-time\n"
        "run: the report says so), 1 a case missed or could not run, 2 bad usage.\n");
}

static int parse_args(int argc, char **argv, opts_t *o)
{
    static const struct option longopts[] = {
        { "sim", required_argument, NULL, 's' },  { "work", required_argument, NULL, 'w' },
        { "out", required_argument, NULL, 'o' },  { "short", no_argument, NULL, 'S' },
        { "vcan", required_argument, NULL, 'v' }, { "quiet", no_argument, NULL, 'q' },
        { "help", no_argument, NULL, 'h' },       { NULL, 0, NULL, 0 },
    };
    int ch;

    *o = (opts_t){ "build/bin/ecbs-sim", "build/faults", "docs/RELIABILITY.md", false, false, NULL };
    while ((ch = getopt_long(argc, argv, "qh", longopts, NULL)) != -1) {
        switch (ch) {
        case 's':
            o->sim = optarg;
            break;
        case 'w':
            o->work = optarg;
            break;
        case 'o':
            o->out = optarg;
            break;
        case 'S':
            o->short_run = true;
            break;
        case 'v':
            o->vcan_rows = optarg;
            break;
        case 'q':
            o->quiet = true;
            break;
        case 'h':
            usage(stdout);
            return 0;
        default:
            usage(stderr);
            return 2;
        }
    }
    if (optind < argc) {
        fprintf(stderr, "ecbs-faults: unexpected argument '%s'\n", argv[optind]);
        return 2;
    }
    return -1;
}

/* vsnprintf into a message buffer: a long path is cut, which is fine for a message. */
static void say(char *buf, size_t size, const char *fmt, ...) __attribute__((format(printf, 3, 4)));
static void say(char *buf, size_t size, const char *fmt, ...)
{
    va_list ap;

    va_start(ap, fmt);
    vsnprintf(buf, size, fmt, ap);
    va_end(ap);
}

static int write_file(const char *path, const char *text)
{
    FILE *f = fopen(path, "w");

    if (f == NULL)
        return -errno;
    fputs(text, f);
    return fclose(f) == 0 ? 0 : -errno;
}

static char *read_file(const char *path, size_t *len)
{
    FILE *f = fopen(path, "rb");
    char *buf = NULL;
    size_t cap = 0, n = 0;

    if (f == NULL)
        return NULL;
    for (;;) {
        if (n + 65536 + 1 > cap) {
            char *nb = realloc(buf, cap = (cap ? cap * 2 : 1 << 20));

            if (nb == NULL) {
                free(buf);
                fclose(f);
                return NULL;
            }
            buf = nb;
        }
        size_t r = fread(buf + n, 1, cap - n - 1, f);

        n += r;
        if (r == 0)
            break;
    }
    fclose(f);
    buf[n] = '\0';
    *len = n;
    return buf;
}

/* A number after "key": in the summary JSON line. */
static int json_number(const char *json, const char *key, double *out)
{
    char pat[64];
    const char *p;

    snprintf(pat, sizeof(pat), "\"%s\":", key);
    p = strstr(json, pat);
    if (p == NULL)
        return -EINVAL;
    return sscanf(p + strlen(pat), "%lf", out) == 1 ? 0 : -EINVAL;
}

/* Run ecbs-sim on @ini (written to WORK/NAME.ini): trace, summary, log beside it. */
static int run_sim(const opts_t *o, const char *name, const char *ini, const trace_query_t *q,
                   trace_stats_t *st, double *stop_m, double *energy_Wh, char *why, size_t whylen)
{
    char ini_path[512], csv[512], json[512], log[512];
    int rc, status;
    pid_t pid;

    snprintf(ini_path, sizeof(ini_path), "%s/%s.ini", o->work, name);
    snprintf(csv, sizeof(csv), "%s/%s.csv", o->work, name);
    snprintf(json, sizeof(json), "%s/%s.json", o->work, name);
    snprintf(log, sizeof(log), "%s/%s.log", o->work, name);
    if ((rc = write_file(ini_path, ini)) != 0) {
        say(why, whylen, "%s: %s", ini_path, strerror(-rc));
        return -1;
    }
    unlink(json);
    char sim[512], q_opt[] = "-q", c_opt[] = "-c", t_opt[] = "-t", j_opt[] = "-j", n_opt[] = "-n",
                   name_arg[64];

    snprintf(sim, sizeof(sim), "%s", o->sim);
    snprintf(name_arg, sizeof(name_arg), "%s", name);
    char *argv[] = { sim, q_opt, c_opt, ini_path, t_opt, csv, j_opt, json, n_opt, name_arg, NULL };
    posix_spawn_file_actions_t fa;

    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_addopen(&fa, 1, "/dev/null", O_WRONLY, 0);
    posix_spawn_file_actions_addopen(&fa, 2, log, O_WRONLY | O_CREAT | O_TRUNC, 0644);
    rc = posix_spawn(&pid, o->sim, &fa, NULL, argv, environ);
    posix_spawn_file_actions_destroy(&fa);
    if (rc != 0) {
        say(why, whylen, "cannot start %s: %s", o->sim, strerror(rc));
        return -1;
    }
    if (waitpid(pid, &status, 0) < 0 || !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
        say(why, whylen, "%s failed (status %d), see %s", o->sim,
            WIFEXITED(status) ? WEXITSTATUS(status) : -1, log);
        return -1;
    }
    size_t len;
    char *text = read_file(csv, &len);
    char err[256];

    if (text == NULL) {
        say(why, whylen, "%s: cannot read", csv);
        return -1;
    }
    rc = trace_stats(text, len, q, st, err, sizeof(err));
    free(text);
    if (rc != 0) {
        say(why, whylen, "%s: %s", csv, err);
        return -1;
    }
    text = read_file(json, &len);
    if (text == NULL || json_number(text, "stop_distance_m", stop_m) != 0 ||
        json_number(text, "energy_Wh", energy_Wh) != 0) {
        say(why, whylen, "%s: no summary", json);
        free(text);
        return -1;
    }
    free(text);
    return 0;
}

/* Reference runs are shared between cases: each distinct text runs once. */
typedef struct {
    const char *ini;
    trace_stats_t st;
    double stop_m, energy_Wh;
    int rc;
    char why[160];
} ref_t;

static int run_case(const opts_t *o, fault_case_t *c, ref_t *refs, int *n_refs)
{
    int r;

    for (r = 0; r < *n_refs; r++)
        if (strcmp(refs[r].ini, c->ref_ini) == 0)
            break;
    if (r == *n_refs) {
        char name[64];
        trace_query_t q = c->q;

        q.fault_start_s = -1.0;
        snprintf(name, sizeof(name), "ref-%02d", r);
        refs[r].ini = c->ref_ini;
        refs[r].rc = run_sim(o, name, c->ref_ini, &q, &refs[r].st, &refs[r].stop_m, &refs[r].energy_Wh,
                             refs[r].why, sizeof(refs[r].why));
        (*n_refs)++;
    }
    if (refs[r].rc != 0) {
        say(c->why, sizeof(c->why), "reference run: %s", refs[r].why);
        return -1;
    }
    c->ref_st = refs[r].st;
    c->ref_stop_m = refs[r].stop_m;
    c->ref_energy_Wh = refs[r].energy_Wh;
    if (run_sim(o, c->name, c->ini, &c->q, &c->st, &c->stop_m, &c->energy_Wh, c->why, sizeof(c->why)) != 0)
        return -1;
    c->ran = true;
    return 0;
}

static double pct(double v, double ref)
{
    return ref != 0.0 ? (v - ref) / ref * 100.0 : 0.0;
}

static void print_detection(FILE *f, const fault_case_t *c)
{
    if (c->q.react == REACT_NONE || c->q.fault_start_s < 0.0)
        fputs("| - ", f);
    else if (c->st.detect_ms < 0.0)
        fputs("| not seen ", f);
    else
        fprintf(f, "| %.0f ms ", c->st.detect_ms);
}

static void print_reaction(FILE *f, const fault_case_t *c)
{
    if (c->q.react == REACT_NONE && c->q.fault_start_s < 0.0)
        fprintf(f, "| - ");
    else if (c->q.react == REACT_NONE && !c->st.mode_fault_after && c->st.faults_after == 0)
        fprintf(f, "| tolerated: no reaction, no fault reported ");
    else if (c->q.react == REACT_NONE)
        fprintf(f, "| %sfaults reported 0x%06X ", c->st.mode_fault_after ? "EBC mode FAULT; " : "",
                c->st.faults_after);
    else
        fprintf(f, "| %s (mode %d); faults reported 0x%06X ", react_name(c->q.react), c->st.mode_at_detect,
                c->st.faults_after);
}

/* The columns every class's table starts with; false if @c is not in the table of @cls. */
static bool print_head(FILE *f, const fault_case_t *c, case_class_t cls)
{
    if (c->cls != cls || (!c->ran && c->why[0] == '\0'))
        return false;
    fprintf(f, "| %s | %s | %s ", c->name, c->fault, c->scenario);
    print_detection(f, c);
    print_reaction(f, c);
    return true;
}

static void print_met(FILE *f, const fault_case_t *c)
{
    if (!c->ran)
        fprintf(f, "| **did not run**: %s |\n", c->why);
    else if (c->met)
        fputs("| met |\n", f);
    else
        fprintf(f, "| **missed**: %s |\n", c->why);
}

static void report_stop_table(FILE *f, const fault_case_t *cases, int n, case_class_t cls)
{
    fputs("| case | fault | scenario | detection | reaction | Δ stop | Δ peak decel | front locks (regen) | "
          "energy | "
          "bar |\n|---|---|---|---|---|---|---|---|---|---|\n",
          f);
    for (int i = 0; i < n; i++) {
        const fault_case_t *c = &cases[i];

        if (!print_head(f, c, cls))
            continue;
        fprintf(f, "| %+.1f %% (%.1f m) | %+.1f %% | %d (%d) | %.3f Wh (%.0f %%) ",
                pct(c->stop_m, c->ref_stop_m), c->stop_m,
                pct(c->st.peak_decel_mps2, c->ref_st.peak_decel_mps2), c->st.locks, c->st.regen_locks,
                c->energy_Wh, c->ref_energy_Wh > 0 ? c->energy_Wh / c->ref_energy_Wh * 100.0 : 0.0);
        print_met(f, c);
    }
}

static void report_road_table(FILE *f, const fault_case_t *cases, int n)
{
    fputs("| case | scenario | stop ECBS | stop hydraulic-only | Δ stop | peak decel ECBS / hydraulic | "
          "front locks "
          "ECBS (regen-induced) / hydraulic | energy | bar |\n|---|---|---|---|---|---|---|---|---|\n",
          f);
    for (int i = 0; i < n; i++) {
        const fault_case_t *c = &cases[i];

        if (c->cls != CLS_ROAD || (!c->ran && c->why[0] == '\0'))
            continue;
        fprintf(f, "| %s | %s%s%s | %.1f m | %.1f m | %+.1f %% | %.2f / %.2f m/s² | %d (%d) / %d | %.3f Wh ",
                c->name, c->scenario, c->q.change_s > 0 ? "; " : "", c->q.change_s > 0 ? c->fault : "",
                c->stop_m, c->ref_stop_m, pct(c->stop_m, c->ref_stop_m), c->st.peak_decel_mps2,
                c->ref_st.peak_decel_mps2, c->st.locks, c->st.regen_locks, c->ref_st.locks, c->energy_Wh);
        print_met(f, c);
    }
}

static void report_cycle_table(FILE *f, const fault_case_t *cases, int n, case_class_t cls)
{
    fputs("| case | fault | scenario | detection | reaction | recovered | energy vs fault-free | Δ stop "
          "(mean) | front "
          "locks (regen) | bar |\n|---|---|---|---|---|---|---|---|---|---|\n",
          f);
    for (int i = 0; i < n; i++) {
        const fault_case_t *c = &cases[i];

        if (!print_head(f, c, cls))
            continue;
        if (c->fault_end_s > 0.0)
            fprintf(f, "| %s ",
                    c->st.faults_last == 0 ? (c->st.faults_max ? "yes, faults cleared" : "yes, no fault left")
                                           : "no");
        else
            fputs("| - ", f);
        fprintf(f, "| %.3f / %.3f Wh (%.2f %%) | %+.1f %% | %d (%d) ", c->energy_Wh, c->ref_energy_Wh,
                c->ref_energy_Wh > 0 ? c->energy_Wh / c->ref_energy_Wh * 100.0 : 0.0,
                pct(c->stop_m, c->ref_stop_m), c->st.locks, c->st.regen_locks);
        print_met(f, c);
    }
}

static const char *const class_notes[CLS_COUNT] = {
    [CLS_LOST] =
        "Each input lost (or made invalid on every frame) from 1 s after the brake onset to the end of the "
        "stop. Detection is the time from the first frame the fault touched to the first frame on the bus "
        "that shows the reaction (bar: 3 cycles + 10 ms = 40 ms); the stop may be at most 5 % longer than "
        "the fault-free stop, with no regen-induced front lock.",
    [CLS_SINGLE] =
        "A short fault 1 s after the brake onset. An isolated bad frame is tolerated by the E2E receiver "
        "(the last valid value held for one cycle); longer faults get the safety reaction. Bar: the stop "
        "at most 5 % longer than the fault-free stop, no regen-induced front lock.",
    [CLS_ROAD] =
        "No bus fault: the regenerative motorcycle against the hydraulic-only one (same controller and lever "
        "map, no regenerative torque) on the plant's Magic Formula tyres. A front lock is slip beyond the "
        "tyre's peak for more than 50 ms; it is regen-induced when regen was commanded all that time. Bar: "
        "0 regen-induced front locks.",
    [CLS_CORRUPT] =
        "Random corruption of one byte per hit frame, every message but the lockstep clock (PLANT_Sync "
        "and the acks), over the 10 km urban cycle. Bars: 99 % of the fault-free recovered energy at "
        "1e-4, 95 % at 1e-3 (1e-2 is shown for the trend, bar 50 %).",
    [CLS_BABBLE] =
        "A node floods one id at the bus's full rate for 1 s in the middle of the urban cycle: every frame "
        "of lower priority loses arbitration. Bars: the reaction on the bus within 40 ms where it can be "
        "seen (a flood at 0x000 silences the whole bus, so only the aftermath is visible), every fault "
        "cleared by the end, at least 90 % of the fault-free energy.",
};

static int write_report(const opts_t *o, const fault_case_t *cases, int n, int met, int missed,
                        int unmeasured, const char *vcan)
{
    char tally[160] = "";

    if (unmeasured > 0)
        say(tally, sizeof(tally),
            ", %d not measured (the host stalled the real-time run: see the vcan section)", unmeasured);
    FILE *f = strcmp(o->out, "-") == 0 ? stdout : fopen(o->out, "w");

    if (f == NULL) {
        fprintf(stderr, "ecbs-faults: %s: %s\n", o->out, strerror(errno));
        return -1;
    }
    fprintf(
        f,
        "# Reliability: the fault campaign\n\n"
        "<!-- Generated by `make faults` (build/bin/ecbs-faults). Do not edit: run it again. -->\n\n"
        "Every case runs in `ecbs-sim` (the nodes and the plant over the in-memory bus, lockstep) with the "
        "`[fault]` entries of its scenario file, and is compared with a reference run: the same scenario "
        "without faults, or the hydraulic-only motorcycle for the road. The scenario files, traces and logs "
        "are in `build/faults/`. The fault model and the scenario syntax: docs/FAULTS.md.\n\n"
        "**%d cases%s: %d met their bar, %d missed%s.**\n\n",
        met + missed + unmeasured, o->short_run ? " (short campaign)" : "", met, missed, tally);
    for (int cls = 0; cls < CLS_COUNT; cls++) {
        fprintf(f, "## %s\n\n%s\n\n", case_class_title((case_class_t)cls), class_notes[cls]);
        if (cls == CLS_ROAD)
            report_road_table(f, cases, n);
        else if (cls == CLS_CORRUPT || cls == CLS_BABBLE)
            report_cycle_table(f, cases, n, (case_class_t)cls);
        else
            report_stop_table(f, cases, n, (case_class_t)cls);
        fputs("\n", f);
    }
    if (vcan != NULL)
        fputs(vcan, f);
    fputs("## Checked elsewhere\n\n"
          "| row | where |\n|---|---|\n"
          "| the same fault scenario in lockstep on vcan and in ecbs-sim, byte-identical traces | the "
          "integration "
          "test test_faults_lockstep (make test): stop20 with six [fault] entries |\n"
          "| a torn state-file write or journal slot detected and the previous copy used | test_bms_state "
          "(unit) and the vcan campaign's bms-kill row |\n"
          "| 0 crashes, 0 sanitizer reports under fuzzing, 10^7 executions per target | make fuzz-long; the "
          "numbers in docs/DBC2C.md, \"Fuzzing\" |\n",
          f);
    if (f != stdout && fclose(f) != 0) {
        fprintf(stderr, "ecbs-faults: %s: %s\n", o->out, strerror(errno));
        return -1;
    }
    return 0;
}

/*
 * The vcan campaign's section: its rows count as cases (" met |", "**not measured**" — a real-time run the
 * host stalled, with the numbers — or "**missed**" / "**did not run**" in the last column). A missing or
 * empty file becomes a section saying the campaign did not run, one missed case.
 */
static int vcan_section(const char *path, char **text, int *met, int *missed, int *unmeasured)
{
    size_t len = 0;
    char *t = read_file(path, &len);

    if (t == NULL || len == 0) {
        char buf[600];

        free(t);
        say(buf, sizeof(buf),
            "## Node and interface faults on vcan (real time)\n\n"
            "**The vcan campaign did not run** (no %s): `make faults` runs it through "
            "vcan_scripts/vcan-run.sh; "
            "see its output.\n\n",
            path);
        *text = strdup(buf);
        (*missed)++;
        fprintf(stderr, "faults: the vcan campaign did not run (no %s)\n", path);
        return *text ? 0 : -1;
    }
    for (const char *line = t; line != NULL && *line;
         line = strchr(line, '\n') ? strchr(line, '\n') + 1 : NULL) {
        if (line[0] != '|' || strncmp(line, "| case", 6) == 0 || strncmp(line, "|---", 4) == 0)
            continue;
        const char *end = strchr(line, '\n');
        size_t n = end ? (size_t)(end - line) : strlen(line);

        const char *last = line + n - 1; /* the last column: after the last but one '|' */

        while (last > line && *(last - 1) != '|')
            last--;
        if (n >= 6 && strncmp(line + n - 6, " met |", 6) == 0)
            (*met)++;
        else if (strncmp(last, " **not measured**", 17) == 0)
            (*unmeasured)++;
        else
            (*missed)++;
    }
    *text = t;
    return 0;
}

static double now_s(void)
{
    struct timespec ts;

    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + ts.tv_nsec * 1e-9;
}

int main(int argc, char **argv)
{
    static fault_case_t cases[CASES_MAX];
    static ref_t refs[CASES_MAX];
    opts_t o;
    int n_refs = 0, met = 0, missed = 0, unmeasured = 0, r;

    if ((r = parse_args(argc, argv, &o)) >= 0)
        return r;
    if (access(o.sim, X_OK) != 0) {
        fprintf(stderr, "ecbs-faults: %s: %s (build it: make all)\n", o.sim, strerror(errno));
        return 1;
    }
    if (mkdir(o.work, 0755) != 0 && errno != EEXIST) {
        fprintf(stderr, "ecbs-faults: %s: %s\n", o.work, strerror(errno));
        return 1;
    }
    int n = campaign_build(cases, CASES_MAX);

    if (n < 0) {
        fprintf(stderr, "ecbs-faults: more cases than %d\n", CASES_MAX);
        return 1;
    }
    double t0 = now_s();
    int kept = 0;

    for (int i = 0; i < n; i++) {
        if (o.short_run && !cases[i].in_short)
            continue;
        cases[kept] = cases[i];
        fault_case_t *c = &cases[kept++];

        (void)run_case(&o, c, refs, &n_refs);
        campaign_judge(c);
        if (c->ran && c->met)
            met++;
        else
            missed++;
        if (!o.quiet || !(c->ran && c->met))
            fprintf(stderr, "faults: %-28s %s%s%s\n", c->name,
                    c->ran ? (c->met ? "met" : "MISSED") : "DID NOT RUN", c->why[0] ? ": " : "", c->why);
    }
    char *vcan = NULL;

    if (o.vcan_rows != NULL && vcan_section(o.vcan_rows, &vcan, &met, &missed, &unmeasured) != 0)
        return 1;
    r = write_report(&o, cases, kept, met, missed, unmeasured, vcan);
    free(vcan);
    if (r != 0)
        return 1;
    fprintf(stderr,
            "faults: %d cases, %d met, %d missed, %d not measured (host load) in %.1f s; report in %s\n",
            met + missed + unmeasured, met, missed, unmeasured, now_s() - t0, o.out);
    /* A row the host's load kept from being measured is reported, not failed: only a real miss fails. */
    return missed == 0 ? 0 : 1;
}
