/*
 * main.c - ecbs-plot: signals of a candump log (or of a live interface,
 * redrawn every N seconds) drawn with gnuplot on shared time axes, with the
 * mode, state and fault changes marked.
 */
#include <errno.h>
#include <getopt.h>
#include <poll.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <time.h>

#include "can_socket.h"
#include "plot_data.h"
#include "plot_script.h"
#include "tools/bench/bench_cli.h"
#include "tools/bench/bench_log.h"

#define EXIT_USAGE     BENCH_EXIT_USAGE
#define MAX_EVENTS_OPT 16

typedef struct {
    const char *output, *dbc, *title, *script, *ifname, *log;
    const char *events[MAX_EVENTS_OPT];
    size_t n_events;
    int no_events;
    double from_s, to_s, every_s, window_s, duration_s;
    int width, height;
    const char *panels[PLOT_MAX_PANELS];
    int n_panels;
} opts_t;

static void usage(FILE *out)
{
    fprintf(out,
            "Usage: ecbs-plot [options] LOG PANEL...\n"
            "       ecbs-plot -i IFACE [--every S] [--window S] [options] PANEL...\n"
            "Draws signals of a candump log (-l, or -ta output) with gnuplot into a PNG: one panel per\n"
            "PANEL argument, stacked on a shared time axis, y axes labelled Message.Signal [unit], mode,\n"
            "state and fault changes marked as dashed lines. PANEL: Message.Signal[,Message.Signal...].\n"
            "\n"
            "  -o, --output FILE    the PNG (default ecbs-plot.png)\n"
            "  -e, --event SIG      mark the changes of SIG (repeatable; replaces the default list:\n"
            "                       modes, node states, fault codes, charging pack)\n"
            "  -E, --no-events      mark nothing\n"
            "  -t, --title TEXT     the title (default: the log's name or the interface)\n"
            "      --from S, --to S the time range, seconds from the first frame (default: all)\n"
            "      --size WxH       in pixels (default 1100 x 200 per panel + 100)\n"
            "  -s, --script FILE    write the gnuplot script (data included) to FILE (- = stdout)\n"
            "                       instead of running gnuplot\n"
            "  -d, --dbc FILE       the DBC for value names (default %s)\n"
            "  -i, --interface IF   live: read IF and rewrite the PNG every --every S seconds (default 5)\n"
            "                       showing the last --window S seconds (default 60), until a signal\n"
            "                       or --duration S\n"
            "  -h, --help;  -V, --version\n"
            "Exit status: 0 drawn, 1 gnuplot or the interface failed, 2 bad usage, signal or log.\n",
            BENCH_DEFAULT_DBC);
}

/* A seconds option: a number from @lo to 1e9. */
static int num(const char *opt, const char *arg, double lo, double *v)
{
    char what[64];

    snprintf(what, sizeof(what), "a number >= %g expected", lo);
    return bench_cli_number("ecbs-plot", opt, arg, lo, 1e9, what, v);
}

enum { OPT_FROM = 256, OPT_TO, OPT_SIZE, OPT_EVERY, OPT_WINDOW, OPT_DURATION };

