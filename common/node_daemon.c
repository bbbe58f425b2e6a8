/*
 * node_daemon.c - the shared daemon shell of the node programs. See
 * node_daemon.h. Everything except node_daemon_main() and its event
 * callbacks is silent (return values and messages in caller buffers);
 * node_daemon_main() is the program's main() and logs.
 */
#include "node_daemon.h"

#include <errno.h>
#include <inttypes.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>
#include <sys/epoll.h>
#include <sys/socket.h>
#include <sys/un.h>

#include "bus_supervise.h"
#include "ecbs_msgs.h"
#include "log.h"
#include "node_faults.h"
#include "node_rx.h"
#include "node_secoc.h"
#include "rt_sched.h"

#ifndef ECBS_VERSION
#define ECBS_VERSION "unknown"
#endif

#define RCVBUF_bytes (1 << 20)

/* long-only base options; values above any character a node may use */
enum {
    OPT_CONFIG = 0x1001,
    OPT_LOCKSTEP,
    OPT_SET,
    OPT_DUMP_CONFIG,
};

static const struct option base_options[] = {
    { "config", required_argument, NULL, OPT_CONFIG },
    { "interface", required_argument, NULL, 'i' },
    { "lockstep", no_argument, NULL, OPT_LOCKSTEP },
    { "set", required_argument, NULL, OPT_SET },
    { "dump-config", no_argument, NULL, OPT_DUMP_CONFIG },
    { "verbose", no_argument, NULL, 'v' },
    { "quiet", no_argument, NULL, 'q' },
    { "help", no_argument, NULL, 'h' },
    { "version", no_argument, NULL, 'V' },
};
#define N_BASE_OPTIONS  (sizeof(base_options) / sizeof(base_options[0]))
#define MAX_EXT_OPTIONS 32

/* ---- sending ------------------------------------------------------------ */

static void tx_count(node_tx_t *tx, int r, uint64_t n)
{
    if (r == 0)
        tx->ok += n;
    else if (r == -EAGAIN)
        tx->again += n;
    else if (r == -ENOBUFS)
        tx->nobufs += n;
    else if (r == -ENETDOWN)
        tx->down += n;
    else
        tx->failed += n;
}

/* Send the queued frames in order. Return: how many went out (the rest are counted and dropped). */
size_t node_tx_flush(node_tx_t *tx)
{
    size_t n = tx->n_batch, sent = 0;

    tx->n_batch = 0;
    if (n == 0)
        return 0;
    if (tx->send_many != NULL) {
        int r = tx->send_many(tx->io, tx->batch, n);

        tx->batches++;
        if (r < 0) {
            tx_count(tx, r, n);
            return 0;
        }
        sent = (size_t)r;
        tx_count(tx, 0, sent);
        tx_count(tx, -EAGAIN, n - sent);
        return sent;
    }
    for (size_t i = 0; i < n; i++) {
        int r = tx->send(tx->io, &tx->batch[i]);

        tx_count(tx, r, 1);
        if (r == 0)
            sent++;
        else
            break; /* keep the order: nothing after a refused frame */
    }
    tx_count(tx, -EAGAIN, n - sent - (sent < n ? 1 : 0));
    return sent;
}

int node_tx_send(node_tx_t *tx, const struct can_frame *f)
{
    int r;

    if (tx == NULL || tx->send == NULL || f == NULL)
        return -EINVAL;
    if (tx->batching) {
        if (tx->n_batch == NODE_TX_BATCH_MAX)
            (void)node_tx_flush(tx);
        tx->batch[tx->n_batch++] = *f;
        return 0;
    }
    r = tx->send(tx->io, f);
    tx_count(tx, r, 1);
    return r;
}

static int sock_send(void *io, const struct can_frame *f)
{
    return can_sock_send(io, f);
}

static int sock_send_many(void *io, const struct can_frame *f, size_t n)
{
    return can_sock_send_many(io, f, n);
}

static uint64_t clock_us(clockid_t id);

/* [bus] security = secoc: the same sends through the profile (signed CAN FD, the sync when due). */
/* The profile's clock: model time in lockstep (no system call a tick, the same cadence every run), else
 * monotonic. */
static uint64_t secoc_now_us(const node_daemon_t *d)
{
    return d->lockstep ? d->last_now_us : clock_us(CLOCK_MONOTONIC);
}

static int secoc_send_many(void *io, const struct can_frame *f, size_t n)
{
    node_daemon_t *d = io;

    return node_secoc_send_many(d->secoc, &d->sock, f, n, secoc_now_us(d));
}

static int secoc_send(void *io, const struct can_frame *f)
{
    int r = secoc_send_many(io, f, 1);

    return r == 1 ? 0 : r == 0 ? -EAGAIN : r;
}

/* ---- command line ------------------------------------------------------- */

void node_daemon_init(node_daemon_t *d, const node_desc_t *desc)
{
    memset(d, 0, sizeof(*d));
    d->desc = desc;
    d->ifname = NULL; /* --interface, else [bus] interface (bus_sup_init()) */
    d->sock.fd = -1;
    d->wake.fd = -1;
    d->loop.epfd = d->loop.tfd = d->loop.sfd = -1;
    d->tx.send = sock_send;
    d->tx.send_many = sock_send_many;
    d->tx.io = &d->sock;
}

