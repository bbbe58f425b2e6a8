/*
 * ecbs-bustest - exercise the project's CAN layer on a real or virtual bus.
 *
 *   ecbs-bustest send -i IF -n COUNT [--id ID] [--gap-us US]
 *   ecbs-bustest recv -i IF -n COUNT [--id ID] [--timeout-ms MS]
 *   ecbs-bustest echo -i IF [-n COUNT] [--id ID] [--timeout-ms MS]
 *   ecbs-bustest ping -i IF -n COUNT [--id ID] [--gap-us US] [--timeout-ms MS]
 *
 * Each test frame carries a 32-bit sequence number (little-endian, bytes 0..3)
 * and a check byte (byte 4); DLC 5. recv sets a kernel filter on ID and exits
 * 0 only when every sequence number 0..COUNT-1 arrived exactly once and in
 * order. echo answers each frame on ID+1 with the same payload; ping sends
 * on ID, waits for the answer on ID+1 and prints round-trip percentiles.
 *
 * Exit status: 0 ok; 1 check failed (lost, duplicated, reordered, corrupt,
 * timeout); 2 usage error; 3 the interface went down or bus-off (or could not
 * be opened).
 */
#include <errno.h>
#include <getopt.h>
#include <inttypes.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <sys/epoll.h>

#include "can_socket.h"
#include "evloop.h"
#include "log.h"
#include "tools/bench/bench_cli.h"

#define PROG       "ecbs-bustest"
#define EXIT_CHECK 1
#define EXIT_USAGE BENCH_EXIT_USAGE
#define EXIT_BUS   3

#define FRAME_DLC       5
#define TX_BURST_MAX    64        /* frames per timer tick at most (catch-up after a late tick) */
#define RETRY_PERIOD_us 1000      /* retry clock for --gap-us 0 after ENOBUFS */
#define RCVBUF_bytes    (1 << 23) /* 8 MiB: rides out a receiver stalled for a second or more */

enum mode { MODE_SEND, MODE_RECV, MODE_ECHO, MODE_PING };

struct opts {
    enum mode mode;
    const char *ifname;
    uint32_t count;
    uint32_t id;
    uint32_t gap_us;
    int timeout_ms;
};

struct run {
    struct opts o;
    can_sock_t sock;
    evloop_t loop;
    int exit_code;
    int done;
    /* send / ping */
    uint32_t next_seq;
    int out_enabled; /* EPOLLOUT watched (send with --gap-us 0) */
    /* recv */
    uint32_t expected, received, lost, dup_or_reordered, corrupt, foreign;
    /* echo */
    struct can_frame echo_pending;
    int echo_has_pending;
    int echo_retrying; /* the retry timer is armed */
    uint32_t echoed;
    /* ping */
    uint64_t ping_sent_ns;
    int ping_waiting;
    uint32_t *rtt_us; /* allocated at start-up, COUNT entries */
    uint32_t rtt_n;
};

static uint8_t check_byte(const uint8_t *d)
{
    /* a byte that changes with every bit of the sequence number */
    return (uint8_t)(d[0] ^ d[1] ^ d[2] ^ d[3] ^ 0x5Au);
}

static void make_frame(struct can_frame *f, uint32_t id, uint32_t seq)
{
    memset(f, 0, sizeof(*f));
    f->can_id = id;
    f->can_dlc = FRAME_DLC;
    f->data[0] = (uint8_t)seq;
    f->data[1] = (uint8_t)(seq >> 8);
    f->data[2] = (uint8_t)(seq >> 16);
    f->data[3] = (uint8_t)(seq >> 24);
    f->data[4] = check_byte(f->data);
}

/* Return 0 and the sequence number, or -1 for a frame that is not ours. */
static int parse_frame(const struct can_frame *f, uint32_t *seq)
{
    if (f->can_dlc != FRAME_DLC || f->data[4] != check_byte(f->data))
        return -1;
    *seq = (uint32_t)f->data[0] | (uint32_t)f->data[1] << 8 | (uint32_t)f->data[2] << 16 |
           (uint32_t)f->data[3] << 24;
    return 0;
}

