/*
 * main.c - ecbs-monitor: the system's state and health on a live CAN
 * interface or from a candump log, in a terminal (ncurses).
 *
 * Live: every frame is read (recvmmsg batches, kernel timestamps) and
 * counted before anything is drawn; the screen is redrawn every --refresh
 * ms, and while paused only the drawing stops, never the counting. Frames the
 * kernel dropped because the monitor fell behind are shown (SO_RXQ_OVFL).
 * Log: frames are played at their recorded pace times --speed, with pause
 * and single steps.
 */
#include <errno.h>
#include <float.h>
#include <getopt.h>
#include <inttypes.h>
#include <math.h>
#include <poll.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "can_socket.h"
#include "mon_stats.h"
#include "mon_ui.h"
#include "mon_view.h"
#include "tools/bench/bench_cli.h"
#include "tools/bench/bench_log.h"
#include "tools/bench/bench_names.h"

#define PROG       "ecbs-monitor"
#define EXIT_USAGE BENCH_EXIT_USAGE
/* 32 MiB (the kernel doubles it): some 40 000 frames, seconds of a busy bus while the monitor is not
 * scheduled (a loaded machine, User-Mode Linux); beyond net.core.rmem_max it needs root (SO_RCVBUFFORCE). */
#define RCVBUF_bytes      (1 << 25)
#define MAX_MSG_LINES     (MON_MAX_MSGS + 1)
#define PANE_LINES        16
#define MAX_SILENT_EVENTS 32

typedef struct {
    const char *ifname, *log_path, *dbc_path, *summary_path, *record_path;
    double speed;
    uint32_t bitrate;
    int refresh_ms;
    double duration_s;
    double stop_at_s; /* log: pause once the log's time passes this, seconds from its start (<0: never) */
    int batch, start_paused;
} opts_t;

typedef struct {
    opts_t o;
    mon_stats_t st;
    bench_names_t names;
    can_sock_t sock;
    bench_log_t log;
    size_t log_pos;
    int paused;
    uint64_t log_t0_us, log_clock_us; /* log time at the start, and the log time played to */
    int quit;
    FILE *record; /* --log: every frame received, candump -L form */
    /* Each time a node's pane first showed SILENT: how long after its last frame (--summary). */
    bool was_silent[8];
    struct {
        const char *node;
        double after_ms;
    } silent[MAX_SILENT_EVENTS];
    size_t n_silent;
} mon_t;

static void usage(FILE *out)
{
    fprintf(
        out,
        "Usage: ecbs-monitor -i IFACE [options]\n"
        "       ecbs-monitor -r LOG [--speed X] [options]\n"
        "The ECBS bus in a terminal: each node's state, mode, faults and key values, per message\n"
        "its period against the DBC cycle time, E2E status and age, bus load and error frames.\n"
        "\n"
        "  -i, --interface IFACE  live CAN interface (e.g. vcan0, can0)\n"
        "  -r, --read LOG         a candump -l log (or candump -ta output) instead; - = stdin\n"
        "  -s, --speed X          log replay speed, 1 = as recorded, 0 = as fast as possible (default 1)\n"
        "  -P, --paused           start a log replay paused\n"
        "  -S, --stop-at S        pause a log replay at S seconds of log time (after its frames of S)\n"
        "  -d, --dbc FILE         the DBC for value names and the bit rate (default %s)\n"
        "  -b, --bitrate BIT/S    bus bit rate for the load (default: the DBC's Baudrate)\n"
        "  -R, --refresh MS       redraw period (default 200)\n"
        "  -t, --duration S       quit after S seconds (default: run until q)\n"
        "  -B, --batch            no screen: run (until --duration, the log's end or a signal),\n"
        "                         then print the screen's text once on stdout\n"
        "  -j, --summary FILE     write the counts as JSON on exit\n"
        "  -l, --log FILE         live: also record every frame received to FILE (candump -L lines)\n"
        "  -h, --help;  -V, --version\n"
        "\n"
        "Keys: q quit, p or space pause/resume (live: the drawing stops, counting goes on),\n"
        "      n next frame (log, paused), + / - replay speed x2 / /2 (log).\n"
        "Exit status: 0 ok, 1 the interface or the log could not be used, 2 bad usage.\n",
        BENCH_DEFAULT_DBC);
}