int node_daemon_parse_args(node_daemon_t *d, const node_desc_t *desc, int argc, char **argv, char *err,
                           size_t err_len)
{
    struct option opts[N_BASE_OPTIONS + MAX_EXT_OPTIONS + 1];
    char shortopts[64];
    size_t n = 0, len;
    int c;

    if (d == NULL || desc == NULL || argv == NULL || err == NULL || err_len == 0)
        return -EINVAL;
    node_daemon_init(d, desc);
    err[0] = '\0';

    memcpy(opts, base_options, sizeof(base_options));
    n = N_BASE_OPTIONS;
    if (desc->ext_options != NULL) {
        const struct option *e;
        for (e = desc->ext_options; e->name != NULL; e++) {
            if (n >= N_BASE_OPTIONS + MAX_EXT_OPTIONS) {
                snprintf(err, err_len, "too many node options (at most %d)", MAX_EXT_OPTIONS);
                return -EINVAL;
            }
            opts[n++] = *e;
        }
    }
    memset(&opts[n], 0, sizeof(opts[n]));
    len = (size_t)snprintf(shortopts, sizeof(shortopts), ":i:vqhV%s",
                           desc->ext_shortopts ? desc->ext_shortopts : "");
    if (len >= sizeof(shortopts)) {
        snprintf(err, err_len, "node short options too long");
        return -EINVAL;
    }

    optind = 0; /* glibc: full re-initialisation, so a test can parse many times */
    opterr = 0;
    while ((c = getopt_long(argc, argv, shortopts, opts, NULL)) != -1) {
        switch (c) {
        case 'i':
            len = strlen(optarg);
            if (len == 0 || len >= IF_NAMESIZE) {
                snprintf(err, err_len, "--interface '%s': an interface name has 1..%d characters", optarg,
                         IF_NAMESIZE - 1);
                return -EINVAL;
            }
            d->ifname = optarg;
            break;
        case OPT_CONFIG:
            if (optarg[0] == '\0') {
                snprintf(err, err_len, "--config: empty file name");
                return -EINVAL;
            }
            d->config_path = optarg;
            break;
        case OPT_LOCKSTEP:
            d->lockstep = 1;
            break;
        case OPT_SET:
            if (strchr(optarg, '=') == NULL || optarg[0] == '=') {
                snprintf(err, err_len, "--set '%s': expected NAME=VALUE", optarg);
                return -EINVAL;
            }
            if (d->n_sets >= NODE_DAEMON_MAX_SETS) {
                snprintf(err, err_len, "--set '%s': more than %d --set options", optarg,
                         NODE_DAEMON_MAX_SETS);
                return -EINVAL;
            }
            d->sets[d->n_sets++] = optarg;
            break;
        case OPT_DUMP_CONFIG:
            d->dump_config = 1;
            break;
        case 'v':
            d->verbose++;
            break;
        case 'q':
            d->quiet++;
            break;
        case 'h':
            return NODE_ARGS_HELP;
        case 'V':
            return NODE_ARGS_VERSION;
        case ':':
            snprintf(err, err_len, "option '%s' needs a value", argv[optind - 1]);
            return -EINVAL;
        case '?':
            if (optopt != 0 && optopt < 0x100)
                snprintf(err, err_len, "unknown option '-%c' (try --help)", optopt);
            else
                snprintf(err, err_len, "unknown option '%s' (try --help)", argv[optind - 1]);
            return -EINVAL;
        default:
            if (desc->on_option == NULL) {
                snprintf(err, err_len, "option '%s' has no handler", argv[optind - 1]);
                return -EINVAL;
            }
            if (desc->on_option(desc->ctx, c, optarg, err, err_len) < 0) {
                if (err[0] == '\0')
                    snprintf(err, err_len, "bad option '%s'", argv[optind - 1]);
                return -EINVAL;
            }
            break;
        }
    }
    if (optind < argc) {
        snprintf(err, err_len, "unexpected argument '%s' (try --help)", argv[optind]);
        return -EINVAL;
    }
    return NODE_ARGS_RUN;
}

void node_daemon_usage(const node_desc_t *desc, FILE *out)
{
    fprintf(out,
            "usage: %s [options]\n"
            "%s%s"
            "options:\n"
            "  --config FILE      parameter file (INI)%s%s%s\n"
            "  -i, --interface IF CAN interface (default: [bus] interface, else " BUS_DEFAULT_INTERFACE ")\n"
            "  --lockstep         step once per PLANT_Sync frame instead of every %" PRIu32 " ms\n"
            "  --set NAME=VALUE   override one parameter (repeatable; SECTION.NAME when ambiguous)\n"
            "  --dump-config      print the parameters in effect and exit\n"
            "  -v, --verbose      more messages (repeatable)\n"
            "  -q, --quiet        fewer messages (repeatable)\n"
            "  -h, --help         this text\n"
            "  -V, --version      print the version\n"
            "%s"
            "exit status: 0 stopped by SIGTERM/SIGINT, 1 start-up failed, 2 bad option or configuration\n",
            desc->name, desc->summary ? desc->summary : "", desc->summary ? "\n" : "",
            desc->default_config ? " (default " : "", desc->default_config ? desc->default_config : "",
            desc->default_config ? ")" : "", desc->period_ms, desc->ext_help ? desc->ext_help : "");
}

/* ---- configuration ------------------------------------------------------ */

static void *table_cfg(const node_params_t *t, int scratch)
{
    return scratch ? t->scratch : t->cfg;
}

/* Route one --set to the single table that has the name. */
static int apply_set(const node_daemon_t *d, const char *assign, int scratch, char *err, size_t err_len)
{
    const node_desc_t *desc = d->desc;
    const char *eq = strchr(assign, '=');
    size_t name_len = (size_t)(eq - assign), i;
    const node_params_t *hit = NULL;
    unsigned hits = 0;

    if (bus_param_owns(assign) || rt_sched_param_owns(assign))
        return 0; /* [bus] is read by bus_cfg_load(), [daemon] by rt_sched_cfg_load() */
    for (i = 0; i < desc->n_params; i++) {
        bool amb = false;
        const node_params_t *t = &desc->params[i];
        if (params_find(t->defs, t->n, assign, name_len, &amb) != NULL || amb) {
            hit = t;
            hits += amb ? 2 : 1;
        }
    }
    if (hits == 0) {
        snprintf(err, err_len, "--set %s: unknown parameter '%.*s' (see --dump-config)", assign,
                 (int)name_len, assign);
        return -EINVAL;
    }
    if (hits > 1) {
        snprintf(err, err_len, "--set %s: '%.*s' is in more than one section; write SECTION.NAME", assign,
                 (int)name_len, assign);
        return -EINVAL;
    }
    {
        char msg[384];
        int r = params_set(hit->defs, hit->n, table_cfg(hit, scratch), assign, msg, sizeof(msg));
        if (r < 0) {
            snprintf(err, err_len, "--set: %s", msg);
            return r;
        }
    }
    return 0;
}

static int load_all(node_daemon_t *d, int scratch, char *err, size_t err_len)
{
    const node_desc_t *desc = d->desc;
    const char *path = d->config_path ? d->config_path : desc->default_config;
    size_t i;
    unsigned s;
    int r;

    if (desc->n_params > NODE_DAEMON_MAX_TABLES) {
        snprintf(err, err_len, "%s: %zu parameter tables, at most %d", desc->name, desc->n_params,
                 NODE_DAEMON_MAX_TABLES);
        return -EINVAL;
    }
    err[0] = '\0';
    for (i = 0; i < desc->n_params; i++)
        params_defaults(desc->params[i].defs, desc->params[i].n, table_cfg(&desc->params[i], scratch));
    if (path != NULL) {
        if (desc->n_params == 0) {
            snprintf(err, err_len, "--config %s: %s takes no parameters", path, desc->name);
            return -EINVAL;
        }
        for (i = 0; i < desc->n_params; i++) {
            const node_params_t *t = &desc->params[i];
            r = params_load_file(t->defs, t->n, table_cfg(t, scratch), path, err, err_len);
            if (r == -ENOENT) {
                snprintf(err, err_len, "config file '%s' cannot be opened", path);
                return r;
            }
            if (r < 0)
                return r;
        }
    }
    for (s = 0; s < d->n_sets; s++) {
        r = apply_set(d, d->sets[s], scratch, err, err_len);
        if (r < 0)
            return r;
    }
    if (desc->check_config != NULL) {
        void *cfgs[NODE_DAEMON_MAX_TABLES];
        for (i = 0; i < desc->n_params; i++)
            cfgs[i] = table_cfg(&desc->params[i], scratch);
        char rule[256] = "";

        r = desc->check_config(desc->ctx, cfgs, rule, sizeof(rule));
        if (r < 0) {
            if (rule[0] == '\0')
                snprintf(rule, sizeof(rule), "the configuration breaks a rule of %s", desc->name);
            /* name where the values came from: the file, and the --set options if any */
            snprintf(err, err_len, "%s%s%s: %s", path ? path : "", path && d->n_sets ? " with " : "",
                     d->n_sets ? "--set" : (path ? "" : "built-in defaults"), rule);
            return -EINVAL;
        }
    }
    return 0;
}