static uint64_t mono_ns(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (uint64_t)ts.tv_sec * 1000000000u + (uint64_t)ts.tv_nsec;
}

static void finish(struct run *r, int code)
{
    r->exit_code = code;
    r->done = 1;
    evloop_stop(&r->loop);
}

static void bus_down(struct run *r, int err)
{
    log_error("%s: interface error (%s), bus state %s", r->o.ifname, strerror(-err),
              can_bus_state_name(r->sock.state));
    finish(r, EXIT_BUS);
}

/* ---- send ------------------------------------------------------------ */

/* Send up to @budget frames; stop at the first one the kernel does not take
 * (it stays next_seq and goes out on the next tick or EPOLLOUT). */
static void send_some(struct run *r, uint64_t budget)
{
    struct can_frame f;

    while (budget-- > 0 && r->next_seq < r->o.count) {
        int e;

        make_frame(&f, r->o.id, r->next_seq);
        e = can_sock_send(&r->sock, &f);
        if (e == 0) {
            r->next_seq++;
            continue;
        }
        if (e == -EAGAIN) {
            /* socket buffer full: EPOLLOUT tells us when there is room */
            if (!r->out_enabled && evloop_mod_fd(&r->loop, r->sock.fd, EPOLLIN | EPOLLOUT) == 0)
                r->out_enabled = 1;
            return;
        }
        if (e == -ENOBUFS) {
            /* device queue full: no poll event for that, wait for the timer */
            if (r->out_enabled && evloop_mod_fd(&r->loop, r->sock.fd, EPOLLIN) == 0)
                r->out_enabled = 0;
            return;
        }
        if (e == -ENETDOWN) {
            bus_down(r, e);
            return;
        }
        log_error("%s: send failed: %s", r->o.ifname, strerror(-e));
        finish(r, EXIT_BUS);
        return;
    }
    if (r->next_seq >= r->o.count)
        finish(r, 0);
}

static void send_on_timer(void *ctx, uint64_t expirations)
{
    struct run *r = ctx;

    if (r->o.gap_us == 0) {
        /* retry clock: after ENOBUFS, try again and watch EPOLLOUT again */
        if (!r->out_enabled && evloop_mod_fd(&r->loop, r->sock.fd, EPOLLIN | EPOLLOUT) == 0)
            r->out_enabled = 1;
        send_some(r, UINT64_MAX);
        return;
    }
    /* one frame per period; a late tick catches up, a bounded burst at most */
    send_some(r, expirations < TX_BURST_MAX ? expirations : TX_BURST_MAX);
}

/* ---- receive side shared by all modes ---------------------------------- */

static void on_data(struct run *r, const can_rx_t *rx);

static void on_sock(void *ctx, int fd, uint32_t events)
{
    struct run *r = ctx;

    (void)fd;
    if (events & (EPOLLIN | EPOLLERR)) {
        can_rx_t rx;
        int e;

        do {
            e = can_sock_recv(&r->sock, &rx);
            if (e == 1)
                on_data(r, &rx);
        } while (e >= 0 && !r->done);
        if (r->done)
            return;
        if (e != -EAGAIN) {
            bus_down(r, e);
            return;
        }
        if (r->sock.state == CANBUS_OFF) {
            log_error("%s: bus-off", r->o.ifname);
            finish(r, EXIT_BUS);
            return;
        }
    }
    if (!r->done && (events & EPOLLOUT) && r->o.mode == MODE_SEND)
        send_some(r, r->o.gap_us == 0 ? UINT64_MAX : 0);
}

static void echo_on_timer(void *ctx, uint64_t expirations);

/* The retry timer runs only while an answer waits, so an idle echo sleeps
 * and a busy one wakes once per request: the minimal node of the bench. */
static void echo_retry(struct run *r, int on)
{
    if (on != r->echo_retrying && evloop_set_timer(&r->loop, on ? RETRY_PERIOD_us : 0, echo_on_timer, r) == 0)
        r->echo_retrying = on;
}

