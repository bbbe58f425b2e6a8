/*
 * sim.c - ecbs-sim: the whole suite in one process.
 *
 * The EBC, generator and BMS run exactly as their daemons do in --lockstep:
 * each node's own node_desc_t (nodes/<n>/<n>_node.c) inside a node_daemon_t
 * shell, fed through node_daemon_frame(), the daemons' own entry point for a
 * received frame. Only the transport differs: the shells' send function puts
 * frames on an in-memory bus (membus.c) instead of a CAN socket, and the
 * plant runs through plant_run.c as ecbs-plant does. Frames are the same
 * encoded bytes, delivered in the same order as on vcan, so the trace of a
 * scenario is byte-identical to the lockstep run on the bus.
 *
 * With [bus] security = secoc every program carries the security profile its
 * daemon carries (sim_secoc.h): the same key and freshness files, its frames
 * signed into CAN FD frames at the same model time, every received frame
 * checked by the same link code. The bus then carries the frames vcan does.
 */
#include <errno.h>
#include <libgen.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "fault_plan.h"
#include "log.h"
#include "membus.h"
#include "node_filters.h"
#include "node_daemon.h"
#include "nodes/bms/bms_node.h"
#include "nodes/ebc/ebc.h"
#include "nodes/ebc/ebc_node.h"
#include "nodes/generator/gen_node.h"
#include "nodes/plant/cycle_file.h"
#include "nodes/plant/plant_cfg.h"
#include "nodes/plant/plant_run.h"
#include "nodes/plant/plant_setup.h"
#include "params.h"
#include "sim_secoc.h"
#include "vehicle.h"

typedef plant_opts_t sim_opts_t;

/* One node of the suite: its daemon shell without a socket, and its bus port. */
typedef struct {
    const char *name;
    const node_desc_t *desc;
    node_daemon_t d;
    membus_t *bus;
    int port;
    node_secoc_t *secoc;                /* [bus] security = secoc: its profile, else NULL */
    char *argv[4 + 2 * PLANT_SETS_MAX]; /* the daemon's command line (node_daemon keeps pointers into it) */
    int argc;
} sim_node_t;

typedef struct {
    membus_t bus;
    sim_node_t nodes[3];
    int plant_port;
    plant_run_t run;
    fault_plan_t plan; /* the scenario file's [fault] sections */
    fault_bus_t faults;
    FILE *candump;             /* --candump / ECBS_SIM_CANDUMP: every frame as a candump -L line, or NULL */
    bus_cfg_t bus_cfg;         /* the [bus] section: only security and its keys matter here */
    node_secoc_t secoc[4];     /* the profile of EBC, GEN, BMS, PLANT when on */
    node_secoc_t *plant_secoc; /* &secoc[3] when on, else NULL */
    uint64_t plant_now_us;     /* the plant's model time of its last tick: what it signs and checks with */
    struct can_filter plant_filt[NODE_DAEMON_MAX_FILTERS];
} sim_t;

static int bus_send(void *io, const struct can_frame *f)
{
    sim_node_t *n = io;

    if (n->secoc != NULL) /* at the model time the daemon signs with in lockstep */
        return sim_secoc_send(n->secoc, n->bus, n->port, f, 1, n->d.last_now_us);
    return membus_send(n->bus, n->port, f);
}

static void node_deliver(void *ctx, const struct can_frame *f)
{
    sim_node_t *n = ctx;

    (void)node_daemon_frame(&n->d, f, 0);
}

static void plant_deliver(void *ctx, const struct can_frame *f)
{
    plant_run_rx(&((sim_t *)ctx)->run, f);
}

/* Security on: a frame as it is on the bus, checked by the receiver's profile first. */
static void node_deliver_fd(void *ctx, const struct canfd_frame *f, bool fd)
{
    sim_node_t *n = ctx;
    struct can_frame c;

    if (sim_secoc_rx(n->secoc, f, fd, n->d.last_now_us, &c))
        (void)node_daemon_frame(&n->d, &c, 0);
}

static void plant_deliver_fd(void *ctx, const struct canfd_frame *f, bool fd)
{
    sim_t *s = ctx;
    struct can_frame c;

    if (sim_secoc_rx(s->plant_secoc, f, fd, s->plant_now_us, &c))
        plant_run_rx(&s->run, &c);
}