int node_daemon_configure(node_daemon_t *d, char *err, size_t err_len)
{
    if (d == NULL || d->desc == NULL || err == NULL || err_len == 0)
        return -EINVAL;
    err[0] = '\0';
    return load_all(d, 0, err, err_len);
}

/* ---- lockstep ----------------------------------------------------------- */

uint64_t node_lockstep_now_us(uint32_t tick, uint32_t tick_period_ms)
{
    return (uint64_t)tick * tick_period_ms * 1000u;
}

int node_daemon_lockstep_setup(node_daemon_t *d)
{
    int r;

    if (d == NULL || d->desc == NULL)
        return -EINVAL;
    if (d->desc->decode_sync == NULL) {
        r = msg_rx_init(&d->sync_rx, d->desc->sync_id);
        if (r < 0)
            return r;
    }
    if (d->desc->encode_ack == NULL) {
        r = msg_tx_init(&d->ack_tx, d->desc->ack_id);
        if (r < 0)
            return r;
    }
    d->n_after = 0;
    while (d->n_after < NODE_DAEMON_MAX_AFTER && d->desc->step_after[d->n_after] != 0) {
        r = msg_rx_init(&d->after_rx[d->n_after], d->desc->step_after[d->n_after]);
        if (r < 0)
            return r;
        d->n_after++;
    }
    d->have_codecs = 1;
    return 0;
}

static int decode_sync(node_daemon_t *d, const struct can_frame *f, uint32_t *tick, uint32_t *period_ms)
{
    ecbs_plant_sync_t sync;

    if (d->desc->decode_sync != NULL)
        return d->desc->decode_sync(f, tick, period_ms);
    if (msg_rx_frame(&d->sync_rx, f, d->last_now_us, &sync) < 0)
        return -EBADMSG;
    if (sync.tick_period == 0)
        return -EBADMSG;
    *tick = sync.tick;
    *period_ms = sync.tick_period;
    return 0;
}

/* The three acks share one layout (a 32-bit Tick); pack through one of them. */
_Static_assert(sizeof(ecbs_ebc_ack_t) == sizeof(ecbs_gen_ack_t) &&
                   sizeof(ecbs_gen_ack_t) == sizeof(ecbs_bms_ack_t),
               "the node acks must share one layout");

static int encode_ack(node_daemon_t *d, uint32_t tick, struct can_frame *f)
{
    ecbs_ebc_ack_t ack;

    memset(f, 0, sizeof(*f));
    if (d->desc->encode_ack != NULL)
        return d->desc->encode_ack(d->desc->ack_id, tick, f);
    ack.tick = tick;
    return msg_tx_frame(&d->ack_tx, &ack, f);
}

static void arm_retry(node_daemon_t *d, int on);

static int send_ack(node_daemon_t *d, uint32_t tick)
{
    int r = encode_ack(d, tick, &d->ack_frame);

    if (r < 0)
        return r;
    r = node_tx_send(&d->tx, &d->ack_frame);
    if (r == 0) {
        d->acks_sent++;
        d->ack_pending = 0;
        return 0;
    }
    /* the plant waits for this one: keep it and retry */
    d->ack_pending = 1;
    d->ack_retries++;
    arm_retry(d, 1);
    return r;
}

int node_daemon_retry_ack(node_daemon_t *d)
{
    int r;

    if (d == NULL)
        return -EINVAL;
    if (!d->ack_pending)
        return 0;
    r = node_tx_send(&d->tx, &d->ack_frame);
    if (r == 0) {
        d->acks_sent++;
        d->ack_pending = 0;
        arm_retry(d, 0);
        return 0;
    }
    d->ack_retries++;
    return r;
}

/* One lockstep step for @tick: the node's outputs, then its Ack. */
static void step_tick(node_daemon_t *d, uint32_t tick, uint32_t period_ms)
{
    const node_desc_t *desc = d->desc;

    d->last_now_us = node_lockstep_now_us(tick, period_ms);
    d->last_tick = tick;
    d->have_tick = 1;
    d->ticks++;
    /* The outputs and then the Ack, queued and sent together. */
    d->tx.batching = 1;
    if (desc->on_tick != NULL)
        desc->on_tick(desc->ctx, d->last_now_us, &d->tx);
    d->tx.batching = 0;
    if (d->secoc != NULL) /* burst logging on model time, as the profile's checks run on it */
        node_secoc_poll(d->secoc, d->last_now_us);
    if (encode_ack(d, tick, &d->ack_frame) < 0 || d->tx.n_batch == NODE_TX_BATCH_MAX) {
        (void)node_tx_flush(&d->tx);
        send_ack(d, tick);
        return;
    }
    d->tx.batch[d->tx.n_batch++] = d->ack_frame;
    size_t n = d->tx.n_batch;

    if (node_tx_flush(&d->tx) == n) {
        d->acks_sent++;
        d->ack_pending = 0;
        return;
    }
    /* the plant waits for this one: keep it and retry */
    d->ack_pending = 1;
    d->ack_retries++;
    arm_retry(d, 1);
}

/* The Tick of another node's Ack; every *_Ack has the one-signal layout of EBC_Ack. */
static int decode_after_ack(node_daemon_t *d, unsigned i, const struct can_frame *f, uint32_t *tick)
{
    ecbs_ebc_ack_t m; /* GEN_Ack and BMS_Ack unpack into the same layout */

    _Static_assert(sizeof(ecbs_ebc_ack_t) == sizeof(ecbs_gen_ack_t) &&
                       sizeof(ecbs_gen_ack_t) == sizeof(ecbs_bms_ack_t),
                   "the Acks share one layout");
    if (msg_rx_frame(&d->after_rx[i], f, d->last_now_us, &m) != 0)
        return -EBADMSG;
    *tick = m.tick;
    return 0;
}