static int parse(opts_t *o, int argc, char **argv)
{
    static const struct option lo[] = {
        { "output", required_argument, NULL, 'o' },
        { "event", required_argument, NULL, 'e' },
        { "no-events", no_argument, NULL, 'E' },
        { "title", required_argument, NULL, 't' },
        { "from", required_argument, NULL, OPT_FROM },
        { "to", required_argument, NULL, OPT_TO },
        { "size", required_argument, NULL, OPT_SIZE },
        { "script", required_argument, NULL, 's' },
        { "dbc", required_argument, NULL, 'd' },
        { "interface", required_argument, NULL, 'i' },
        { "every", required_argument, NULL, OPT_EVERY },
        { "window", required_argument, NULL, OPT_WINDOW },
        { "duration", required_argument, NULL, OPT_DURATION },
        { "help", no_argument, NULL, 'h' },
        { "version", no_argument, NULL, 'V' },
        { NULL, 0, NULL, 0 },
    };
    int c;

    memset(o, 0, sizeof(*o));
    o->output = "ecbs-plot.png";
    o->dbc = BENCH_DEFAULT_DBC;
    o->every_s = 5.0;
    o->window_s = 60.0;
    while ((c = getopt_long(argc, argv, "o:e:Et:s:d:i:hV", lo, NULL)) != -1) {
        switch (c) {
        case 'o':
            o->output = optarg;
            break;
        case 'e':
            if (o->n_events == MAX_EVENTS_OPT) {
                fprintf(stderr, "ecbs-plot: at most %d --event\n", MAX_EVENTS_OPT);
                return -1;
            }
            o->events[o->n_events++] = optarg;
            break;
        case 'E':
            o->no_events = 1;
            break;
        case 't':
            o->title = optarg;
            break;
        case 's':
            o->script = optarg;
            break;
        case 'd':
            o->dbc = optarg;
            break;
        case 'i':
            o->ifname = optarg;
            break;
        case OPT_FROM:
            if (num("--from", optarg, 0.0, &o->from_s) < 0)
                return -1;
            break;
        case OPT_TO:
            if (num("--to", optarg, 0.0, &o->to_s) < 0)
                return -1;
            break;
        case OPT_EVERY:
            if (num("--every", optarg, 0.1, &o->every_s) < 0)
                return -1;
            break;
        case OPT_WINDOW:
            if (num("--window", optarg, 0.1, &o->window_s) < 0)
                return -1;
            break;
        case OPT_DURATION:
            if (num("--duration", optarg, 0.1, &o->duration_s) < 0)
                return -1;
            break;
        case OPT_SIZE:
            if (sscanf(optarg, "%dx%d", &o->width, &o->height) != 2 || o->width < 200 || o->height < 100 ||
                o->width > 10000 || o->height > 10000) {
                fprintf(stderr, "ecbs-plot: --size %s: WxH in pixels, 200x100 .. 10000x10000\n", optarg);
                return -1;
            }
            break;
        default: /* -h, -V or a usage error */
            return bench_cli_option("ecbs-plot", c, argv);
        }
    }
    if (!o->ifname) {
        if (optind >= argc) {
            fprintf(stderr, "ecbs-plot: LOG and at least one PANEL expected\n");
            return -1;
        }
        o->log = argv[optind++];
    }
    if (optind >= argc) {
        fprintf(stderr, "ecbs-plot: at least one PANEL (Message.Signal[,...]) expected\n");
        return -1;
    }
    for (; optind < argc; optind++) {
        if (o->n_panels == PLOT_MAX_PANELS) {
            fprintf(stderr, "ecbs-plot: at most %d panels\n", PLOT_MAX_PANELS);
            return -1;
        }
        o->panels[o->n_panels++] = argv[optind];
    }
    if (o->to_s > 0 && o->to_s <= o->from_s) {
        fprintf(stderr, "ecbs-plot: --to must be after --from\n");
        return -1;
    }
    if (o->width == 0) {
        o->width = 1100;
        o->height = 200 * o->n_panels + 100;
    }
    return 0;
}

/* The script to a file, or through gnuplot into a PNG written under a temporary name and renamed. */
static int draw(const plot_data_t *d, const opts_t *o)
{
    plot_style_t st = { o->output, o->title ? o->title : (o->log ? o->log : o->ifname),
                        o->width,  o->height,
                        o->from_s, o->to_s };
    char tmp[4096];

    if (o->script) {
        FILE *f = strcmp(o->script, "-") == 0 ? stdout : fopen(o->script, "w");

        if (f == NULL) {
            fprintf(stderr, "ecbs-plot: %s: %s\n", o->script, strerror(errno));
            return 1;
        }
        plot_script_write(d, &st, f);
        if (f != stdout && fclose(f) != 0) {
            fprintf(stderr, "ecbs-plot: %s: %s\n", o->script, strerror(errno));
            return 1;
        }
        return 0;
    }
    snprintf(tmp, sizeof(tmp), "%s.tmp.png", o->output);
    st.output = tmp;
    FILE *g = popen("gnuplot", "w");
    if (g == NULL) {
        fprintf(stderr, "ecbs-plot: cannot run gnuplot: %s\n", strerror(errno));
        return 1;
    }
    plot_script_write(d, &st, g);
    int status = pclose(g);
    if (status == -1 || !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
        fprintf(stderr, "ecbs-plot: gnuplot failed (is gnuplot-nox installed?)\n");
        remove(tmp);
        return 1;
    }
    if (rename(tmp, o->output) != 0) {
        fprintf(stderr, "ecbs-plot: %s: %s\n", o->output, strerror(errno));
        return 1;
    }
    return 0;
}