static void echo_flush(struct run *r)
{
    int e;

    if (!r->echo_has_pending)
        return;
    e = can_sock_send(&r->sock, &r->echo_pending);
    if (e == 0) {
        r->echo_has_pending = 0;
        r->echoed++;
        if (r->o.count > 0 && r->echoed >= r->o.count)
            finish(r, 0);
    } else if (e == -ENETDOWN) {
        bus_down(r, e);
    }
    /* EAGAIN / ENOBUFS: the retry timer tries again */
    echo_retry(r, r->echo_has_pending);
}

static void echo_on_timer(void *ctx, uint64_t expirations)
{
    (void)expirations;
    echo_flush(ctx);
}

static void ping_send(struct run *r)
{
    struct can_frame f;
    int e;

    make_frame(&f, r->o.id, r->next_seq);
    r->ping_sent_ns = mono_ns();
    e = can_sock_send(&r->sock, &f);
    if (e == 0) {
        r->ping_waiting = 1;
    } else if (e == -ENETDOWN) {
        bus_down(r, e);
    }
    /* EAGAIN / ENOBUFS: ping_waiting stays 0, the main loop retries */
}

static void on_data(struct run *r, const can_rx_t *rx)
{
    uint32_t seq;

    if (parse_frame(&rx->frame, &seq) < 0) {
        r->corrupt++;
        log_debug("frame id 0x%03" PRIX32 " dlc %u is not a test frame", (uint32_t)rx->frame.can_id,
                  (unsigned)rx->frame.can_dlc);
        return;
    }
    switch (r->o.mode) {
    case MODE_RECV:
        r->received++;
        if (seq == r->expected) {
            r->expected++;
        } else if (seq > r->expected) {
            r->lost += seq - r->expected;
            log_debug("gap: expected %" PRIu32 ", got %" PRIu32, r->expected, seq);
            r->expected = seq + 1;
        } else {
            r->dup_or_reordered++;
            log_debug("late or duplicate: %" PRIu32 " after %" PRIu32, seq, r->expected - 1);
        }
        if (r->expected >= r->o.count)
            finish(r, 0);
        break;
    case MODE_ECHO:
        if (r->echo_has_pending) {
            r->foreign++; /* the previous answer is still queued: this one is dropped */
            return;
        }
        r->echo_pending = rx->frame;
        r->echo_pending.can_id = (r->o.id + 1) & CAN_SFF_MASK;
        r->echo_has_pending = 1;
        echo_flush(r);
        break;
    case MODE_PING:
        if (!r->ping_waiting || seq != r->next_seq) {
            r->foreign++;
            return;
        }
        r->rtt_us[r->rtt_n++] = (uint32_t)((mono_ns() - r->ping_sent_ns) / 1000u);
        r->ping_waiting = 0;
        r->next_seq++;
        if (r->next_seq >= r->o.count)
            finish(r, 0);
        break;
    case MODE_SEND:
        break;
    }
}

/* ---- main ---------------------------------------------------------------- */

static void usage(FILE *to)
{
    fprintf(to, "usage: ecbs-bustest send|recv|echo|ping -i IF -n COUNT [options]\n"
                "  send   send COUNT frames with sequence numbers 0..COUNT-1 on ID\n"
                "  recv   receive them (kernel filter on ID); exit 0 only if all arrive once, in order\n"
                "  echo   answer every frame on ID with the same payload on ID+1 (-n 0: until a signal)\n"
                "  ping   COUNT round trips against an echo; prints p50/p99 in microseconds\n"
                "options:\n"
                "  -i, --interface IF    CAN interface (default vcan0)\n"
                "  -n, --count N         frames or round trips (default 1000)\n"
                "      --id ID           11-bit identifier, decimal or 0x hex (default 0x123)\n"
                "      --gap-us US       send: period between frames, 0 = as fast as the socket takes them\n"
                "                        (default 100); ping: pause between round trips (default 0)\n"
                "      --timeout-ms MS   recv/echo/ping: give up after MS without a frame (default 5000)\n"
                "  -v, --verbose         more messages (repeatable)\n"
                "  -q, --quiet           fewer messages (repeatable)\n"
                "  -h, --help            this text\n"
                "  -V, --version         print the version\n"
                "exit status: 0 ok, 1 check failed, 2 usage error, 3 interface down / bus-off\n");
}