int node_daemon_frame(node_daemon_t *d, const struct can_frame *f, uint64_t t_us)
{
    const node_desc_t *desc;

    if (d == NULL || f == NULL)
        return -EINVAL;
    desc = d->desc;
    /* the master's own Sync never comes back; the Acks are its frames (on_frame) */
    if (d->lockstep && desc->master == NULL && (f->can_id & CAN_EFF_FLAG) == 0 &&
        f->can_id == desc->sync_id) {
        uint32_t tick = 0, period_ms = 0;
        if (!d->have_codecs || decode_sync(d, f, &tick, &period_ms) < 0) {
            d->sync_rejected++;
            return -EBADMSG;
        }
        if (d->have_tick && tick == d->last_tick) {
            /* the plant repeated the sync (our ack was late): answer, do not step twice */
            d->sync_repeated++;
            if (!d->ack_pending)
                send_ack(d, tick);
            return 0;
        }
        d->syncs++;
        if (d->n_after > 0) {
            d->pending = 1;
            d->pending_tick = tick;
            d->pending_period_ms = period_ms;
            d->pending_acked = 0;
            return 0;
        }
        step_tick(d, tick, period_ms);
        return 1;
    }
    for (unsigned i = 0; d->lockstep && desc->master == NULL && i < d->n_after; i++) {
        uint32_t tick = 0;

        if ((f->can_id & CAN_EFF_FLAG) != 0 || f->can_id != desc->step_after[i])
            continue;
        if (!d->have_codecs || decode_after_ack(d, i, f, &tick) < 0) {
            d->sync_rejected++;
            return -EBADMSG;
        }
        if (!d->pending || tick != d->pending_tick)
            return 0; /* not the tick we wait for (a repeat, or before our first sync) */
        d->pending_acked |= 1u << i;
        if (d->pending_acked != (1u << d->n_after) - 1u)
            return 0;
        d->pending = 0;
        step_tick(d, tick, d->pending_period_ms);
        return 1;
    }
    d->frames++;
    if (desc->on_frame != NULL)
        desc->on_frame(desc->ctx, f, d->lockstep ? d->last_now_us : t_us);
    return 0;
}

/* ---- sd_notify ---------------------------------------------------------- */

int node_sd_notify(const char *state)
{
    const char *path = getenv("NOTIFY_SOCKET");
    struct sockaddr_un sa;
    size_t len;
    socklen_t sa_len;
    ssize_t n;
    int fd, r = 0;

    if (path == NULL || path[0] == '\0')
        return 1;
    if (state == NULL)
        return -EINVAL;
    len = strlen(path);
    if ((path[0] != '/' && path[0] != '@') || len >= sizeof(sa.sun_path))
        return -EINVAL;
    memset(&sa, 0, sizeof(sa));
    sa.sun_family = AF_UNIX;
    memcpy(sa.sun_path, path, len);
    if (path[0] == '@')
        sa.sun_path[0] = '\0'; /* abstract namespace */
    sa_len = (socklen_t)(offsetof(struct sockaddr_un, sun_path) + len + (path[0] == '/' ? 1 : 0));

    fd = socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC, 0);
    if (fd < 0)
        return -errno;
    n = sendto(fd, state, strlen(state), MSG_NOSIGNAL, (const struct sockaddr *)&sa, sa_len);
    if (n < 0)
        r = -errno;
    close(fd);
    return r;
}

/* ---- the run (logs) ----------------------------------------------------- */

static uint64_t clock_us(clockid_t id)
{
    struct timespec ts;
    clock_gettime(id, &ts);
    return (uint64_t)ts.tv_sec * 1000000u + (uint64_t)ts.tv_nsec / 1000u;
}

/*
 * The kernel stamps frames on CLOCK_REALTIME; the nodes live on
 * CLOCK_MONOTONIC. A frame's monotonic time is "now" less its age, "now"
 * read once per wake-up (rt_clock_pair()).
 */
typedef struct {
    uint64_t mono_us, real_ns;
    uint64_t
        unstamped_us; /* a pair on the offset alone (rt_stamp_pair()): the time of a frame without a stamp */
} clock_pair_t;

static uint64_t rx_monotonic_us(const can_rx_t *rx, const clock_pair_t *c)
{
    uint64_t age_us;

    if (rx->rx_realtime_ns == 0 && c->unstamped_us != 0)
        return c->unstamped_us;
    if (rx->rx_realtime_ns == 0 || c->real_ns <= rx->rx_realtime_ns)
        return c->mono_us;
    age_us = (c->real_ns - rx->rx_realtime_ns) / 1000u;
    return age_us < c->mono_us ? c->mono_us - age_us : 0;
}

/* A frame the scenario's faults let through (or made up), in lockstep: stamped by the sync. */
static void faulted_frame(void *ctx, const struct can_frame *f)
{
    node_daemon_frame(ctx, f, 0);
}

void node_daemon_faults_own(node_daemon_t *d, const struct can_frame *f)
{
    if (d->faults != NULL)
        node_faults_rx(d->faults, f, true, faulted_frame, d);
}

/*
 * Every frame queued on @s through node_daemon_frame(), in queue order, a
 * recvmmsg batch at a time; in real time stamped through @c (the clocks read
 * once for the wake-up), in lockstep (@c NULL) not at all. Return -EAGAIN
 * once the queue is empty, or the receive error that stopped it.
 */
static int drain_sock(node_daemon_t *d, can_sock_t *s, const clock_pair_t *c)
{
    can_rx_t rx[CAN_SOCK_RECV_MAX];
    size_t nd = 0; /* not set by a receive that fails at once (a closed socket) */
    int r;

    do {
        r = can_sock_recv_many(s, rx, CAN_SOCK_RECV_MAX, &nd);
        d->rx_batches++;
        for (size_t i = 0; i < nd; i++) {
            const struct can_frame *f = &rx[i].frame;
            struct can_frame checked;
            uint64_t t_us = c != NULL ? rx_monotonic_us(&rx[i], c) : 0;

            if (d->secoc != NULL) { /* checked and back to the classical frame, or nothing for the node */
                if (!node_secoc_rx(d->secoc, &rx[i], d->lockstep ? d->last_now_us : t_us, &checked))
                    continue;
                f = &checked;
            }
            if (d->faults != NULL) { /* lockstep only */
                node_faults_rx(d->faults, f, false, faulted_frame, d);
                continue;
            }
            node_daemon_frame(d, f, t_us);
            if (t_us > d->rt_newest_rx_us)
                d->rt_newest_rx_us = t_us;
        }
    } while (r == CAN_SOCK_RECV_MAX);
    return r < 0 ? r : -EAGAIN;
}

uint64_t node_daemon_clock_us(node_daemon_t *d)
{
    d->rt_syscalls++;
    return clock_us(CLOCK_MONOTONIC);
}

static void retry_cb(void *ctx, uint64_t expirations)
{
    (void)expirations;
    node_daemon_retry_ack(ctx);
}

static void arm_retry(node_daemon_t *d, int on)
{
    if (d->loop.epfd < 0 || !d->lockstep)
        return; /* no loop (unit tests): the caller retries by hand */
    evloop_set_timer(&d->loop, on ? NODE_DAEMON_RETRY_us : 0, retry_cb, d);
}

static void count_recv_end(node_daemon_t *d, int r)
{
    if (r != -EAGAIN && r != -ENETDOWN)
        d->bad_frames++;
}

void node_daemon_drain(node_daemon_t *d)
{
    count_recv_end(d, drain_sock(d, &d->sock, NULL));
}

/* ---- real time: one wake-up, one drain, one step, one send per cycle ------ */

/* Real time: the cycle timer fired; served after the dispatch (rt_serve()). */
static void tick_cb(void *ctx, uint64_t expirations)
{
    node_daemon_t *d = ctx;

    d->rt_timer = 1;
    d->rt_expirations = expirations;
}