static int from_log(plot_data_t *d, const opts_t *o)
{
    bench_log_t log;
    char err[512];

    if (bench_log_read(&log, o->log, err, sizeof(err)) < 0) {
        fprintf(stderr, "ecbs-plot: %s\n", err);
        return EXIT_USAGE;
    }
    int r = 0;
    for (size_t i = 0; i < log.n && r == 0; i++)
        if (!log.rec[i].error && !log.rec[i].skip)
            r = plot_data_frame(d, &log.rec[i].f, log.rec[i].t_us);
    bench_log_free(&log);
    if (r < 0) {
        fprintf(stderr, "ecbs-plot: out of memory\n");
        return 1;
    }
    return draw(d, o);
}

static double mono_s(void)
{
    struct timespec ts;

    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + ts.tv_nsec * 1e-9;
}

static int live(plot_data_t *d, const opts_t *o)
{
    can_sock_t s;
    can_rx_t rx[CAN_SOCK_RECV_MAX];
    int r = can_sock_open(&s, o->ifname);

    if (r < 0) {
        fprintf(stderr, "ecbs-plot: %s: %s\n", o->ifname, strerror(-r));
        return 1;
    }
    (void)can_sock_set_rcvbuf(&s, 1 << 22);
    d->window_s = o->window_s;
    double start = mono_s(), next = start + o->every_s;
    struct pollfd p = { s.fd, POLLIN, 0 };
    int rc = 0;

    while (!bench_stop_requested && rc == 0) {
        double now = mono_s();

        if (o->duration_s > 0 && now - start >= o->duration_s)
            break;
        size_t nd = 0;
        while ((r = can_sock_recv_many(&s, rx, CAN_SOCK_RECV_MAX, &nd)) > 0 || nd > 0) {
            for (size_t i = 0; i < nd; i++)
                if (plot_data_frame(d, &rx[i].frame, (int64_t)(rx[i].rx_realtime_ns / 1000u)) < 0)
                    rc = 1;
            if (r < CAN_SOCK_RECV_MAX)
                break;
            nd = 0;
        }
        if (now >= next) {
            if (d->have_t0) {
                struct timespec ts;

                clock_gettime(CLOCK_REALTIME, &ts);
                plot_data_trim(d,
                               (double)((int64_t)ts.tv_sec * 1000000 + ts.tv_nsec / 1000 - d->t0_us) / 1e6);
            }
            rc = draw(d, o);
            next += o->every_s;
        }
        (void)poll(&p, 1, 100);
    }
    if (rc == 0)
        rc = draw(d, o);
    can_sock_close(&s);
    return rc;
}

int main(int argc, char **argv)
{
    static plot_data_t d;
    opts_t o;
    bench_names_t names;
    char err[512];
    int r = parse(&o, argc, argv);

    if ((r = bench_cli_answer("ecbs-plot", r, usage)) >= 0)
        return r;
    if (bench_names_load(&names, o.dbc, err, sizeof(err)) < 0) {
        fprintf(stderr, "ecbs-plot: %s (value names come from the DBC; --dbc FILE)\n", err);
        return EXIT_USAGE;
    }
    size_t ne = 0;
    const char *const *ev = o.events;
    if (!o.no_events && o.n_events == 0) {
        ev = plot_default_events;
        while (plot_default_events[ne])
            ne++;
    } else if (!o.no_events) {
        ne = o.n_events;
    }
    if (plot_data_init(&d, o.panels, o.n_panels, ev, ne, &names, err, sizeof(err)) < 0) {
        fprintf(stderr, "ecbs-plot: %s\n", err);
        bench_names_free(&names);
        return EXIT_USAGE;
    }
    bench_cli_catch_stop();
    r = o.ifname ? live(&d, &o) : from_log(&d, &o);
    plot_data_free(&d);
    bench_names_free(&names);
    return r;
}