static int parse_args(opts_t *o, int argc, char **argv)
{
    static const struct option lo[] = {
        { "interface", required_argument, NULL, 'i' },
        { "read", required_argument, NULL, 'r' },
        { "speed", required_argument, NULL, 's' },
        { "paused", no_argument, NULL, 'P' },
        { "stop-at", required_argument, NULL, 'S' },
        { "dbc", required_argument, NULL, 'd' },
        { "bitrate", required_argument, NULL, 'b' },
        { "refresh", required_argument, NULL, 'R' },
        { "duration", required_argument, NULL, 't' },
        { "batch", no_argument, NULL, 'B' },
        { "summary", required_argument, NULL, 'j' },
        { "log", required_argument, NULL, 'l' },
        { "help", no_argument, NULL, 'h' },
        { "version", no_argument, NULL, 'V' },
        { NULL, 0, NULL, 0 },
    };
    int c;
    unsigned long v;

    memset(o, 0, sizeof(*o));
    o->speed = 1.0;
    o->refresh_ms = 200;
    o->dbc_path = BENCH_DEFAULT_DBC;
    o->stop_at_s = -1.0;
    while ((c = getopt_long(argc, argv, "i:r:s:PS:d:b:R:t:Bj:l:hV", lo, NULL)) != -1) {
        switch (c) {
        case 'i':
            o->ifname = optarg;
            break;
        case 'r':
            o->log_path = optarg;
            break;
        case 'P':
            o->start_paused = 1;
            break;
        case 'd':
            o->dbc_path = optarg;
            break;
        case 'B':
            o->batch = 1;
            break;
        case 'j':
            o->summary_path = optarg;
            break;
        case 'l':
            o->record_path = optarg;
            break;
        case 's':
            if (bench_cli_number(PROG, "--speed", optarg, 0.0, 1e6, "must be a number >= 0", &o->speed) < 0)
                return -1;
            break;
        case 'b':
            if (bench_cli_count(PROG, "--bitrate", optarg, 1000, 10000000, "must be 1000..10000000 bit/s",
                                &v) < 0)
                return -1;
            o->bitrate = (uint32_t)v;
            break;
        case 'R':
            if (bench_cli_count(PROG, "--refresh", optarg, 10, 10000, "must be 10..10000 ms", &v) < 0)
                return -1;
            o->refresh_ms = (int)v;
            break;
        case 'S':
            if (bench_cli_number(PROG, "--stop-at", optarg, 0.0, INFINITY, "seconds of log time >= 0",
                                 &o->stop_at_s) < 0)
                return -1;
            break;
        case 't':
            /* DBL_TRUE_MIN, the smallest double above 0: "> 0" */
            if (bench_cli_number(PROG, "--duration", optarg, DBL_TRUE_MIN, INFINITY,
                                 "must be a number of seconds > 0", &o->duration_s) < 0)
                return -1;
            break;
        default: /* -h, -V or a usage error */
            return bench_cli_option(PROG, c, argv);
        }
    }
    if (optind < argc) {
        fprintf(stderr, "ecbs-monitor: unexpected argument '%s'\n", argv[optind]);
        return -1;
    }
    if ((o->ifname == NULL) == (o->log_path == NULL)) {
        fprintf(stderr, "ecbs-monitor: give exactly one of -i IFACE and -r LOG\n");
        return -1;
    }
    if (o->record_path && !o->ifname) {
        fprintf(stderr, "ecbs-monitor: --log records a live interface (-i)\n");
        return -1;
    }
    if (o->stop_at_s >= 0 && o->ifname) {
        fprintf(stderr, "ecbs-monitor: --stop-at goes with -r LOG\n");
        return -1;
    }
    if (o->batch && o->ifname && o->duration_s == 0.0) {
        fprintf(stderr, "ecbs-monitor: --batch on a live interface needs --duration\n");
        return -1;
    }
    return 0;
}

static uint64_t wall_us(void)
{
    struct timespec ts;

    clock_gettime(CLOCK_REALTIME, &ts);
    return (uint64_t)ts.tv_sec * 1000000u + (uint64_t)ts.tv_nsec / 1000u;
}

static const char *bus_state_name(can_bus_state_t s)
{
    static const char *const names[] = { "ACTIVE", "WARNING", "PASSIVE", "BUS-OFF", "DOWN" };

    return (unsigned)s < 5 ? names[s] : "?";
}