/*
 * The clocks of a real-time wake-up: CLOCK_MONOTONIC read, CLOCK_REALTIME
 * (for the kernel's receive stamps) from the offset between the two, read
 * again once a second: one system call a wake-up instead of two (under UML
 * each is dear), and the offset only moves with a clock step or NTP's slew.
 */
#define RT_CLOCK_OFFSET_EVERY_us 1000000u
static clock_pair_t rt_clock_pair(node_daemon_t *d)
{
    clock_pair_t c = { 0, 0, 0 };

    /*
     * A timer-stepped node woken by its periodic timer steps at the grid
     * point the kernel says it reached (the deadline, plus a period per
     * further expiration): no clock read. Frames that came in during the
     * wake-up's latency count as received at that grid point.
     */
    if (d->rt_timer && !d->rt_bell && !d->rt.event_stepped && d->rt_expirations > 0)
        c.mono_us = d->rt_armed_us + (d->rt_expirations - 1) * d->rt.period_us;
    if (c.mono_us == 0 || !d->rt_offset_valid || c.mono_us - d->rt_offset_at_us >= RT_CLOCK_OFFSET_EVERY_us) {
        c.mono_us = clock_us(CLOCK_MONOTONIC);
        d->rt_syscalls++;
    }

    if (!d->rt_offset_valid || c.mono_us - d->rt_offset_at_us >= RT_CLOCK_OFFSET_EVERY_us) {
        c.real_ns = clock_us(CLOCK_REALTIME) * 1000u;
        d->rt_syscalls++;
        d->rt_offset_ns = (int64_t)(c.real_ns - c.mono_us * 1000u);
        d->rt_offset_at_us = c.mono_us;
        d->rt_offset_valid = 1;
    } else {
        c.real_ns = c.mono_us * 1000u + (uint64_t)d->rt_offset_ns;
    }
    return c;
}

/* When the timer should fire: the cycle's deadline, or the node's own request if sooner. */
static uint64_t rt_deadline_us(const node_daemon_t *d)
{
    uint64_t at = rt_cycle_deadline_us(&d->rt);

    return d->rt_wake_req_us != 0 && d->rt_wake_req_us < at ? d->rt_wake_req_us : at;
}

void node_daemon_rt_wake_at(node_daemon_t *d, uint64_t t_us)
{
    if (d != NULL && !d->lockstep && d->rt.event_stepped &&
        (d->rt_wake_req_us == 0 || t_us < d->rt_wake_req_us))
        d->rt_wake_req_us = t_us;
}

static int rt_arm(node_daemon_t *d)
{
    uint64_t at = rt_deadline_us(d);
    /* timer-stepped: the kernel keeps the grid; event-stepped: a one-shot moved after each cycle */
    uint32_t period_us = d->rt.event_stepped ? 0 : (uint32_t)d->rt.period_us;
    int r = evloop_set_timer_at(&d->loop, at, period_us, tick_cb, d);

    if (r == 0)
        d->rt_armed_us = at;
    return r;
}

/*
 * A doorbell wake-up of an event-stepped node needs no clock read: the frame
 * that rang was stamped by the kernel when it arrived, and the stamps turn
 * into CLOCK_MONOTONIC through the offset alone (rx_monotonic_us() with a
 * pair on the offset). So the node steps at the newest receive time of its
 * drain, and the lever frame's answer leaves after one system call
 * (recvmmsg) instead of two. The clock is read as before when the offset is
 * due again, when the socket gives no stamps, or when the drain brought no
 * frame (the bell's frame was read by the step before).
 */
static int rt_bell_only(const node_daemon_t *d)
{
    return d->rt_bell && !d->rt_timer && d->rt.event_stepped && d->rt_offset_valid &&
           !d->sock.no_timestamps && d->rt_now_us - d->rt_offset_at_us < RT_CLOCK_OFFSET_EVERY_us;
}

/* The pair of a stamped drain: every frame's time is its stamp less the offset (rx_monotonic_us()). */
static clock_pair_t rt_stamp_pair(const node_daemon_t *d)
{
    /* "now" beyond any stamp, so each frame's time is its stamp less the offset */
    clock_pair_t c = { UINT64_MAX / 4000u, 0, d->rt_now_us };

    c.real_ns = c.mono_us * 1000u + (uint64_t)d->rt_offset_ns;
    return c;
}

/* The step after the drain: the node's frames out in one sendmmsg, then the bookkeeping. */
static void rt_step(node_daemon_t *d, uint64_t now_us, uint64_t due_us)
{
    const node_desc_t *desc = d->desc;

    d->rt_wake_req_us = 0;
    /*
     * A wake-up this late says the host stopped the node, but not since when:
     * it may have been stopped while it slept, before its deadline, and its
     * senders with it (a host that stops one process of the guest mostly
     * stops them all). So the node is told it was not running since its last
     * step, not since the deadline: two stops in a row with one short step
     * between them otherwise left up to a sleep each uncounted (an input then
     * timed out after 96 ms of silence of which the node had run 31).
     */
    if (rt_cycle_stall(&d->rt, due_us, now_us) != 0 && desc->on_stall != NULL)
        desc->on_stall(desc->ctx, d->rt_ran_us != 0 && d->rt_ran_us < due_us ? d->rt_ran_us : due_us, now_us);
    d->rt_ran_us = now_us;
    d->tx.batching = 1;
    d->ticks++;
    if (desc->on_tick != NULL)
        desc->on_tick(desc->ctx, now_us, &d->tx);
    (void)node_tx_flush(&d->tx);
    d->tx.batching = 0;
    if (desc->master != NULL)
        node_master_rt_stepped(d);
    if (!d->rt.event_stepped)
        d->rt_armed_us = rt_cycle_deadline_us(&d->rt); /* the kernel's periodic timer, on the same grid */
    else if (rt_deadline_us(d) != d->rt_armed_us) {
        d->rearms++;
        int r = rt_arm(d);
        if (r < 0)
            log_warn("cannot move the cycle timer: %s", strerror(-r));
    }
    if (d->rt_discard_due) {
        d->rt_discard_due = 0;
        count_recv_end(d, can_sock_discard(&d->wake));
        d->rt_syscalls++;
    }
}

/*
 * What the timer or the doorbell woke the loop for: the clocks read once (or
 * not at all, rt_bell_only()), every queued frame in (recvmmsg batches,
 * kernel receive times), one step, the step's frames out in one sendmmsg. A
 * wake-up that is not a step (the timer of an event-stepped node moved
 * meanwhile) reads nothing. A wake-up later than RT_STALL_MIN_us after the
 * timer's deadline is a stall: counted, and given to the node (on_stall).
 */
