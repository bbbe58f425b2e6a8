/*
 * bench_codec - pack+unpack time per message of the generated codec
 * (build/gen/ecbs_msgs.c), beside two baselines measured in the same run:
 *
 *   memcpy    copying the 8-byte frame into the struct buffer and back: the
 *             floor of any codec that moves the same bytes
 *   dbc       the run-time DBC codec (common/dbc_codec.c: extract + physical and
 *             back, per signal) on the same frame, as ecbs-decode does it
 *   shift     a plain shift-and-mask codec with the shifts and masks as
 *             compile-time constants, one unpack and one pack per message:
 *             the frame as one little-endian 64-bit word, each signal's raw
 *             value (what the generated structs hold) out by one shift and one
 *             mask, and back; generated from the DBC by shift-ref-gen
 *             (shift_ref_gen.c) into build/gen/bench_shift_ref.c, nothing
 *             written by hand. The reference to beat: "gen/shift" <= 1
 *   table     the same with the shifts in a table filled from the DBC at
 *             start-up and applied in a loop (run-time shifts)
 *   gen       the generated codec as the nodes call it: the table's 8-byte
 *             form (pack8/unpack8: the whole data[8], no pointer or size
 *             checks; the receive path checks the frame's length)
 *   checked   the generated checked API: the table's pack/unpack (NULL and
 *             size checks, exactly LENGTH bytes loaded and stored)
 *
 * Frames are random bytes with the multiplexor (PLANT_PackSense, BMS_Energy)
 * set to a value the DBC defines, so the multiplexed messages time their
 * normal path, not the error path of an undefined multiplexor value.
 *
 * Each figure is the median of RUNS timed runs of ITER pack+unpack pairs,
 * in nanoseconds per pair. Ratios are gen/memcpy and dbc/gen. Also the cost of
 * e2e_protect + e2e_check on an 8-byte frame. No figure is asserted: machines
 * differ; the ratios are what to compare.
 *
 *   build/bench/bench_codec [DBC]     (default dbc/ecbs.dbc)
 *
 * Also writes every figure to $ECBS_BENCH_OUT/codec.json (default build/bench/codec.json), as the suite's
 * scripts write theirs.
 */
#include <stdalign.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "dbc.h"
#include "e2e.h"
#include "ecbs_msgs.h"
#include "tools/bench_codec/shift_ref.h"

#define RUNS       11
#define ITER       100000
#define STRUCT_MAX 512
/* Inputs prepared before timing and taken in turn: writing a byte of the frame each round would make
 * every codec that reads it as one 64-bit word wait for the store (no store-to-load forwarding from a
 * narrow store into a wider load), which a frame that came from the socket never does. */
#define N_FRAMES 16

static volatile uint32_t sink; /* keeps the optimiser from dropping the work */

static double now_ns(void)
{
    struct timespec ts;

    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec * 1e9 + (double)ts.tv_nsec;
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;

    return (x > y) - (x < y);
}