/*
 * The listening port behind ECBS_SIM_CANDUMP: "(t) sim ID#DATA" at the
 * plant's time; a CAN FD frame "ID##FDATA", F its flags (candump -L's form).
 */
static void candump_deliver(void *ctx, const struct canfd_frame *f, bool fd)
{
    const sim_t *s = ctx;

    fprintf(s->candump, "(%.6f) sim %03X#", s->run.plant.t_s, (unsigned)(f->can_id & CAN_SFF_MASK));
    if (fd)
        fprintf(s->candump, "#%X", (unsigned)(f->flags & 0x0F));
    for (unsigned i = 0; i < f->len; i++)
        fprintf(s->candump, "%02X", f->data[i]);
    fputc('\n', s->candump);
}

/* Take "--candump FILE" out of argv (the rest is the plant's command line). Return the file or NULL. */
static const char *take_candump_opt(int *argc, char **argv)
{
    const char *path = NULL;
    int k = 1;

    for (int i = 1; i < *argc; i++) {
        if (strcmp(argv[i], "--candump") == 0 && i + 1 < *argc) {
            path = argv[++i];
            continue;
        }
        if (strncmp(argv[i], "--candump=", 10) == 0) {
            path = argv[i] + 10;
            continue;
        }
        argv[k++] = argv[i];
    }
    *argc = k;
    argv[k] = NULL;
    return path;
}

static void usage(FILE *out)
{
    fprintf(out, "Usage: ecbs-sim [options]\n"
                 "The EBC, generator, BMS and plant in one process over an in-memory bus, in lockstep.\n"
                 "\n"
                 "  -c, --config FILE     scenario / parameter file for every program, e.g. "
                 "tools/scenarios/stop40.ini\n"
                 "  -s, --set NAME=VALUE  override one parameter for every program that has it (repeatable)\n"
                 "  -t, --trace FILE      write the per-tick CSV trace (the same columns as ecbs-plant)\n"
                 "  -j, --summary FILE    write the run summary as JSON\n"
                 "  -n, --name NAME       scenario name in the summary (default: the config file's name)\n"
                 "      --candump FILE    every frame on the in-memory bus to FILE as candump -L lines\n"
                 "  -m, --mode NAME       run label in the summary (default sim)\n"
                 "  -v, --verbose; -q, --quiet;  -h, --help;  -V, --version\n"
                 "\n"
                 "[bus] security = secoc (in FILE, or --set bus.security=secoc with bus.key_id,\n"
                 "bus.key_dir, bus.freshness_dir): each program with its daemon's security profile,\n"
                 "the bus carrying the signed CAN FD frames (--candump: ID##FDATA); not with [fault].\n"
                 "\n"
                 "Environment: ECBS_SIM_CANDUMP=FILE does what --candump FILE does (the option wins):\n"
                 "\"(t) sim ID#DATA\" lines at the plant's time, e.g. to record golden frames.\n"
                 "\n"
                 "Exit status: 0 run complete, 1 run failed, 2 bad usage or configuration.\n");
}

/* A --set belongs to a node if one of its tables has the name; the plant's checked separately. */
static int node_has_param(const node_desc_t *desc, const char *assign)
{
    const char *eq = strchr(assign, '=');
    size_t len = eq ? (size_t)(eq - assign) : strlen(assign);

    for (size_t t = 0; t < desc->n_params; t++) {
        bool amb = false;

        if (params_find(desc->params[t].defs, desc->params[t].n, assign, len, &amb) || amb)
            return 1;
    }
    return 0;
}