static void rt_serve(node_daemon_t *d)
{
    uint64_t due_us = d->rt_armed_us;
    clock_pair_t c;
    rt_step_t step;

    if (!d->rt_timer && !d->rt_bell)
        return;
    d->rt_newest_rx_us = 0;
    if (rt_bell_only(d)) {
        c = rt_stamp_pair(d);
        count_recv_end(d, drain_sock(d, &d->sock, &c));
        if (d->rt_newest_rx_us != 0) {
            uint64_t now_us = d->rt_newest_rx_us > d->rt_now_us ? d->rt_newest_rx_us : d->rt_now_us;

            d->rt_bell = 0;
            d->rt_now_us = now_us;
            d->rt_fresh = 1;
            (void)rt_cycle_event(&d->rt, now_us); /* an event always steps */
            rt_step(d, now_us, due_us);
            return;
        }
    }
    c = rt_clock_pair(d);
    /* The timer fired, so its deadline has passed, whatever a coarse clock says (UML's lags by a few µs). */
    if (d->rt_timer && !d->rt_bell && c.mono_us < d->rt_armed_us) {
        c.real_ns += (d->rt_armed_us - c.mono_us) * 1000u;
        c.mono_us = d->rt_armed_us;
    }
    d->rt_now_us = c.mono_us;
    d->rt_fresh = 1;
    step = d->rt_bell ? rt_cycle_event(&d->rt, c.mono_us) : rt_cycle_timer(&d->rt, c.mono_us);
    if (step == RT_STEP_NONE && d->rt_wake_req_us != 0 && c.mono_us >= d->rt_wake_req_us) {
        step = RT_STEP_EXTRA; /* the wake-up the node asked for (node_daemon_rt_wake_at()) */
        d->rt.steps++;
        d->rt_requested_steps++;
    }
    d->rt_timer = d->rt_bell = 0;
    if (step == RT_STEP_NONE)
        return;
    count_recv_end(d, drain_sock(d, &d->sock, &c));
    rt_step(d, c.mono_us, due_us);
}

/*
 * Lockstep: the wake socket is a doorbell. It holds copies of the one frame
 * this node steps on; the data socket holds every frame the node takes,
 * that one included, in bus order (see open_bus()). So the frames of the
 * nodes before this one in the chain queue up without waking it, and on the
 * bell the data socket is read as the single socket would have been: same
 * frames, same order, whatever the sender's pace.
 *
 * The bell is edge-triggered, its copies emptied every
 * CAN_SOCK_BELL_DRAIN_EVERY rings (can_sock_discard()): one wake-up and three
 * system calls a tick.
 */
static void wake_cb(void *ctx, int fd, uint32_t events)
{
    node_daemon_t *d = ctx;

    (void)fd;
    (void)events;
    if (++d->wake_rings % CAN_SOCK_BELL_DRAIN_EVERY == 0) {
        if (d->lockstep) {
            count_recv_end(d, can_sock_discard(&d->wake));
            d->rt_syscalls++;
        } else {
            d->rt_discard_due = 1; /* real time: after the send, off the lever -> command path */
        }
    }
    if (d->lockstep)
        count_recv_end(d, drain_sock(d, &d->sock, NULL));
    else
        d->rt_bell = 1; /* real time: served with the timer's, one step (rt_serve()) */
}

static int has_events(const node_desc_t *desc)
{
    return desc->event_ids[0] != 0;
}

/* The socket whose error frames and state the daemon reports. */
static const can_sock_t *state_sock(const node_daemon_t *d)
{
    return d->lockstep ? &d->wake : &d->sock;
}

int node_daemon_reload(node_daemon_t *d, char *err, size_t err_len)
{
    const node_desc_t *desc;
    size_t i;

    if (d == NULL || d->desc == NULL || err == NULL || err_len == 0)
        return -EINVAL;
    desc = d->desc;
    err[0] = '\0';
    for (i = 0; i < desc->n_params; i++)
        if (desc->params[i].scratch == NULL || desc->params[i].size == 0)
            return -EOPNOTSUPP;
    if (desc->n_params == 0 && desc->on_reload == NULL)
        return -EOPNOTSUPP; /* nothing to re-read (the plant's scenario is fixed for its run) */
    if (desc->n_params > 0) {
        int r = load_all(d, 1, err, err_len);
        if (r < 0)
            return r;
        for (i = 0; i < desc->n_params; i++)
            memcpy(desc->params[i].cfg, desc->params[i].scratch, desc->params[i].size);
    }
    if (desc->on_reload != NULL && desc->on_reload(desc->ctx) < 0) {
        snprintf(err, err_len, "the node refused the new configuration");
        return -EINVAL;
    }
    return 0;
}

static void reload_cb(void *ctx)
{
    node_daemon_t *d = ctx;
    char err[512];
    int r = node_daemon_reload(d, err, sizeof(err));

    if (r == -EOPNOTSUPP)
        log_info("SIGHUP: this node does not re-read its configuration");
    else if (r < 0)
        log_error("reload: %s; keeping the configuration in effect", err);
    else
        log_info("configuration reloaded");
}

/* The Ack (or the sync) whose arrival steps the node in lockstep: the last of step_after. */
static uint32_t wake_id(const node_desc_t *desc)
{
    uint32_t id = desc->sync_id;

    if (desc->master != NULL)
        return desc->master->wake_id;
    for (unsigned i = 0; i < NODE_DAEMON_MAX_AFTER && desc->step_after[i] != 0; i++)
        id = desc->step_after[i];
    return id;
}

static int open_sock(node_daemon_t *d, can_sock_t *s, const struct can_filter *filt, size_t n)
{
    int r = can_sock_open(s, d->ifname);

    if (r == -ENODEV) {
        log_error("interface '%s' does not exist", d->ifname);
        return r;
    }
    if (r < 0) {
        log_error("cannot open a CAN socket on '%s': %s", d->ifname, strerror(-r));
        return r;
    }
    /* CAN FD before the filters: once a test sees this receiver registered, it takes FD frames too. */
    if (d->secoc != NULL && (r = can_sock_enable_fd(s)) < 0) {
        log_error("%s: no CAN FD frames (the security profile needs them): %s", d->ifname, strerror(-r));
        return r;
    }
    r = can_sock_set_filters(s, filt, n);
    if (r < 0) {
        log_error("%s: cannot set receive filters: %s", d->ifname, strerror(-r));
        return r;
    }
    {
        char missing[256];
        if (can_sock_missing_options(s, missing, sizeof(missing)) > 0)
            log_warn("%s: this system knows no %s: running without", d->ifname, missing);
    }
    if (can_sock_set_rcvbuf(s, RCVBUF_bytes) < 0)
        log_debug("%s: receive buffer left at the default size", d->ifname);
    return 0;
}

/*
 * Real time: one socket with the node's filters. Lockstep: that socket, the
 * data socket, also takes the sync and the step_after Acks and is never
 * polled; a second, the wake socket, takes the frame the node steps on (the
 * last step_after Ack, or the sync) alone and is the one polled (wake_cb()),
 * so the node wakes once a tick instead of once per sender (under UML every
 * wake-up and system call is dear). Error frames and the bus state are read
 * on the polled socket.
 */
/*
 * The node's BU_ name in the DBC, for its keys and its [fault] entries: the
 * sender of its Ack, or for the lockstep master the sender of the Sync it
 * sends (the program name if the DBC has neither).
 */
static const char *dbc_node_name(const node_desc_t *desc)
{
    const ecbs_msg_info_t *m = ecbs_msg_find(desc->master != NULL ? desc->sync_id : desc->ack_id, false);

    return m != NULL ? m->sender : desc->name;
}

