/*
 * node_daemon.h - the daemon shell the node programs (EBC, GEN, BMS) share.
 *
 * A node's main() fills one node_desc_t and calls node_daemon_main(). The
 * shell does the rest, the same way for every node:
 *
 *   - the command line: --config FILE, --interface IF (default [bus] interface, else can0),
 *     --lockstep, --set NAME=VALUE (repeatable), --dump-config, -v/-q,
 *     --help, --version, plus the node's own options through a hook; an
 *     unknown option or a bad value prints a message and exits 2;
 *   - parameters: defaults, then the INI file, then every --set in order
 *     (through common/params.h, over the node's tables);
 *   - the bus: one CAN socket (common/can_socket.h) with the node's receive
 *     filters; the [bus] section (every --set bus.NAME too) and the bring-up,
 *     state, bus-off, re-bind and exit rules of common/bus_supervise.h;
 *   - the loop (common/evloop.h): real time wakes once per cycle
 *     (common/rt_cycle.h), on an absolute CLOCK_MONOTONIC timer on the
 *     period_ms grid or, for a node with event_ids, on the arrival of one
 *     of those frames (the timer then only a fallback); each wake-up reads
 *     every queued frame in recvmmsg batches, steps once and sends the
 *     step's frames in one sendmmsg (docs/REALTIME.md); [daemon]
 *     realtime_priority (common/rt_sched.h) asks for SCHED_FIFO and locked
 *     memory; lockstep steps once per PLANT_Sync frame with
 *     now_us = Tick x TickPeriod x 1000, then sends the node's Ack(Tick)
 *     after the node's outputs (docs/PROTOCOL_PLAN.md, "Lockstep");
 *   - sd_notify when NOTIFY_SOCKET is set: READY=1 once the interface is up,
 *     STATUS= on bus changes, WATCHDOG=1 from the loop (WATCHDOG_USEC),
 *     STOPPING=1; the installed config file read when --config is not given;
 *   - SIGTERM / SIGINT: on_stop, then exit 0; SIGHUP: reload.
 *   - on stop, the counters of the loop in one log line ("real time: ..."),
 *     which the bench reads (wake-ups, steps, overruns, batches).
 *
 * Sending. The node sends through node_tx_send(), which counts what the
 * kernel did not take (EAGAIN, ENOBUFS, interface down). A frame that is not
 * taken is not retried by the shell: cyclic frames go out again next tick.
 * Only the lockstep Ack, which the plant waits for, is kept and retried
 * every millisecond until it goes out.
 *
 * Time stamps given to on_frame(): in real time, the kernel's receive time on
 * CLOCK_MONOTONIC (µs); in lockstep, the now_us of the last tick stepped
 * (0 before the first), so a lockstep run does not depend on the wall clock.
 */
#ifndef ECBS_NODE_DAEMON_H
#define ECBS_NODE_DAEMON_H

#include <getopt.h>
#include <stddef.h>
#include <stdint.h>
#include <linux/can.h>

#include "can_socket.h"
#include "evloop.h"
#include "msg_io.h"
#include "node_master.h"
#include "params.h"
#include "rt_cycle.h"

#define NODE_DAEMON_MAX_SETS    64 /* --set options kept per run */
#define NODE_DAEMON_MAX_FILTERS 32 /* node filters + the sync filter */
#define NODE_DAEMON_RETRY_us    1000
#define NODE_DAEMON_MAX_AFTER   3 /* Acks a node may step after (desc->step_after) */
#define NODE_DAEMON_MAX_TABLES  8 /* parameter tables per node */
#define NODE_DAEMON_MAX_EVENTS  2 /* frame ids that step a node at once in real time (desc->event_ids) */

/* Exit statuses of node_daemon_main(). */
#define NODE_EXIT_OK      0
#define NODE_EXIT_FAILURE 1 /* start-up failed: no such interface, socket, ... */
#define NODE_EXIT_USAGE   2 /* bad option, value or configuration */

/* The send path every node uses. send() is can_sock_send() on the daemon's
 * socket; tests put a fake there. Counters never reset. */