/* Configure a node's shell as its daemon would be with --lockstep --config FILE --set ... */
static int setup_node(sim_t *s, int i, const char *name, const node_desc_t *desc, const sim_opts_t *o)
{
    sim_node_t *n = &s->nodes[i];
    char **argv = n->argv;
    int argc = 0;
    char err[512];

    n->name = name;
    n->desc = desc;
    n->bus = &s->bus;
    /* getopt wants char *: copies that live as long as the node (node_daemon keeps pointers). */
    argv[argc++] = strdup(desc->name);
    argv[argc++] = strdup("--lockstep");
    if (o->config) {
        argv[argc++] = strdup("--config");
        argv[argc++] = strdup(o->config);
    }
    for (int k = 0; k < o->nsets; k++) {
        if (!node_has_param(desc, o->sets[k]))
            continue;
        argv[argc++] = strdup("--set");
        argv[argc++] = strdup(o->sets[k]);
    }
    n->argc = argc;
    for (int k = 0; k < argc; k++)
        if (argv[k] == NULL) {
            log_error("out of memory");
            return 1;
        }
    optind = 0; /* getopt_long again from the start, for this argv */
    if (node_daemon_parse_args(&n->d, desc, argc, argv, err, sizeof(err)) != NODE_ARGS_RUN ||
        node_daemon_configure(&n->d, err, sizeof(err)) != 0) {
        log_error("%s: %s", name, err);
        return 2;
    }
    if (desc->on_start && desc->on_start(desc->ctx, &n->d) != 0) {
        log_error("%s: start-up failed", name);
        return 2;
    }
    if (node_daemon_lockstep_setup(&n->d) != 0) {
        log_error("%s: lockstep set-up failed (DBC mismatch)", name);
        return 2;
    }
    n->d.tx.send = bus_send;
    n->d.tx.send_many = NULL; /* frame by frame, in order: the bus order is the same */
    n->d.tx.io = n;
    membus_port_t port = { .name = name, .filters = NULL, .n_filters = 0, .deliver = node_deliver, .ctx = n };
    if (s->bus_cfg.security == BUS_SECURITY_SECOC) {
        n->secoc = &s->secoc[i];
        if (node_secoc_open(n->secoc, &s->bus_cfg, name, err, sizeof(err)) != 0) {
            n->secoc = NULL;
            log_error("%s: %s", name, err);
            return 2;
        }
        n->d.secoc = n->secoc; /* the shell's lockstep step polls it (burst logging) as in the daemon */
        port.deliver_fd = node_deliver_fd;
    }
    /* The daemon's kernel filter: its own list plus the sync (and the Ack it steps after). */
    static struct can_filter filt[3][NODE_DAEMON_MAX_FILTERS];
    size_t nmax = NODE_DAEMON_MAX_FILTERS - 1 - NODE_DAEMON_MAX_AFTER;
    size_t nf = desc->n_filters < nmax ? desc->n_filters : nmax;

    memcpy(filt[i], desc->filters, nf * sizeof(struct can_filter));
    if (n->secoc != NULL) { /* the senders' syncs, as the daemon's socket takes them */
        int k = sim_secoc_add_sync_filters(filt[i], nf, nmax);

        if (k < 0) {
            log_error("%s: too many receive filters with the security profile's syncs", name);
            return 2;
        }
        nf = (size_t)k;
    }
    filt[i][nf].can_id = desc->sync_id;
    filt[i][nf++].can_mask = CAN_SFF_MASK | CAN_EFF_FLAG | CAN_RTR_FLAG;
    for (int k = 0; k < NODE_DAEMON_MAX_AFTER && desc->step_after[k] != 0; k++) {
        filt[i][nf].can_id = desc->step_after[k];
        filt[i][nf++].can_mask = CAN_SFF_MASK | CAN_EFF_FLAG | CAN_RTR_FLAG;
    }
    port.filters = filt[i];
    port.n_filters = nf;
    n->port = membus_add_port(&s->bus, &port);
    return n->port < 0 ? 2 : 0;
}

/*
 * Security on: the plant's profile (PLANT's key and freshness files), its
 * port taking every frame as it is on the bus through the receive filter
 * ecbs-plant --lockstep has (its receiver list and the syncs). No [fault]
 * entries with it: the fault model acts on classical frames after the check,
 * which the shared fault bus cannot do per receiver.
 */
static int setup_plant_secoc(sim_t *s, membus_port_t *pport)
{
    char err[512];
    int n = node_filters_from_rx(ecbs_plant_rx_ids, ECBS_PLANT_RX_COUNT, true, s->plant_filt,
                                 NODE_DAEMON_MAX_FILTERS);

    if (n >= 0)
        n = sim_secoc_add_sync_filters(s->plant_filt, (size_t)n, NODE_DAEMON_MAX_FILTERS);
    if (n < 0) {
        log_error("PLANT: too many receive filters with the security profile's syncs");
        return 2;
    }
    if (node_secoc_open(&s->secoc[3], &s->bus_cfg, "PLANT", err, sizeof(err)) != 0) {
        log_error("PLANT: %s", err);
        return 2;
    }
    s->plant_secoc = &s->secoc[3];
    pport->filters = s->plant_filt;
    pport->n_filters = (size_t)n;
    pport->deliver_fd = plant_deliver_fd;
    return 0;
}