/* The config's [fault] entries, this node receiving as its DBC name. */
static int open_faults(node_daemon_t *d, const struct can_filter *filt, size_t n)
{
    char err[512];
    int r = node_faults_open(&d->faults, d->config_path, dbc_node_name(d->desc), filt, n, d->lockstep, err,
                             sizeof(err));

    if (r < 0)
        log_error("%s", err);
    else if (d->faults != NULL)
        log_info("%zu [fault] entries from %s on the receive path", d->faults->plan.n, d->config_path);
    return r;
}

static int open_bus(node_daemon_t *d)
{
    const node_desc_t *desc = d->desc;
    struct can_filter filt[NODE_DAEMON_MAX_FILTERS];
    const canid_t exact = CAN_SFF_MASK | CAN_EFF_FLAG | CAN_RTR_FLAG;
    uint32_t wake = wake_id(desc);
    size_t n = 0, i;
    int r;

    if (desc->n_filters + 1 + NODE_DAEMON_MAX_AFTER > NODE_DAEMON_MAX_FILTERS) {
        log_error("%zu receive filters: at most %d", desc->n_filters,
                  NODE_DAEMON_MAX_FILTERS - 1 - NODE_DAEMON_MAX_AFTER);
        return -EINVAL;
    }
    for (i = 0; i < desc->n_filters; i++)
        filt[n++] = desc->filters[i];
    if (d->secoc != NULL) { /* the senders' synchronisation frames */
        if (n + ECBS_SECOC_SYNC_COUNT + 1 + NODE_DAEMON_MAX_AFTER > NODE_DAEMON_MAX_FILTERS) {
            log_error("%zu receive filters and the security profile's syncs: at most %d", n,
                      NODE_DAEMON_MAX_FILTERS);
            return -EINVAL;
        }
        for (i = 0; i < ECBS_SECOC_SYNC_COUNT; i++)
            filt[n++] = (struct can_filter){ ecbs_secoc_syncs[i].sync_id, exact };
    }
    if (d->lockstep && desc->master == NULL) { /* the master's filters have the Acks it waits for */
        filt[n++] = (struct can_filter){ desc->sync_id, exact };
        for (i = 0; i < NODE_DAEMON_MAX_AFTER && desc->step_after[i] != 0; i++)
            filt[n++] = (struct can_filter){ desc->step_after[i], exact };
    }
    if ((r = open_sock(d, &d->sock, filt, n)) < 0)
        return r;
    if ((r = open_faults(d, filt, n)) < 0)
        return r;
    if (!d->lockstep) {
        /* The doorbell of the event frames; the data socket keeps the error frames and the state. */
        if (!has_events(desc))
            return 0;
        n = 0;
        for (i = 0; i < NODE_DAEMON_MAX_EVENTS && desc->event_ids[i] != 0; i++)
            filt[n++] = (struct can_filter){ desc->event_ids[i], exact };
        if ((r = open_sock(d, &d->wake, filt, n)) < 0)
            return r;
        if ((r = can_sock_set_err_mask(&d->wake, 0)) < 0)
            log_error("%s: cannot set the error mask: %s", d->ifname, strerror(-r));
        return r;
    }
    if ((r = can_sock_set_err_mask(&d->sock, 0)) < 0) {
        log_error("%s: cannot set the error mask: %s", d->ifname, strerror(-r));
        return r;
    }
    filt[0] = (struct can_filter){ wake, exact };
    return open_sock(d, &d->wake, filt, 1);
}

static void close_bus(node_daemon_t *d)
{
    node_faults_close(d->faults);
    d->faults = NULL;
    can_sock_close(&d->sock);
    can_sock_close(&d->wake);
}

/*
 * Whether the loop iteration that handled @handled events runs the bus
 * supervision (watchdog, presence, state: bus_supervise.h): in real time
 * every time (one clock read per 10 ms tick); in lockstep on a timeout and
 * every 16th wake-up, so a lockstep tick costs no extra system call (the
 * sleep limit is then the one computed at the last supervision: a lockstep
 * run is a test set-up, where late pings do not matter).
 */
static int supervise_now(const node_daemon_t *d, int handled)
{
    static unsigned n;

    return !d->lockstep || handled == 0 || ++n % 16 == 0;
}

void node_daemon_stop(node_daemon_t *d)
{
    evloop_stop(&d->loop);
}

int node_daemon_main(const node_desc_t *desc, int argc, char **argv)
{
    static node_daemon_t d; /* one per process; static keeps it off the stack */
    char err[512];
    int r;

    r = node_daemon_parse_args(&d, desc, argc, argv, err, sizeof(err));
    if (r < 0) {
        fprintf(stderr, "%s: %s\n", desc->name, err);
        return NODE_EXIT_USAGE;
    }
    if (r == NODE_ARGS_HELP) {
        node_daemon_usage(desc, stdout);
        return NODE_EXIT_OK;
    }
    if (r == NODE_ARGS_VERSION) {
        printf("%s %s\n", desc->name, ECBS_VERSION);
        return NODE_EXIT_OK;
    }
    log_setup(desc->name, log_level_from_flags(d.verbose, d.quiet));
    if (d.config_path == NULL && desc->default_config == NULL)
        d.config_path = bus_default_config(); /* the installed one, if there */
    r = node_daemon_configure(&d, err, sizeof(err));
    if (r < 0) {
        log_error("%s", err);
        return NODE_EXIT_USAGE;
    }
    return node_daemon_run(&d);
}