#define NODE_TX_BATCH_MAX 16 /* frames one lockstep step may queue */

typedef struct {
    int (*send)(void *io, const struct can_frame *f); /* 0 or -errno like can_sock_send() */
    /* optional: @n frames in order in one call; how many were taken, or -errno (can_sock_send_many()) */
    int (*send_many)(void *io, const struct can_frame *f, size_t n);
    void *io;
    /* In a lockstep step node_tx_send() queues here, and the shell sends the
     * node's outputs and its Ack together (one system call, one wake-up of
     * each receiver) when the step is done. */
    int batching;
    struct can_frame batch[NODE_TX_BATCH_MAX];
    size_t n_batch;
    uint64_t ok;
    uint64_t again;   /* -EAGAIN: not sent */
    uint64_t nobufs;  /* -ENOBUFS: not sent */
    uint64_t down;    /* -ENETDOWN: not sent */
    uint64_t failed;  /* any other error */
    uint64_t batches; /* send_many calls */
} node_tx_t;

/* node_tx_send() - send one frame and count the outcome (or queue it while batching: 0). Return: as send().
 */
int node_tx_send(node_tx_t *tx, const struct can_frame *f);

/* One parameter table of the node, over its config struct. */
typedef struct {
    const param_def_t *defs;
    size_t n;
    void *cfg;     /* the struct the node reads */
    void *scratch; /* optional, same size as cfg: SIGHUP reloads into it first and
                      copies only a fully valid result over cfg (NULL: no reload) */
    size_t size;   /* sizeof the config struct (with scratch) */
} node_params_t;

typedef struct node_daemon node_daemon_t;

typedef struct {
    const char *name;    /* program name for messages and --version: "ecbs-ebc" */
    const char *summary; /* one line for --help */
    uint32_t period_ms;  /* real-time step period, >= 1 */

    /* the node's receive filters (the sync filter is added in lockstep) */
    const struct can_filter *filters;
    size_t n_filters;

    /* lockstep: PLANT_Sync in, <NODE>_Ack out (ids from build/gen/ecbs_msgs.h) */
    uint32_t sync_id; /* ECBS_PLANT_SYNC_FRAME_ID */
    uint32_t ack_id;  /* ECBS_EBC_ACK_FRAME_ID, ECBS_GEN_ACK_FRAME_ID, ... */
    /*
     * lockstep order: all zero = step on PLANT_Sync; else the ids of other
     * nodes' Acks (e.g. ECBS_EBC_ACK_FRAME_ID, ECBS_BMS_ACK_FRAME_ID): step
     * once every one of them has acked the same tick, so the node sees those
     * nodes' outputs of the tick (as a node reacting within a millisecond on
     * a real bus would) and never a mix of this tick's and the last one's.
     * The nodes form a chain (Sync -> EBC -> BMS -> GEN -> plant), one
     * stepping at a time, and the last id listed should be the last to
     * arrive: only its arrival wakes the node (everything else queues on the
     * data socket and is read, in bus order, on that wake-up), so a daemon
     * wakes once a tick. (Listed in another order, the node would find the
     * other Ack missing on its wake-up and wait for a bell that does not
     * come: the plant's ack timeout would name it.)
     */
    uint32_t step_after[NODE_DAEMON_MAX_AFTER];
    /*
     * real time: ids (0-terminated) whose arrival steps the node in the
     * wake-up that brings them (the EBC: PLANT_RiderInput, so a lever change
     * is answered at once); the cycle then follows those frames and the
     * timer is only the fallback (common/rt_cycle.h). All zero: the node
     * steps on its timer alone and no received frame wakes it. Ignored in
     * lockstep. The ids must also be in filters.
     */
    uint32_t event_ids[NODE_DAEMON_MAX_EVENTS];
    /* optional overrides; NULL: the generated codecs through common/msg_io.h
     * (E2E-checked sync, plain ack) */
    int (*decode_sync)(const struct can_frame *f, uint32_t *tick, uint32_t *tick_period_ms);
    int (*encode_ack)(uint32_t ack_id, uint32_t tick, struct can_frame *f);

    /* parameters (may be none) and the file read when --config is not given
     * (NULL: defaults only) */
    const node_params_t *params;
    size_t n_params;
    const char *default_config;

    /* node-specific options: long options (terminated by a zero row), short
     * option letters, help lines; on_option returns 0 or -EINVAL with a
     * message in err that names the option */
    const struct option *ext_options;
    const char *ext_shortopts;
    const char *ext_help;
    int (*on_option)(void *ctx, int opt, const char *arg, char *err, size_t err_len);

    /* callbacks; ctx is the node's own state */
    int (*on_start)(void *ctx, node_daemon_t *d); /* after configuration, before the loop; 0 or -errno */
    void (*on_frame)(void *ctx, const struct can_frame *f, uint64_t t_us);
    void (*on_tick)(void *ctx, uint64_t now_us, node_tx_t *tx); /* step, then send outputs */
    int (*on_reload)(void *ctx);                                /* after a SIGHUP reload; may be NULL */
    void (*on_stop)(void *ctx, node_tx_t *tx);                  /* before exit; may be NULL */
    /* real time: the node was not running from from_us to to_us (its wake-up came that late,
     * common/rt_cycle.h RT_STALL_MIN_us): called after the wake-up's frames were read, before
     * its step, so the node's input timeouts do not count that time (node_rx_note_stall()); may be NULL */
    void (*on_stall)(void *ctx, uint64_t from_us, uint64_t to_us);
    void *ctx;

    /* optional cross-parameter rules, checked after the tables' own range
     * checks: cfgs[i] is table i's struct being checked (the live one at
     * start-up, the scratch one on reload, so a reload that breaks a rule is
     * refused before anything is copied). 0 or -EINVAL with a message. */
    int (*check_config)(void *ctx, void *const *cfgs, char *err, size_t err_len);

    /* the lockstep time master (the plant: common/node_master.h); NULL for a node */
    const node_master_t *master;
} node_desc_t;