/* Every --set must name a parameter of some program. */
static int check_sets(const sim_t *s, const sim_opts_t *o)
{
    for (int i = 0; i < o->nsets; i++) {
        int found = plant_conf_has(o->sets[i]) || bus_param_owns(o->sets[i]);

        for (int k = 0; k < 3 && !found; k++)
            found = node_has_param(s->nodes[k].desc, o->sets[i]);
        if (!found) {
            log_error("--set %s: no program has such a parameter", o->sets[i]);
            return 2;
        }
    }
    return 0;
}

/* The scenario's [fault] entries on the in-memory bus; the node and interface faults are the vcan campaign's.
 */
static int setup_faults(sim_t *s, const char *config)
{
    char err[512];

    if (config == NULL)
        return 0;
    if (fault_plan_load(&s->plan, config, err, sizeof(err)) != 0) {
        log_error("%s", err);
        return 2;
    }
    if (s->plan.n == 0)
        return 0;
    for (size_t i = 0; i < s->plan.n; i++)
        if (!fault_kind_is_bus(s->plan.e[i].what))
            log_warn("%s:%d: [fault] %s is a node or interface fault: only the vcan campaign carries it out",
                     config, s->plan.e[i].line, fault_kind_name(s->plan.e[i].what));
    fault_bus_init(&s->faults, &s->plan);
    if (membus_set_faults(&s->bus, &s->faults) != 0) {
        log_error("too many bus ports for the fault model");
        return 2;
    }
    return 0;
}

/* What each [fault] entry did, for the log. */
static void report_faults(const sim_t *s)
{
    for (size_t i = 0; i < s->plan.n; i++)
        log_info("fault %zu (%s, line %d): %llu frames", i + 1, fault_kind_name(s->plan.e[i].what),
                 s->plan.e[i].line, (unsigned long long)s->faults.hits[i]);
}

static double wall_s(void)
{
    struct timespec ts;

    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + ts.tv_nsec * 1e-9;
}