int node_daemon_run(node_daemon_t *d)
{
    static bus_sup_t sup;
    const node_desc_t *desc = d->desc;
    can_sock_t *socks[2]; /* the state socket first: its error frames and state count */
    unsigned n_socks;
    char err[512];
    int r, timeout_ms;

    if (desc->period_ms == 0 || desc->period_ms > 60000) {
        log_error("descriptor: period_ms %" PRIu32 " is outside 1..60000", desc->period_ms);
        return NODE_EXIT_FAILURE;
    }
    {
        static bus_cfg_t bus;
        r = bus_cfg_load(&bus, d->config_path ? d->config_path : desc->default_config, d->sets, d->n_sets,
                         err, sizeof(err));
        if (r < 0) {
            log_error("%s", err);
            return NODE_EXIT_USAGE;
        }
        bus_sup_init(&sup, &bus, d->ifname, node_sd_notify, clock_us(CLOCK_MONOTONIC));
        d->ifname = sup.ifname;
    }
    if (d->dump_config) {
        size_t i;
        for (i = 0; i < desc->n_params; i++)
            params_print(desc->params[i].defs, desc->params[i].n, desc->params[i].cfg, stdout);
        params_print(bus_param_defs, bus_param_count, &sup.cfg, stdout);
    }
    {
        static rt_sched_cfg_t rts;
        r = rt_sched_cfg_load(&rts, d->config_path ? d->config_path : desc->default_config, d->sets,
                              d->n_sets, err, sizeof(err));
        if (r < 0) {
            log_error("%s", err);
            return NODE_EXIT_USAGE;
        }
        if (!d->dump_config && rt_sched_apply(&rts, err, sizeof(err)) < 0) {
            log_error("%s", err);
            return NODE_EXIT_FAILURE;
        }
        if (d->dump_config)
            params_print(rt_sched_param_defs, rt_sched_param_count, &rts, stdout);
        else if (rts.realtime_priority > 0)
            log_info("SCHED_FIFO priority %d, memory locked", rts.realtime_priority);
    }
    if (d->dump_config)
        return NODE_EXIT_OK;
    if (sup.cfg.security == BUS_SECURITY_SECOC) {
        static node_secoc_t secoc;
        r = node_secoc_open(&secoc, &sup.cfg, dbc_node_name(desc), err, sizeof(err));
        if (r < 0) {
            log_error("%s", err);
            return NODE_EXIT_USAGE;
        }
        d->secoc = &secoc;
        d->tx.io = d;
        d->tx.send = secoc_send;
        d->tx.send_many = secoc_send_many;
    }
    if (d->lockstep && desc->master == NULL) {
        r = node_daemon_lockstep_setup(d);
        if (r < 0) {
            log_error("lockstep: sync 0x%03" PRIX32 " / ack 0x%03" PRIX32 " not usable from the DBC: %s",
                      desc->sync_id, desc->ack_id, strerror(-r));
            return NODE_EXIT_FAILURE;
        }
    }
    if (bus_sup_bring_up(&sup) < 0) /* logs why */
        return NODE_EXIT_FAILURE;
    r = open_bus(d); /* logs its own failure */
    if (r < 0) {
        close_bus(d);
        return NODE_EXIT_FAILURE;
    }
    r = evloop_init(&d->loop);
    /* Only the doorbell and the timer wake the loop; the data socket is read when they do. */
    if (r == 0 && (d->lockstep || has_events(desc)))
        r = evloop_add_fd(&d->loop, d->wake.fd, EPOLLIN | EPOLLET, wake_cb, d);
    if (r == 0 && !d->lockstep) {
        uint64_t now_us = clock_us(CLOCK_MONOTONIC);

        rt_cycle_init(&d->rt, desc->period_ms * 1000u, has_events(desc), 0, now_us);
        if (desc->master !=
            NULL) /* the plant's ticks are the grid itself (k x period), the nodes half after */
            d->rt.next_us = (now_us / d->rt.period_us + 1) * d->rt.period_us;
        r = rt_arm(d);
    }
    if (r < 0) {
        log_error("start-up on '%s' failed: %s", d->ifname, strerror(-r));
        evloop_close(&d->loop);
        close_bus(d);
        return NODE_EXIT_FAILURE;
    }
    evloop_set_reload(&d->loop, reload_cb, d);
    if (desc->on_start != NULL) {
        r = desc->on_start(desc->ctx, d);
        if (r < 0) {
            log_error("start-up failed: %s", strerror(-r));
            evloop_close(&d->loop);
            close_bus(d);
            return NODE_EXIT_FAILURE;
        }
    }
    /* READY=1 comes from bus_sup_poll() once the interface is up */
    socks[0] = d->lockstep ? &d->wake : &d->sock; /* state_sock() */
    socks[1] = d->lockstep ? &d->sock : &d->wake;
    n_socks = d->lockstep || has_events(desc) ? 2 : 1;
    log_info("running on %s, %s", d->ifname,
             !d->lockstep ? "real time"
                          : (desc->master ? "lockstep time master" : "lockstep (one step per PLANT_Sync)"));

    timeout_ms = bus_sup_timeout_ms(&sup, clock_us(CLOCK_MONOTONIC));
    if (desc->master != NULL)
        d->master_start_us = d->master_last_sync_us = clock_us(CLOCK_MONOTONIC);
    while (!d->loop.stop) {
        int sleep_ms = d->lockstep && desc->master ? node_master_turn(d, timeout_ms) : timeout_ms;

        if (d->loop.stop)
            break;
        r = evloop_run_once(&d->loop, sleep_ms);
        if (r < 0) {
            log_error("event loop: %s", strerror(-r));
            break;
        }
        d->rt_fresh = 0;
        if (!d->lockstep)
            rt_serve(d);
        else if (desc->master != NULL)
            node_master_woken(d);
        if (supervise_now(d, r)) {
            uint64_t now_us = d->rt_fresh ? d->rt_now_us : clock_us(CLOCK_MONOTONIC);

            if (d->secoc != NULL && !d->lockstep) /* lockstep: once a step, on model time */
                node_secoc_poll(d->secoc, now_us);
            d->rt_syscalls += d->rt_fresh ? 0 : 1;
            if (bus_sup_poll(&sup, socks, n_socks, now_us) == BUS_SUP_EXIT) {
                r = -ENODEV;
                break;
            }
            timeout_ms = bus_sup_timeout_ms(&sup, now_us);
            node_rx_note_bus_lost(sup.seen_rx_overflow + sup.seen_ctrl_overflow); /* into RxErrorCount */
        }
    }

    node_sd_notify("STOPPING=1");
    if (desc->on_stop != NULL)
        desc->on_stop(desc->ctx, &d->tx);
    log_info("stopped%s%s: %" PRIu64 " steps, %" PRIu64 " frames in, tx ok %" PRIu64 " again %" PRIu64
             " nobufs %" PRIu64 " down %" PRIu64 ", timer overruns %" PRIu64 ", syncs rejected %" PRIu64
             ", bus %s",
             d->loop.stop_signo ? " by " : "", d->loop.stop_signo ? strsignal(d->loop.stop_signo) : "",
             d->ticks, d->frames, d->tx.ok, d->tx.again, d->tx.nobufs, d->tx.down, d->loop.timer_missed,
             d->sync_rejected, can_bus_state_name(state_sock(d)->state));
    if (d->secoc != NULL)
        node_secoc_close(d->secoc);
    if (!d->lockstep)
        log_info(
            "real time: %" PRIu64 " wake-ups, %" PRIu64 " steps (%" PRIu64 " on events, %" PRIu64
            " extra, %" PRIu64 " fallback), %" PRIu64 " overruns, max late %" PRIu64 " us, %" PRIu64
            " receive batches, %" PRIu64 " send batches, %" PRIu64 " timer moves, %" PRIu64
            " requested steps, %" PRIu64 " loop system calls, %" PRIu64 " stalls, longest stall %" PRIu64
            " us",
            d->rt.wakeups, d->rt.steps, d->rt.event_steps, d->rt.extra_steps, d->rt.fallback_steps,
            d->rt.overruns, d->rt.max_late_us, d->rx_batches, d->tx.batches, d->rearms, d->rt_requested_steps,
            /* everything the loop calls on its way: the bus check once a second not counted */
            d->rt_syscalls + d->loop.waits + d->loop.timer_ticks + d->rx_batches + d->tx.batches + d->rearms,
            d->rt.stalls, d->rt.max_stall_us);
    evloop_close(&d->loop);
    close_bus(d);
    return r < 0 || d->failed ? NODE_EXIT_FAILURE : NODE_EXIT_OK;
}