static int parse_u32(const char *what, const char *s, uint32_t max, uint32_t *out)
{
    char *end;
    unsigned long long v;

    errno = 0;
    if (s == NULL || *s == '\0' || *s == '-')
        goto bad;
    v = strtoull(s, &end, 0);
    if (errno != 0 || *end != '\0' || v > max)
        goto bad;
    *out = (uint32_t)v;
    return 0;
bad:
    fprintf(stderr, "ecbs-bustest: %s: bad value '%s' (expected an integer 0..%" PRIu32 ")\n", what,
            s ? s : "", max);
    return -1;
}

/* The options into @o. Return: a BENCH_ARGS_ value; BENCH_ARGS_BAD once the error is said on stderr. */
static int parse_args(int argc, char **argv, struct opts *o, int *verbose, int *quiet)
{
    enum { OPT_ID = 256, OPT_GAP, OPT_TIMEOUT };
    static const struct option longopts[] = {
        { "interface", required_argument, NULL, 'i' },
        { "count", required_argument, NULL, 'n' },
        { "id", required_argument, NULL, OPT_ID },
        { "gap-us", required_argument, NULL, OPT_GAP },
        { "timeout-ms", required_argument, NULL, OPT_TIMEOUT },
        { "verbose", no_argument, NULL, 'v' },
        { "quiet", no_argument, NULL, 'q' },
        { "help", no_argument, NULL, 'h' },
        { "version", no_argument, NULL, 'V' },
        { NULL, 0, NULL, 0 },
    };
    int gap_given = 0, c;
    uint32_t v;

    memset(o, 0, sizeof(*o));
    o->ifname = "vcan0";
    o->count = 1000;
    o->id = 0x123;
    o->gap_us = 100;
    o->timeout_ms = 5000;
    opterr = 0;
    while ((c = getopt_long(argc, argv, ":i:n:vqhV", longopts, NULL)) != -1) {
        switch (c) {
        case 'i':
            o->ifname = optarg;
            break;
        case 'n':
            if (parse_u32("-n", optarg, UINT32_MAX, &o->count) < 0)
                return BENCH_ARGS_BAD;
            break;
        case OPT_ID:
            if (parse_u32("--id", optarg, CAN_SFF_MASK - 1, &o->id) < 0)
                return BENCH_ARGS_BAD;
            break;
        case OPT_GAP:
            if (parse_u32("--gap-us", optarg, 10000000u, &o->gap_us) < 0)
                return BENCH_ARGS_BAD;
            gap_given = 1;
            break;
        case OPT_TIMEOUT:
            if (parse_u32("--timeout-ms", optarg, 3600000u, &v) < 0)
                return BENCH_ARGS_BAD;
            o->timeout_ms = (int)v;
            break;
        case 'v':
            (*verbose)++;
            break;
        case 'q':
            (*quiet)++;
            break;
        default: /* -h, -V, a value missing (':') or an unknown option */
            return bench_cli_option(PROG, c, argv);
        }
    }
    if (optind != argc - 1) {
        fprintf(stderr, "ecbs-bustest: expected exactly one mode (send, recv, echo, ping) (try --help)\n");
        return BENCH_ARGS_BAD;
    }
    if (strcmp(argv[optind], "send") == 0)
        o->mode = MODE_SEND;
    else if (strcmp(argv[optind], "recv") == 0)
        o->mode = MODE_RECV;
    else if (strcmp(argv[optind], "echo") == 0)
        o->mode = MODE_ECHO;
    else if (strcmp(argv[optind], "ping") == 0)
        o->mode = MODE_PING;
    else {
        fprintf(stderr, "ecbs-bustest: unknown mode '%s' (send, recv, echo, ping)\n", argv[optind]);
        return BENCH_ARGS_BAD;
    }
    if (o->mode == MODE_PING && !gap_given)
        o->gap_us = 0;
    if ((o->mode == MODE_SEND || o->mode == MODE_RECV || o->mode == MODE_PING) && o->count == 0) {
        fprintf(stderr, "ecbs-bustest: -n must be at least 1 for %s\n", argv[optind]);
        return BENCH_ARGS_BAD;
    }
    return BENCH_ARGS_RUN;
}