int main(int argc, char **argv)
{
    static sim_t s;
    sim_opts_t o;
    plant_conf_t conf;
    plant_cfg_t cfg;
    rider_cfg_t rc;
    cycle_t cyc = { 0 };
    char name[128], err[512];
    int r;

    const char *candump_path = take_candump_opt(&argc, argv);
    int start = plant_main_start("ecbs-sim", argc, argv, false, &o, usage);

    if (start >= 0)
        return start;
    /* --set names no plant table has go to the nodes (check_sets() refuses names nobody has). */
    if (plant_conf_load(&conf, o.config, o.sets, o.nsets, NULL, err, sizeof(err)) != 0 ||
        plant_conf_build(&conf, o.config, &cfg, &rc, &cyc, err, sizeof(err)) != 0) {
        log_error("%s", err);
        return 2;
    }

    if (sim_secoc_config(&s.bus_cfg, o.config, o.sets, o.nsets, err, sizeof(err)) != 0) {
        log_error("%s", err);
        return 2;
    }
    membus_init(&s.bus);
    if ((r = setup_node(&s, 0, "EBC", ebc_node_desc(), &o)) != 0 ||
        (r = setup_node(&s, 1, "GEN", gen_node_desc(), &o)) != 0 ||
        (r = setup_node(&s, 2, "BMS", bms_node_desc(), &o)) != 0 || (r = check_sets(&s, &o)) != 0)
        return r;
    membus_port_t pport = { .name = "PLANT", .deliver = plant_deliver, .ctx = &s };

    if (s.bus_cfg.security == BUS_SECURITY_SECOC && (r = setup_plant_secoc(&s, &pport)) != 0)
        return r;

    s.plant_port = membus_add_port(&s.bus, &pport);
    if (candump_path == NULL)
        candump_path = getenv("ECBS_SIM_CANDUMP");

    if (candump_path != NULL && candump_path[0] != '\0') {
        /* A port that only listens: it sends nothing, so the other ports' traffic is unchanged. */
        membus_port_t tap = { .name = "candump", .deliver_fd = candump_deliver, .ctx = &s };

        s.candump = fopen(candump_path, "w");
        if (s.candump == NULL || membus_add_port(&s.bus, &tap) < 0) {
            log_error("candump log %s: %s", candump_path, s.candump ? "no free bus port" : strerror(errno));
            return 2;
        }
    }
    /* after every port (the candump tap too): each becomes the fault bus's receiver of its name */
    if ((r = setup_faults(&s, o.config)) != 0)
        return r;
    if (s.plant_secoc != NULL && s.plan.n > 0) {
        log_error("%s: [bus] security = secoc with [fault] entries: ecbs-sim does not model both at once",
                  o.config);
        return 2;
    }

    plant_scenario_name(o.name, o.config, name, sizeof(name));
    FILE *trace;

    if (plant_trace_open(o.trace_path, &trace) != 0)
        return 2;
    /* A trace is some 150 bytes a tick, written a thousand times faster than real time: 64 KiB writes
     * instead of stdio's 4 KiB (the daemon keeps the default: its buffer would be resident memory). */
    if (trace != NULL) {
        static char trace_buf[64 * 1024];

        (void)setvbuf(trace, trace_buf, _IOFBF, sizeof(trace_buf));
    }
    if (plant_run_init(&s.run, &cfg, &rc, conf.pp.max_duration_s, true, 0, trace, name,
                       o.mode ? o.mode : "sim") != 0) {
        log_error("the DBC lacks a message the plant needs");
        return 2;
    }
    double t0 = wall_s();
    int status = 0;

    while (!plant_run_done(&s.run)) {
        struct can_frame frames[PLANT_RUN_FRAMES_MAX];
        int n = plant_run_tick(&s.run, 0, frames);

        if (s.plant_secoc != NULL) {
            s.plant_now_us = (uint64_t)s.run.tick * s.run.tick_us; /* as the daemon's master signs */
            (void)sim_secoc_send(s.plant_secoc, &s.bus, s.plant_port, frames, (size_t)n, s.plant_now_us);
        } else {
            for (int i = 0; i < n; i++)
                membus_send(&s.bus, s.plant_port, &frames[i]);
        }
        membus_run(&s.bus);
        if (s.plant_secoc != NULL) /* once a tick, as the master's step does (the nodes' shells do theirs) */
            node_secoc_poll(s.plant_secoc, s.plant_now_us);
        if (!plant_run_acked(&s.run)) {
            char missing[64];

            plant_run_ack_timed_out(&s.run, UINT64_MAX, missing, sizeof(missing));
            log_error("lockstep: no ack for tick %u from %s", s.run.tick - 1, missing);
            status = 1;
            break;
        }
    }
    double wall = wall_s() - t0;

    if (status == 0 && plant_run_timed_out(&s.run)) {
        log_error("%s: scenario still running after max_duration_s = %g s", name, conf.pp.max_duration_s);
        status = 1;
    }
    plant_run_finish(&s.run);
    if (trace && fclose(trace) != 0) {
        log_error("%s: %s", o.trace_path, strerror(errno));
        status = 1;
    }
    if (s.candump && fclose(s.candump) != 0) {
        log_error("candump log %s: %s", candump_path, strerror(errno));
        status = 1;
    }
    if (s.bus.dropped) {
        log_error("in-memory bus overflowed: %llu frames dropped", (unsigned long long)s.bus.dropped);
        status = 1;
    }
    for (int k = 0; k < 3; k++)
        if (s.nodes[k].desc->on_stop)
            s.nodes[k].desc->on_stop(s.nodes[k].desc->ctx, &s.nodes[k].d.tx);
    if (s.plant_secoc != NULL)
        for (int k = 0; k < 4; k++)
            node_secoc_close(&s.secoc[k]); /* each program's counters, as its daemon logs them at exit */
    if (status == 0) {
        if ((r = recorder_report(&s.run.rec.sum, stdout, o.summary_path)) != 0) {
            log_error("%s: %s", o.summary_path, strerror(-r));
            status = 1;
        }
        report_faults(&s);
        log_info("%.1f s simulated in %.3f s wall: %.0fx real time, %llu frames", s.run.plant.t_s, wall,
                 wall > 0 ? s.run.plant.t_s / wall : 0.0, (unsigned long long)s.bus.sent);
    }
    cycle_free(&cyc);
    for (int k = 0; k < 3; k++)
        for (int a = 0; a < s.nodes[k].argc; a++)
            free(s.nodes[k].argv[a]);
    return status;
}