/* One frame as a candump -L line: "(sec.usec) IFACE ID#DATA" (extended ids with 8 digits). */
static void record_frame(FILE *f, const char *ifname, const struct can_frame *fr, uint64_t t_us)
{
    bool ext = (fr->can_id & CAN_EFF_FLAG) != 0;

    fprintf(f, "(%llu.%06llu) %s ", (unsigned long long)(t_us / 1000000u),
            (unsigned long long)(t_us % 1000000u), ifname);
    fprintf(f, ext ? "%08X#" : "%03X#", (unsigned)(fr->can_id & (ext ? CAN_EFF_MASK : CAN_SFF_MASK)));
    for (int i = 0; i < fr->len; i++)
        fprintf(f, "%02X", fr->data[i]);
    fputc('\n', f);
}

/* Every frame queued on the socket now, counted; stops at an empty queue. */
static int drain_socket(mon_t *m)
{
    can_rx_t rx[CAN_SOCK_RECV_MAX];

    for (;;) {
        size_t nd = 0;
        int r = can_sock_recv_many(&m->sock, rx, CAN_SOCK_RECV_MAX, &nd);

        for (size_t i = 0; i < nd; i++) {
            uint64_t t = rx[i].rx_realtime_ns ? rx[i].rx_realtime_ns / 1000u : wall_us();

            (void)mon_stats_frame(&m->st, &rx[i].frame, t);
            if (m->record)
                record_frame(m->record, m->o.ifname, &rx[i].frame, t);
        }
        if (r == -EAGAIN)
            return 0;
        if (r < 0)
            return r == -ENETDOWN ? 0 : r;
        if ((size_t)r < CAN_SOCK_RECV_MAX)
            return 0;
    }
}

static void play_one(mon_t *m)
{
    const bench_rec_t *r = &m->log.rec[m->log_pos++];
    uint64_t t = r->has_time ? (uint64_t)r->t_us : m->log_clock_us;

    if (t > m->log_clock_us)
        m->log_clock_us = t;
    if (r->error)
        mon_stats_error_frame(&m->st, t);
    else if (!r->skip)
        (void)mon_stats_frame(&m->st, &r->f, t);
}

/* Whether the next log frame lies beyond --stop-at: then the replay pauses before it (once). */
static bool at_stop(mon_t *m)
{
    const bench_rec_t *r = &m->log.rec[m->log_pos];
    uint64_t stop_us = m->log_t0_us + (uint64_t)(m->o.stop_at_s * 1e6 + 0.5);

    if (m->o.stop_at_s < 0 || !r->has_time || (uint64_t)r->t_us <= stop_us)
        return false;
    m->o.stop_at_s = -1.0; /* resuming plays on */
    m->paused = 1;
    if (stop_us > m->log_clock_us)
        m->log_clock_us = stop_us;
    return true;
}

/* Log frames due by @elapsed_us of wall time at the replay speed. */
static void play_until(mon_t *m, uint64_t elapsed_us)
{
    if (m->o.speed == 0.0) {
        while (m->log_pos < m->log.n && !at_stop(m))
            play_one(m);
        return;
    }
    uint64_t until = m->log_t0_us + (uint64_t)((double)elapsed_us * m->o.speed);
    while (m->log_pos < m->log.n) {
        const bench_rec_t *r = &m->log.rec[m->log_pos];

        if ((r->has_time && (uint64_t)r->t_us > until) || at_stop(m))
            break;
        play_one(m);
    }
    if (m->log_pos < m->log.n && until > m->log_clock_us)
        m->log_clock_us = until;
}

static void build_and_draw(mon_t *m, FILE *batch_out)
{
    static mon_line_t panes[8][PANE_LINES];
    static mon_line_t msgs[MAX_MSG_LINES];
    size_t pane_lines[8];
    mon_line_t status = { 0 };
    mon_status_t ss = { 0 };

    ss.source = m->o.ifname ? m->o.ifname : m->o.log_path;
    ss.bus_state = m->o.ifname ? bus_state_name(m->sock.state) : NULL;
    ss.rx_overflow = m->o.ifname ? m->sock.cnt.rx_overflow : 0;
    ss.paused = m->paused;
    ss.speed = m->o.ifname ? 0.0 : m->o.speed;
    ss.log_pos = m->log_pos;
    ss.log_len = m->log.n;
    if (m->o.ifname)
        m->st.error_frames = m->sock.cnt.err_frames;
    mon_view_status(&m->st, &ss, &status);
    size_t np = mon_view_pane_count();

    if (np > 8)
        np = 8;
    for (size_t p = 0; p < np; p++) {
        pane_lines[p] = mon_view_pane(&m->st, &m->names, p, panes[p], PANE_LINES);
        /* live: note when a silent node is first put on the screen (the monitor's own delay) */
        const char *node = mon_view_pane_node(p);
        bool silent = mon_node_health(&m->st, node) == MON_NODE_SILENT;
        if (m->o.ifname && silent && !m->was_silent[p] && m->n_silent < MAX_SILENT_EVENTS) {
            double last_ms = (double)m->st.now_us / 1000.0 - mon_node_age_ms(&m->st, node);

            m->silent[m->n_silent].node = node;
            m->silent[m->n_silent++].after_ms = (double)wall_us() / 1000.0 - last_ms;
        }
        m->was_silent[p] = silent;
    }
    size_t nm = mon_view_messages(&m->st, msgs, MAX_MSG_LINES);
    if (batch_out) {
        fprintf(batch_out, "%s\n", status.text);
        for (size_t p = 0; p < np; p++) {
            for (size_t i = 0; i < pane_lines[p]; i++)
                fprintf(batch_out, "%s%s\n", i ? "  " : "", panes[p][i].text);
        }
        for (size_t i = 0; i < nm; i++)
            fprintf(batch_out, "%s\n", msgs[i].text);
        return;
    }
    mon_ui_draw(&status, (const mon_line_t(*)[16])panes, pane_lines, np, msgs, nm,
                m->o.ifname ? "q quit  p pause" : "q quit  p pause  n next frame  + faster  - slower");
}