static int cmp_u32(const void *a, const void *b)
{
    uint32_t x = *(const uint32_t *)a, y = *(const uint32_t *)b;
    return (x > y) - (x < y);
}

/* Nearest-rank percentile of a sorted array: the smallest value with at
 * least p % of the samples at or below it. */
static uint32_t percentile(const uint32_t *sorted, uint32_t n, unsigned p)
{
    uint64_t rank = ((uint64_t)p * n + 99u) / 100u;
    if (rank == 0)
        rank = 1;
    return sorted[rank - 1];
}

static void print_summary(struct run *r)
{
    const can_counters_t *c = &r->sock.cnt;
    const char *st = can_bus_state_name(r->sock.state);

    switch (r->o.mode) {
    case MODE_SEND:
        printf("send: sent=%" PRIu32 "/%" PRIu32 " tx_again=%" PRIu64 " tx_nobufs=%" PRIu64
               " timer_missed=%" PRIu64 " err_frames=%" PRIu64 " state=%s\n",
               r->next_seq, r->o.count, c->tx_again, c->tx_nobufs, r->loop.timer_missed, c->err_frames, st);
        break;
    case MODE_RECV:
        printf("recv: received=%" PRIu32 " in_order=%" PRIu32 "/%" PRIu32 " lost=%" PRIu32
               " dup_or_reordered=%" PRIu32 " corrupt=%" PRIu32 " kernel_drops=%" PRIu64 " rx_short=%" PRIu64
               " rx_bad_dlc=%" PRIu64 " err_frames=%" PRIu64 " state=%s\n",
               r->received, r->expected, r->o.count, r->lost, r->dup_or_reordered, r->corrupt, c->rx_overflow,
               c->rx_short, c->rx_bad_dlc, c->err_frames, st);
        break;
    case MODE_ECHO:
        printf("echo: echoed=%" PRIu32 " dropped=%" PRIu32 " corrupt=%" PRIu32 " tx_again=%" PRIu64
               " tx_nobufs=%" PRIu64 " state=%s\n",
               r->echoed, r->foreign, r->corrupt, c->tx_again, c->tx_nobufs, st);
        break;
    case MODE_PING:
        if (r->rtt_n > 0) {
            qsort(r->rtt_us, r->rtt_n, sizeof(r->rtt_us[0]), cmp_u32);
            printf("ping: round_trips=%" PRIu32 "/%" PRIu32 " min_us=%" PRIu32 " p50_us=%" PRIu32
                   " p99_us=%" PRIu32 " max_us=%" PRIu32 " state=%s\n",
                   r->rtt_n, r->o.count, r->rtt_us[0], percentile(r->rtt_us, r->rtt_n, 50),
                   percentile(r->rtt_us, r->rtt_n, 99), r->rtt_us[r->rtt_n - 1], st);
        } else {
            printf("ping: round_trips=0/%" PRIu32 " state=%s\n", r->o.count, st);
        }
        break;
    }
    fflush(stdout);
}

/* Wait for events; a quiet period of timeout_ms ends recv/echo/ping with a
 * failure. send has no idle timeout: its own timer keeps it going. */
static void run_loop(struct run *r)
{
    uint64_t last_activity = mono_ns();
    uint64_t last_rx = r->sock.cnt.rx_ok;
    int use_idle = r->o.mode != MODE_SEND;

    while (!r->done && !r->loop.stop) {
        int n;

        if (r->o.mode == MODE_PING && !r->ping_waiting && !r->done) {
            if (r->o.gap_us > 0) {
                struct timespec ts = { r->o.gap_us / 1000000u, (long)(r->o.gap_us % 1000000u) * 1000L };
                nanosleep(&ts, NULL);
            }
            ping_send(r);
            if (r->done)
                break;
        }
        n = evloop_run_once(&r->loop, use_idle ? 100 : -1);
        if (n < 0) {
            log_error("event loop: %s", strerror(-n));
            r->exit_code = EXIT_BUS;
            return;
        }
        if (r->sock.cnt.rx_ok != last_rx) {
            last_rx = r->sock.cnt.rx_ok;
            last_activity = mono_ns();
        } else if (use_idle && mono_ns() - last_activity > (uint64_t)r->o.timeout_ms * 1000000u) {
            if (r->o.mode == MODE_ECHO && r->o.count == 0)
                continue; /* an endless echo waits for its signal */
            log_error("timeout: nothing received for %d ms", r->o.timeout_ms);
            r->exit_code = EXIT_CHECK;
            return;
        }
    }
    if (r->loop.stop && !r->done) {
        log_info("stopped by signal %d", r->loop.stop_signo);
        r->exit_code = (r->o.mode == MODE_ECHO && r->o.count == 0) ? 0 : EXIT_CHECK;
    }
}