/* What node_daemon_parse_args() found. */
enum node_args {
    NODE_ARGS_RUN = 0,
    NODE_ARGS_HELP = 1,
    NODE_ARGS_VERSION = 2,
};

struct node_daemon {
    const node_desc_t *desc;
    /* options */
    const char *ifname;
    const char *config_path;
    int lockstep;
    int dump_config;
    int verbose, quiet;
    const char *sets[NODE_DAEMON_MAX_SETS];
    unsigned n_sets;
    /* run time */
    can_sock_t sock; /* the node's frames, in lockstep the sync and the Acks too */
    can_sock_t wake; /* copies of the frames the node steps on, a doorbell (open_bus()): in lockstep
                        the sync or the last Ack, in real time the event_ids (none: closed) */
    evloop_t loop;
    node_tx_t tx;
    msg_rx_t sync_rx;
    msg_tx_t ack_tx;
    int have_codecs;
    uint64_t last_now_us; /* now_us of the last tick stepped */
    uint32_t last_tick;
    int have_tick;
    msg_rx_t after_rx[NODE_DAEMON_MAX_AFTER]; /* desc->step_after's Acks */
    unsigned n_after;
    int pending; /* a sync seen, waiting for the Acks of pending_tick */
    uint32_t pending_tick, pending_period_ms;
    unsigned pending_acked;     /* bit i: step_after[i] has acked pending_tick */
    struct can_frame ack_frame; /* the ack still to go out */
    int ack_pending;
    can_bus_state_t logged_state;
    uint64_t wake_rings; /* doorbell wake-ups (wake_cb()) */
    /* real time */
    rt_cycle_t rt;
    int rt_timer, rt_bell;   /* what woke the loop this time (set by the callbacks, served after them) */
    uint64_t rt_expirations; /* the timer's expiration count at that wake-up */
    uint64_t rt_now_us;      /* the clock read by the last real-time wake-up */
    uint64_t rt_ran_us;      /* the time of the last real-time step: the node was running then */
    int rt_fresh;            /* rt_now_us was read in this loop iteration */
    uint64_t rt_armed_us;    /* the deadline the timer is set to */
    int64_t rt_offset_ns;    /* CLOCK_REALTIME - CLOCK_MONOTONIC, read at rt_offset_at_us */
    uint64_t rt_offset_at_us;
    int rt_offset_valid;
    uint64_t rx_batches;         /* receive system calls on the data socket (recvmmsg) */
    uint64_t rearms;             /* timer deadlines moved (event-stepped nodes) */
    uint64_t rt_wake_req_us;     /* a step the node asked for (node_daemon_rt_wake_at()), 0 none */
    uint64_t rt_requested_steps; /* steps taken on such a request */
    uint64_t rt_syscalls;        /* clock reads and bell discards of the loop (the rest has counters) */
    int rt_discard_due;          /* the doorbell's copies to empty, after the wake-up's send */
    uint64_t rt_newest_rx_us;    /* the newest receive time of the last drain (0: no frame) */
    struct node_secoc
        *secoc; /* [bus] security = secoc: the profile on both paths (common/node_secoc.h), else NULL */
    struct node_faults
        *faults; /* the config's [fault] entries on the receive path (node_faults.h); NULL: none */
    /* counters */
    uint64_t ticks;         /* on_tick calls */
    uint64_t frames;        /* frames given to on_frame */
    uint64_t syncs;         /* PLANT_Sync frames stepped on */
    uint64_t sync_rejected; /* PLANT_Sync that failed decoding or E2E */
    uint64_t sync_repeated; /* PLANT_Sync with the tick already stepped: acked again, not stepped */
    uint64_t acks_sent;
    uint64_t ack_retries; /* ack sends that had to wait */
    uint64_t bad_frames;  /* recv-level drops seen by the shell (never for the node) */
    /* lockstep master (desc->master, node_master.c) */
    int master_waiting;           /* a tick sent, its Acks awaited */
    int master_clock_started;     /* the Ack timeout counts (lockstep_master_wait_from()) */
    struct can_frame master_sync; /* the last PLANT_Sync sent, for the start-up repeats */
    int have_master_sync;
    uint64_t master_start_us, master_last_sync_us;
    int failed; /* the run failed (exit status 1), e.g. the master's Ack timeout */
};