static void handle_key(mon_t *m, int k)
{
    switch (k) {
    case 'q':
    case 'Q':
        m->quit = 1;
        break;
    case 'p':
    case ' ':
        m->paused = !m->paused;
        break;
    case 'n':
        if (m->paused && m->log_pos < m->log.n)
            play_one(m);
        break;
    case '+':
        if (m->o.speed > 0 && m->o.speed < 1e5)
            m->o.speed *= 2.0;
        break;
    case '-':
        if (m->o.speed > 1e-3)
            m->o.speed /= 2.0;
        break;
    default:
        break;
    }
}

static int write_summary(const mon_t *m, const char *path)
{
    FILE *f = fopen(path, "w");

    if (f == NULL) {
        fprintf(stderr, "ecbs-monitor: %s: %s\n", path, strerror(errno));
        return -1;
    }
    fprintf(f,
            "{\"frames\":%" PRIu64 ",\"unknown\":%" PRIu64 ",\"error_frames\":%" PRIu64
            ",\"rx_overflow\":%" PRIu64 ",\"messages\":[",
            m->st.frames, m->st.unknown, m->st.error_frames, m->o.ifname ? m->sock.cnt.rx_overflow : 0);
    for (size_t i = 0; i < m->st.n_msgs; i++) {
        const mon_msg_t *x = &m->st.msg[i];
        const e2e_counters_t *c = mon_msg_e2e(x);

        fprintf(f,
                "%s{\"name\":\"%s\",\"frames\":%" PRIu64 ",\"rejected\":%" PRIu64 ",\"late_periods\":%" PRIu64
                ",\"out_of_range\":%" PRIu64,
                i ? "," : "", x->info->name, x->frames, x->rejected, x->late_periods, x->out_of_range);
        if (c)
            fprintf(f, ",\"wrong_crc\":%u,\"wrong_sequence\":%u,\"repeated\":%u,\"lost\":%u,\"timeouts\":%u",
                    c->wrong_crc, c->wrong_sequence, c->repeated, c->lost_frames, c->timeouts);
        fprintf(f, "}");
    }
    fprintf(f, "],\"silent_shown\":[");
    for (size_t i = 0; i < m->n_silent; i++)
        fprintf(f, "%s{\"node\":\"%s\",\"after_last_frame_ms\":%.1f}", i ? "," : "", m->silent[i].node,
                m->silent[i].after_ms);
    fprintf(f, "]}\n");
    return fclose(f) == 0 ? 0 : -1;
}