int main(int argc, char **argv)
{
    static struct run r; /* zeroed; big enough to keep off the stack */
    struct can_filter filt;
    int verbose = 0, quiet = 0, e;

    e = parse_args(argc, argv, &r.o, &verbose, &quiet);
    if (e == BENCH_ARGS_BAD)
        return EXIT_USAGE; /* the message said what was wrong, and where to look */
    if ((e = bench_cli_answer(PROG, e, usage)) >= 0)
        return e;
    log_setup("ecbs-bustest", log_level_from_flags(verbose, quiet));

    e = can_sock_open(&r.sock, r.o.ifname);
    if (e < 0) {
        if (e == -ENODEV)
            log_error("interface '%s' does not exist", r.o.ifname);
        else
            log_error("cannot open CAN socket on '%s': %s", r.o.ifname, strerror(-e));
        return EXIT_BUS;
    }
    /* exact 11-bit match: EFF and RTR frames with the same low bits stay out */
    filt.can_mask = CAN_SFF_MASK | CAN_EFF_FLAG | CAN_RTR_FLAG;
    filt.can_id = (r.o.mode == MODE_PING) ? ((r.o.id + 1) & CAN_SFF_MASK) : r.o.id;
    if (r.o.mode == MODE_SEND)
        e = can_sock_set_filters(&r.sock, NULL, 0); /* error frames only */
    else
        e = can_sock_set_filters(&r.sock, &filt, 1);
    if (e == 0 && r.o.mode != MODE_SEND && can_sock_set_rcvbuf(&r.sock, RCVBUF_bytes) < 0)
        log_warn("could not enlarge the receive buffer");
    if (e == 0)
        e = evloop_init(&r.loop);
    if (e == 0)
        e = evloop_add_fd(&r.loop, r.sock.fd, EPOLLIN, on_sock, &r);
    if (e == 0 && r.o.mode == MODE_SEND)
        e = evloop_set_timer(&r.loop, r.o.gap_us ? r.o.gap_us : RETRY_PERIOD_us, send_on_timer, &r);
    if (e == 0 && r.o.mode == MODE_PING) {
        r.rtt_us = calloc(r.o.count, sizeof(r.rtt_us[0]));
        if (r.rtt_us == NULL)
            e = -ENOMEM;
    }
    if (e < 0) {
        log_error("set-up on '%s' failed: %s", r.o.ifname, strerror(-e));
        can_sock_close(&r.sock);
        return EXIT_BUS;
    }

    if (r.o.mode == MODE_SEND) {
        log_info("sending %" PRIu32 " frames on %s id 0x%03" PRIX32 " every %" PRIu32 " us", r.o.count,
                 r.o.ifname, r.o.id, r.o.gap_us);
        if (r.o.gap_us == 0)
            send_some(&r, UINT64_MAX);
    } else {
        log_info("listening on %s id 0x%03" PRIX32, r.o.ifname, filt.can_id);
    }
    run_loop(&r);
    print_summary(&r);

    if (r.exit_code == 0 && r.o.mode == MODE_RECV &&
        (r.lost || r.dup_or_reordered || r.corrupt || r.received != r.o.count)) {
        log_error("check failed: %" PRIu32 " lost, %" PRIu32 " duplicated or out of order, %" PRIu32
                  " corrupt, %" PRIu32 " received of %" PRIu32,
                  r.lost, r.dup_or_reordered, r.corrupt, r.received, r.o.count);
        r.exit_code = EXIT_CHECK;
    }
    evloop_close(&r.loop);
    can_sock_close(&r.sock);
    free(r.rtt_us);
    return r.exit_code;
}