/*
 * node_daemon_parse_args() - read the command line into @d.
 * @err: receives one line naming the option and the problem
 * Return: NODE_ARGS_RUN / _HELP / _VERSION, or -EINVAL (usage error, exit 2).
 * The strings in @argv are kept, not copied.
 */
int node_daemon_parse_args(node_daemon_t *d, const node_desc_t *desc, int argc, char **argv, char *err,
                           size_t err_len);

/*
 * node_daemon_configure() - defaults, then the config file (--config, else
 * desc->default_config if set), then every --set in command-line order,
 * then desc->check_config if given.
 * Return: 0; -ENOENT file missing; -EINVAL a bad value or unknown name
 * (message in @err naming file/line or the --set) or a broken cross rule.
 */
int node_daemon_configure(node_daemon_t *d, char *err, size_t err_len);

/*
 * node_daemon_reload() - what SIGHUP does: the same steps as
 * node_daemon_configure() into every table's scratch struct; only if all of
 * it is valid (ranges and check_config) is scratch copied over cfg, then
 * desc->on_reload runs. On any error the configuration in effect is kept.
 * Return: 0; -EOPNOTSUPP a table has no scratch (nothing re-read); -ENOENT /
 * -EINVAL as node_daemon_configure() (message in @err); -EINVAL on_reload
 * refused.
 */
int node_daemon_reload(node_daemon_t *d, char *err, size_t err_len);

/* node_daemon_usage() - the --help text. */
void node_daemon_usage(const node_desc_t *desc, FILE *out);

/*
 * node_daemon_lockstep_setup() - prepare the sync decoder and ack encoder
 * (generated codecs unless the descriptor overrides them).
 * Return: 0, or -ENOENT / -EINVAL if the ids are not in the DBC.
 */