static int run(mon_t *m)
{
    uint64_t start = wall_us(), last_draw = 0, paused_at = 0, paused_total = 0;
    struct pollfd pfd[2];
    int npfd = 0;

    if (m->o.ifname) {
        pfd[npfd].fd = m->sock.fd;
        pfd[npfd++].events = POLLIN;
    }
    if (!m->o.batch) {
        pfd[npfd].fd = 0;
        pfd[npfd++].events = POLLIN;
    }
    while (!m->quit && !bench_stop_requested) {
        uint64_t now = wall_us();

        if (m->o.duration_s > 0 && (double)(now - start) >= m->o.duration_s * 1e6)
            break;
        if (m->o.ifname) {
            if (drain_socket(m) < 0) {
                mon_ui_stop();
                fprintf(stderr, "ecbs-monitor: %s: receive failed\n", m->o.ifname);
                return 1;
            }
            mon_stats_poll(&m->st, now);
        } else {
            if (m->paused && paused_at == 0)
                paused_at = now;
            if (!m->paused && paused_at) {
                paused_total += now - paused_at;
                paused_at = 0;
            }
            if (!m->paused)
                play_until(m, now - start - paused_total);
            mon_stats_poll(&m->st, m->log_clock_us);
            if (m->o.batch && (m->log_pos >= m->log.n || m->paused))
                break; /* the end of the log, or --stop-at */
        }
        if (!m->o.batch) {
            int k;

            int was_paused = m->paused;

            while ((k = mon_ui_key()) >= 0)
                handle_key(m, k);
            if (m->paused != was_paused)
                last_draw = 0; /* show PAUSED (or the resumed screen) at once */
            /* Live, a pause freezes the screen (the counting goes on); a paused log stands still anyway. */
            if ((last_draw == 0 || !m->paused || !m->o.ifname) &&
                now - last_draw >= (uint64_t)m->o.refresh_ms * 1000u) {
                build_and_draw(m, NULL);
                last_draw = now;
            }
        }
        /* Live: sleep until frames come (or the next redraw); a log: in small steps. */
        (void)poll(pfd, (nfds_t)npfd, m->o.ifname ? m->o.refresh_ms / 4 : 5);
    }
    if (m->o.ifname && drain_socket(m) == 0)
        mon_stats_poll(&m->st, wall_us());
    mon_ui_stop();
    if (m->o.batch)
        build_and_draw(m, stdout);
    return 0;
}

int main(int argc, char **argv)
{
    static mon_t m;
    char err[512];
    int r = parse_args(&m.o, argc, argv);

    if ((r = bench_cli_answer("ecbs-monitor", r, usage)) >= 0)
        return r;
    if (mon_view_check(err, sizeof(err)) < 0) {
        fprintf(stderr, "ecbs-monitor: %s\n", err);
        return 1;
    }
    if (bench_names_load(&m.names, m.o.dbc_path, err, sizeof(err)) < 0) {
        fprintf(stderr, "ecbs-monitor: %s (value names come from the DBC; --dbc FILE)\n", err);
        return EXIT_USAGE;
    }
    uint32_t bitrate = m.o.bitrate ? m.o.bitrate : m.names.bitrate;
    if (bitrate == 0) {
        fprintf(stderr, "ecbs-monitor: %s has no Baudrate attribute: give --bitrate\n", m.o.dbc_path);
        return EXIT_USAGE;
    }
    if (mon_stats_init(&m.st, bitrate) < 0) {
        fprintf(stderr, "ecbs-monitor: the generated message table does not fit the monitor\n");
        return 1;
    }
    if (m.o.ifname) {
        r = can_sock_open(&m.sock, m.o.ifname);
        if (r < 0) {
            fprintf(stderr, "ecbs-monitor: %s: %s\n", m.o.ifname, strerror(-r));
            return 1;
        }
        (void)can_sock_set_rcvbuf(&m.sock, RCVBUF_bytes);
        if (m.o.record_path && (m.record = fopen(m.o.record_path, "w")) == NULL) {
            fprintf(stderr, "ecbs-monitor: %s: %s\n", m.o.record_path, strerror(errno));
            return 1;
        }
    } else {
        r = bench_log_read(&m.log, m.o.log_path, err, sizeof(err));
        if (r < 0) {
            fprintf(stderr, "ecbs-monitor: %s\n", err);
            return 1;
        }
        for (size_t i = 0; i < m.log.n; i++)
            if (m.log.rec[i].has_time) {
                m.log_t0_us = m.log_clock_us = (uint64_t)m.log.rec[i].t_us;
                break;
            }
        m.paused = m.o.start_paused;
    }
    bench_cli_catch_stop();
    if (!m.o.batch && mon_ui_start() < 0) {
        fprintf(stderr, "ecbs-monitor: needs a terminal (or --batch)\n");
        return EXIT_USAGE;
    }
    r = run(&m);
    if (r == 0 && m.o.summary_path && write_summary(&m, m.o.summary_path) < 0)
        r = 1;
    if (m.record && fclose(m.record) != 0) {
        fprintf(stderr, "ecbs-monitor: %s: %s\n", m.o.record_path, strerror(errno));
        r = 1;
    }
    bench_names_free(&m.names);
    bench_log_free(&m.log);
    return r;
}