static double median(double *v, size_t n)
{
    qsort(v, n, sizeof *v, cmp_double);
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

typedef struct {
    const ecbs_msg_info_t *gen;
    const dbc_message_t *dbc;
    const bench_shift_ref_t *ref; /* the generated constant-shift reference */
    uint8_t frame[8];
    uint8_t frames[N_FRAMES]
                  [8]; /* frame with its vary byte set to N_FRAMES values: the inputs taken in turn */
    alignas(max_align_t) unsigned char st[STRUCT_MAX];
    double phys[64];
    size_t vary; /* the byte changed every round: one the multiplexor does not use */
    /* the shift-and-mask reference: the signals active in this frame */
    size_t n_sm;
    uint8_t sm_shift[64];
    uint64_t sm_mask[64];
    uint64_t sm_raw[64];
} job_t;

/* The generated codec as the nodes call it (common/msg_io.c): the table's 8-byte form. */
static void run_gen(job_t *j)
{
    uint8_t f[8];
    uint32_t acc = 0;

    for (int i = 0; i < ITER; i++) {
        const uint8_t *in = j->frames[i % N_FRAMES]; /* changing input each round */
        j->gen->unpack8(j->st, in);
        j->gen->pack8(f, j->st);
        acc += f[1];
    }
    sink += acc;
}

/* The generated codec's checked API (pointers and size checked, exactly LENGTH bytes moved): the table's
 * pack/unpack, what the nodes called before the 8-byte form. */
static void run_gen_checked(job_t *j)
{
    uint8_t f[8];
    uint32_t acc = 0;

    for (int i = 0; i < ITER; i++) {
        const uint8_t *in = j->frames[i % N_FRAMES];
        j->gen->unpack(j->st, in, j->gen->length);
        j->gen->pack(f, j->st, sizeof f);
        acc += f[1];
    }
    sink += acc;
}

static void run_memcpy(job_t *j)
{
    uint8_t f[8];
    uint32_t acc = 0;

    for (int i = 0; i < ITER; i++) {
        memcpy(j->st, j->frames[i % N_FRAMES], sizeof f);
        __asm__ volatile("" : : "r"(j->st) : "memory"); /* the copy must really happen */
        memcpy(f, j->st, sizeof f);
        acc += f[1];
    }
    sink += acc;
}

/* The run-time path: every active signal to physical and back, through common/dbc_codec.c. */
static void run_dbc(job_t *j)
{
    const dbc_message_t *m = j->dbc;
    uint8_t f[8];
    uint32_t acc = 0;

    for (int i = 0; i < ITER; i++) {
        uint64_t mux = 0, raw;
        bool has_mux;
        const uint8_t *in = j->frames[i % N_FRAMES];
        has_mux = dbc_message_mux(m, in, m->dlc, &mux) == 0;
        for (size_t s = 0; s < m->signal_count && s < 64; s++) {
            if (has_mux && !dbc_signal_active(&m->signals[s], mux))
                continue;
            if (dbc_signal_extract(&m->signals[s], in, m->dlc, &raw) == 0)
                j->phys[s] = dbc_raw_to_physical(&m->signals[s], raw);
        }
        memset(f, 0, sizeof f);
        for (size_t s = 0; s < m->signal_count && s < 64; s++) {
            if (has_mux && !dbc_signal_active(&m->signals[s], mux))
                continue;
            dbc_physical_to_raw(&m->signals[s], j->phys[s], &raw);
            dbc_signal_insert(&m->signals[s], f, sizeof f, raw);
        }
        acc += f[1];
    }
    sink += acc;
}

static uint64_t load_le64(const uint8_t f[8])
{
    uint64_t v = 0;

    for (int b = 7; b >= 0; b--)
        v = v << 8 | f[b];
    return v;
}

static void store_le64(uint8_t f[8], uint64_t v)
{
    for (int b = 0; b < 8; b++, v >>= 8)
        f[b] = (uint8_t)v;
}

static void run_shift(job_t *j)
{
    uint8_t f[8];
    uint32_t acc = 0;

    for (int i = 0; i < ITER; i++) {
        uint64_t v = load_le64(j->frames[i % N_FRAMES]);
        for (size_t s = 0; s < j->n_sm; s++)
            j->sm_raw[s] = v >> j->sm_shift[s] & j->sm_mask[s];
        __asm__ volatile("" : : "r"(j->sm_raw) : "memory"); /* the values must really be stored */
        v = 0;
        for (size_t s = 0; s < j->n_sm; s++)
            v |= (j->sm_raw[s] & j->sm_mask[s]) << j->sm_shift[s];
        store_le64(f, v);
        acc += f[1];
    }
    sink += acc;
}

static void run_ref(job_t *j)
{
    uint8_t f[8];
    uint32_t acc = 0;

    for (int i = 0; i < ITER; i++) {
        j->ref->unpack(j->frames[i % N_FRAMES], j->sm_raw);
        __asm__ volatile("" : : "r"(j->sm_raw) : "memory"); /* the values must really be stored */
        j->ref->pack(f, j->sm_raw);
        acc += f[1];
    }
    sink += acc;
}

static const bench_shift_ref_t *find_ref(uint32_t id, bool extended)
{
    for (size_t i = 0; i < bench_shift_ref_count; i++)
        if (bench_shift_ref[i].frame_id == id && bench_shift_ref[i].is_extended == extended)
            return &bench_shift_ref[i];
    return NULL;
}

/*
 * Fill @j's frame: random bytes, the multiplexor (if any) set to the first
 * value its multiplexed signals use; then the shift-and-mask table of the
 * signals active in it. Return 0, or -1 for a layout the reference cannot do
 * (Motorola order; the DBC has none).
 */
static int setup_frame(job_t *j, uint32_t *x)
{
    const dbc_message_t *m = j->dbc;
    uint64_t mux = 0;

    for (int b = 0; b < 8; b++) {
        *x = *x * 1664525u + 1013904223u;
        j->frame[b] = (uint8_t)(*x >> 24);
    }
    j->vary = 1;
    if (m->multiplexor != NULL) {
        const dbc_signal_t *mx = m->multiplexor;
        for (size_t s = 0; s < m->signal_count; s++)
            if (m->signals[s].mux == DBC_MUX_MULTIPLEXED) {
                mux = m->signals[s].mux_value;
                break;
            }
        (void)dbc_signal_insert(mx, j->frame, sizeof j->frame, mux);
        for (size_t b = 0; b < 8; b++)
            if (b * 8 + 7 < mx->start_bit || b * 8 >= (size_t)mx->start_bit + mx->length) {
                j->vary = b;
                break;
            }
    }
    for (int k = 0; k < N_FRAMES; k++) {
        memcpy(j->frames[k], j->frame, sizeof j->frame);
        j->frames[k][j->vary] = (uint8_t)(k * 17);
    }
    j->n_sm = 0;
    for (size_t s = 0; s < m->signal_count && j->n_sm < 64; s++) {
        const dbc_signal_t *sg = &m->signals[s];
        if (m->multiplexor != NULL && !dbc_signal_active(sg, mux))
            continue;
        if (sg->byte_order != DBC_INTEL)
            return -1;
        j->sm_shift[j->n_sm] = (uint8_t)sg->start_bit;
        j->sm_mask[j->n_sm] = sg->length == 64 ? UINT64_MAX : (UINT64_C(1) << sg->length) - 1u;
        j->n_sm++;
    }
    return 0;
}

/*
 * The six codecs take turns within each run, so a burst of load from other
 * processes hits all of them alike; out[k] = median ns per pair of fns[k].
 */
#define N_CODECS 6
static void time_medians(void (*const fns[N_CODECS])(job_t *), job_t *j, double out[N_CODECS])
{
    double t[N_CODECS][RUNS];

    for (int k = 0; k < N_CODECS; k++)
        fns[k](j); /* warm-up */
    for (int r = 0; r < RUNS; r++) {
        for (int k = 0; k < N_CODECS; k++) {
            double t0 = now_ns();
            fns[k](j);
            t[k][r] = (now_ns() - t0) / ITER;
        }
    }
    for (int k = 0; k < N_CODECS; k++)
        out[k] = median(t[k], RUNS);
}

static double time_e2e(void)
{
    e2e_cfg_t cfg = e2e_cfg_make(0x80, 8, 2, 3, 10);
    double t[RUNS];
    e2e_tx_t tx;
    e2e_rx_t rx;
    uint8_t f[8] = { 0, 0, 1, 2, 3, 4, 5, 6 };

    for (int r = 0; r < RUNS; r++) {
        uint32_t acc = 0;
        double t0;
        e2e_tx_init(&tx);
        e2e_rx_init(&rx, &cfg);
        t0 = now_ns();
        for (int i = 0; i < ITER; i++) {
            e2e_protect(&cfg, &tx, f, sizeof f);
            acc += (uint32_t)e2e_check(&rx, f, sizeof f, (uint64_t)i * 10000u);
        }
        t[r] = (now_ns() - t0) / ITER;
        sink += acc;
    }
    return median(t, RUNS);
}

/* The figures as JSON: per message ns per pack + unpack of each codec and gen / shift. Return: 0, 1 if
 * unwritable. */
static int write_json(const char *const *names, size_t n, const double *mem, const double *tab,
                      const double *sm, const double *gen, const double *chk, const double *dbc,
                      double e2e_ns)
{
    const char *dir = getenv("ECBS_BENCH_OUT");
    char path[4096];
    FILE *f;

    snprintf(path, sizeof path, "%s/codec.json", dir != NULL && dir[0] != '\0' ? dir : "build/bench");
    f = fopen(path, "w");
    if (f == NULL) {
        perror(path);
        return 1;
    }
    fprintf(
        f,
        "{\n  \"unit\": \"ns per pack + unpack\", \"runs\": %d, \"pairs_per_run\": %d,\n  \"messages\": [\n",
        RUNS, ITER);
    for (size_t i = 0; i < n; i++)
        fprintf(f,
                "    {\"name\": \"%s\", \"memcpy\": %.2f, \"table\": %.2f, \"shift\": %.2f, \"gen\": %.2f, "
                "\"gen_checked\": %.2f, \"dbc\": %.1f, \"gen_over_shift\": %.3f, \"gen_checked_over_shift\": "
                "%.3f}%s\n",
                names[i], mem[i], tab[i], sm[i], gen[i], chk[i], dbc[i], gen[i] / sm[i], chk[i] / sm[i],
                i + 1 < n ? "," : "");
    fprintf(f, "  ],\n  \"e2e_protect_check_ns\": %.1f\n}\n", e2e_ns);
    if (fclose(f) != 0) {
        perror(path);
        return 1;
    }
    return 0;
}

int main(int argc, char **argv)
{
    const char *path = argc > 1 ? argv[1] : "dbc/ecbs.dbc";
    double gen_all[64], chk_all[64], dbc_all[64], mem_all[64], sm_all[64], tab_all[64];
    const char *names[64];
    size_t n = 0;
    dbc_t *dbc = NULL;
    dbc_error_t err;
    uint32_t x = 0x9E3779B9u;
    static job_t j;

    if (dbc_parse_file(path, &dbc, &err) != 0) {
        char buf[2 * DBC_ERROR_TEXT + 32];
        dbc_error_format(&err, buf, sizeof buf);
        fprintf(stderr, "bench_codec: %s\n", buf);
        return 2;
    }
    printf("pack+unpack, ns per message (median of %d runs x %d pairs)\n", RUNS, ITER);
    printf("%-22s %8s %8s %8s %8s %8s %8s %11s %9s %9s %9s\n", "message", "memcpy", "table", "shift", "gen",
           "checked", "dbc", "gen/memcpy", "gen/shift", "chk/shift", "dbc/gen");
    for (size_t i = 0; i < ecbs_msg_count && n < 64; i++) {
        memset(&j, 0, sizeof j);
        j.gen = &ecbs_msg_table[i];
        j.dbc = dbc_find_message(dbc, j.gen->frame_id, j.gen->is_extended);
        if (!j.dbc || j.gen->struct_size > STRUCT_MAX) {
            fprintf(stderr, "bench_codec: %s: not in %s or struct too large, skipped\n", j.gen->name, path);
            continue;
        }
        j.ref = find_ref(j.gen->frame_id, j.gen->is_extended);
        if (setup_frame(&j, &x) < 0 || j.ref == NULL) {
            fprintf(stderr, "bench_codec: %s: a Motorola signal, no shift-and-mask reference; skipped\n",
                    j.gen->name);
            continue;
        }
        {
            static void (*const fns[N_CODECS])(job_t *) = { run_memcpy, run_shift, run_ref,
                                                            run_gen,    run_dbc,   run_gen_checked };
            double t[N_CODECS];
            time_medians(fns, &j, t);
            mem_all[n] = t[0];
            tab_all[n] = t[1];
            sm_all[n] = t[2];
            gen_all[n] = t[3];
            dbc_all[n] = t[4];
            chk_all[n] = t[5];
        }
        names[n] = j.gen->name;
        printf("%-22s %8.1f %8.1f %8.1f %8.1f %8.1f %8.1f %11.1f %9.2f %9.2f %9.1f\n", j.gen->name,
               mem_all[n], tab_all[n], sm_all[n], gen_all[n], chk_all[n], dbc_all[n], gen_all[n] / mem_all[n],
               gen_all[n] / sm_all[n], chk_all[n] / sm_all[n], dbc_all[n] / gen_all[n]);
        n++;
    }
    double e2e_ns = time_e2e();
    int rc = write_json(names, n, mem_all, tab_all, sm_all, gen_all, chk_all, dbc_all,
                        e2e_ns); /* before median() sorts */
    if (n > 0) {
        double ratio[64], ratio_chk[64];

        for (size_t i = 0; i < n; i++) {
            ratio[i] = gen_all[i] / sm_all[i];
            ratio_chk[i] = chk_all[i] / sm_all[i];
        }
        double r = median(ratio, n), rc_chk = median(ratio_chk, n); /* before the medians below sort */
        double g = median(gen_all, n), d = median(dbc_all, n), m = median(mem_all, n), sm = median(sm_all, n);
        double tb = median(tab_all, n), c = median(chk_all, n);
        printf("%-22s %8.1f %8.1f %8.1f %8.1f %8.1f %8.1f %11.1f %9.2f %9.2f %9.1f\n", "median over messages",
               m, tb, sm, g, c, d, g / m, g / sm, c / sm, d / g);
        printf("median over messages of gen/shift: %.2f (checked/shift: %.2f)\n", r, rc_chk);
    }
    printf("e2e_protect + e2e_check (8 bytes): %.1f ns per frame\n", e2e_ns);
    dbc_free(dbc);
    return rc;
}