int node_daemon_lockstep_setup(node_daemon_t *d);

/*
 * node_daemon_frame() - one received data frame at @t_us (monotonic µs; in
 * lockstep ignored). In lockstep a PLANT_Sync steps the node: on_tick with
 * now_us = Tick x TickPeriod x 1000, then the Ack(Tick) through d->tx (kept
 * for retry when not taken). With desc->step_after the sync is only noted and
 * the step comes once each of those nodes has acked the same tick. A repeated sync
 * for the tick already stepped is acked again but not stepped. Every other
 * frame goes to on_frame.
 * Return: 1 if the node stepped, 0 otherwise, -EBADMSG for a sync that did
 * not decode (counted in sync_rejected).
 */
int node_daemon_frame(node_daemon_t *d, const struct can_frame *f, uint64_t t_us);

/*
 * node_daemon_retry_ack() - try the pending ack again.
 * Return: 0 sent or nothing pending, -errno still pending.
 */
int node_daemon_retry_ack(node_daemon_t *d);

/*
 * node_daemon_rt_wake_at() - real time, event-stepped node: step once more at
 * @t_us (monotonic µs) if nothing else steps the node before, e.g. for an
 * event send that waits out its minimum gap. Called from on_tick; the
 * request is consumed by the next step. Ignored in lockstep and for
 * timer-stepped nodes (they step every period anyway).
 */
void node_daemon_rt_wake_at(node_daemon_t *d, uint64_t t_us);

/* node_lockstep_now_us() - Tick x TickPeriod_ms x 1000, in 64 bits. */
uint64_t node_lockstep_now_us(uint32_t tick, uint32_t tick_period_ms);

/*
 * node_sd_notify() - send @state ("READY=1") to $NOTIFY_SOCKET
 * (a path, or "@name" for the abstract namespace).
 * Return: 0 sent; 1 NOTIFY_SOCKET unset (nothing done); -errno.
 */
int node_sd_notify(const char *state);

/*
 * node_daemon_init() - @d as node_daemon_parse_args() starts it, for a
 * program with a command line of its own (ecbs-plant), which then sets
 * ifname, config_path and lockstep and calls node_daemon_run().
 */
void node_daemon_init(node_daemon_t *d, const node_desc_t *desc);

/*
 * node_daemon_run() - after the configuration: [bus] and [daemon] from the
 * config file and the --set options, --dump-config, then the bus, the loop
 * until a stop signal (or node_daemon_stop()), the stop. Logs.
 * Return: the process exit status (NODE_EXIT_*).
 */
int node_daemon_run(node_daemon_t *d);

/* node_daemon_stop() - end the loop after this iteration (exit status 0 unless d->failed). */
void node_daemon_stop(node_daemon_t *d);

/* For the shell's own modes (node_master.c): */
/* node_tx_flush() - send what node_tx_send() queued while batching. Return: how many went out. */
size_t node_tx_flush(node_tx_t *tx);
/* node_daemon_drain() - every frame queued on the data socket through node_daemon_frame(). */
void node_daemon_drain(node_daemon_t *d);
/* node_daemon_clock_us() - CLOCK_MONOTONIC in µs (one system call, counted). */
uint64_t node_daemon_clock_us(node_daemon_t *d);

/*
 * node_daemon_main() - parse, configure, open the bus, run until a stop
 * signal. Logs through common/log.h (it is the program's main()).
 * Return: the process exit status (NODE_EXIT_*).
 */
int node_daemon_main(const node_desc_t *desc, int argc, char **argv);

/*
 * node_daemon_faults_own() - a frame this program sent, through the config's
 * [fault] entries as its own: the lockstep master's PLANT_Sync moves the
 * faults' model time on and releases what they delayed, as on ecbs-sim's
 * bus. Nothing without [fault] entries.
 */
void node_daemon_faults_own(node_daemon_t *d, const struct can_frame *f);

#endif /* ECBS_NODE_DAEMON_H */
