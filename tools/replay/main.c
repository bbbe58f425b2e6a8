/*
 * main.c - ecbs-replay: a candump log through one node's logic, compared with
 * what the node sent; or the log played onto a CAN interface (--to).
 */
#include <errno.h>
#include <getopt.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "log.h"
#include "tools/bench/bench_cli.h"
#include "replay.h"
#include "replay_play.h"
#include "replay_report.h"

#define PROG          "ecbs-replay"
#define EXIT_DIVERGED 1
#define EXIT_USAGE    BENCH_EXIT_USAGE

enum { OPT_LOCKSTEP = 256, OPT_REALTIME, OPT_TOLERANCE, OPT_E2E, OPT_FROM };

static void usage(FILE *out)
{
    fprintf(out,
            "Usage: ecbs-replay [options] NODE LOG\n"
            "       ecbs-replay --to IFACE [--e2e] [--speed X] [--from NODE[,NODE...]] LOG\n"
            "Feeds a node's inputs from a candump -l log, in their order and timing, into the node's own\n"
            "logic (in process, no bus) and compares what it answers with what the node sent in the log.\n"
            "NODE: ebc, gen or bms.\n"
            "\n"
            "  -c, --config FILE      the node's configuration, as its daemon's --config\n"
            "  -s, --set NAME=VALUE   override one of the node's parameters (repeatable)\n"
            "      --lockstep         step on the log's PLANT_Sync frames (the default when it has them)\n"
            "      --realtime         step when the log shows the node sending (the default otherwise)\n"
            "      --tolerance N      ignore raw differences of up to N resolution steps (default 0)\n"
            "  -n, --list N           divergences listed (default 10)\n"
            "  -j, --json             the report as one JSON object on stdout\n"
            "  -T, --to IFACE         play the log onto IFACE instead (as canplayer does)\n"
            "      --e2e              with --to: recompute the E2E CRC of protected messages\n"
            "      --speed X          with --to: 1 = as recorded (default), 0 = as fast as possible\n"
            "      --from NODES       with --to: only the frames these DBC senders sent (EBC,GEN,BMS,PLANT)\n"
            "  -q, --quiet            the node's own messages: errors only\n"
            "  -h, --help;  -V, --version\n"
            "\n"
            "Exit status: 0 no divergence (or all frames played), 1 divergence found, 2 bad usage,\n"
            "configuration or log, 3 the interface could not be used.\n");
}

typedef struct {
    replay_opts_t r;
    play_opts_t p;
    int json, quiet;
    size_t list;
} cli_t;

static int parse_from(play_opts_t *p, char *arg)
{
    for (char *save = NULL, *t = strtok_r(arg, ",", &save); t; t = strtok_r(NULL, ",", &save)) {
        if (p->n_from == PLAY_MAX_FROM)
            return -1;
        p->from[p->n_from++] = t;
    }
    return p->n_from ? 0 : -1;
}

static int parse(cli_t *c, int argc, char **argv)
{
    static const struct option lo[] = {
        { "config", required_argument, NULL, 'c' },
        { "set", required_argument, NULL, 's' },
        { "lockstep", no_argument, NULL, OPT_LOCKSTEP },
        { "realtime", no_argument, NULL, OPT_REALTIME },
        { "tolerance", required_argument, NULL, OPT_TOLERANCE },
        { "list", required_argument, NULL, 'n' },
        { "json", no_argument, NULL, 'j' },
        { "to", required_argument, NULL, 'T' },
        { "e2e", no_argument, NULL, OPT_E2E },
        { "speed", required_argument, NULL, 'S' },
        { "from", required_argument, NULL, OPT_FROM },
        { "quiet", no_argument, NULL, 'q' },
        { "help", no_argument, NULL, 'h' },
        { "version", no_argument, NULL, 'V' },
        { NULL, 0, NULL, 0 },
    };
    unsigned long v;
    int o;

    memset(c, 0, sizeof(*c));
    c->list = 10;
    c->p.speed = 1.0;
    while ((o = getopt_long(argc, argv, "c:s:n:jT:qhV", lo, NULL)) != -1) {
        switch (o) {
        case 'c':
            c->r.config = optarg;
            break;
        case 's':
            if (c->r.nsets == REPLAY_MAX_SETS || strchr(optarg, '=') == NULL) {
                fprintf(stderr, "ecbs-replay: --set %s: NAME=VALUE expected (at most %d)\n", optarg,
                        REPLAY_MAX_SETS);
                return -1;
            }
            c->r.sets[c->r.nsets++] = optarg;
            break;
        case OPT_LOCKSTEP:
            c->r.timing = REPLAY_LOCKSTEP;
            break;
        case OPT_REALTIME:
            c->r.timing = REPLAY_REALTIME;
            break;
        case OPT_TOLERANCE:
            if (bench_cli_count(PROG, "--tolerance", optarg, 0, 1000000,
                                "a number of resolution steps, 0..1000000", &v) < 0)
                return -1;
            c->r.tolerance_lsb = (unsigned)v;
            break;
        case 'n':
            if (bench_cli_count(PROG, "--list", optarg, 1, 100000, "1..100000", &v) < 0)
                return -1;
            c->list = v;
            break;
        case 'j':
            c->json = 1;
            break;
        case 'T':
            c->p.ifname = optarg;
            break;
        case OPT_E2E:
            c->p.e2e = true;
            break;
        case 'S':
            if (bench_cli_number(PROG, "--speed", optarg, 0.0, 1e6, "a number >= 0", &c->p.speed) < 0)
                return -1;
            break;
        case OPT_FROM:
            if (parse_from(&c->p, optarg) < 0) {
                fprintf(stderr, "ecbs-replay: --from: 1..%d DBC node names separated by commas\n",
                        PLAY_MAX_FROM);
                return -1;
            }
            break;
        case 'q':
            c->quiet = 1;
            break;
        default: /* -h, -V or a usage error */
            return bench_cli_option(PROG, o, argv);
        }
    }
    return 0;
}

static int play_main(cli_t *c, int argc, char **argv)
{
    bench_log_t log;
    play_counts_t cnt;
    char err[512];

    if (optind + 1 != argc) {
        fprintf(stderr, "ecbs-replay: --to needs exactly one LOG\n");
        return EXIT_USAGE;
    }
    if (bench_log_read(&log, argv[optind], err, sizeof(err)) < 0) {
        fprintf(stderr, "ecbs-replay: %s\n", err);
        return EXIT_USAGE;
    }
    int r = play_log(&log, &c->p, &cnt, err, sizeof(err));
    bench_log_free(&log);
    if (r < 0) {
        fprintf(stderr, "ecbs-replay: %s\n", err);
        return 3;
    }
    fprintf(stderr, "ecbs-replay: %llu frames sent to %s, %llu skipped, %llu CRCs recomputed, %llu retries\n",
            (unsigned long long)cnt.sent, c->p.ifname, (unsigned long long)cnt.skipped,
            (unsigned long long)cnt.e2e_fixed, (unsigned long long)cnt.retries);
    return 0;
}

int main(int argc, char **argv)
{
    cli_t c;
    char err[512];
    int r = parse(&c, argc, argv);

    if ((r = bench_cli_answer("ecbs-replay", r, usage)) >= 0)
        return r;
    log_setup("ecbs-replay", c.quiet ? LOG_LEVEL_ERROR : LOG_LEVEL_WARN);
    if (c.p.ifname)
        return play_main(&c, argc, argv);
    if ((c.p.e2e || c.p.n_from) && !c.p.ifname) {
        fprintf(stderr, "ecbs-replay: --e2e and --from go with --to\n");
        return EXIT_USAGE;
    }
    if (optind + 2 != argc) {
        fprintf(stderr, "ecbs-replay: NODE and LOG expected. Try 'ecbs-replay --help'.\n");
        return EXIT_USAGE;
    }
    const replay_node_t *node = replay_node_find(argv[optind]);
    if (node == NULL) {
        fprintf(stderr, "ecbs-replay: unknown node '%s' (ebc, gen or bms)\n", argv[optind]);
        return EXIT_USAGE;
    }
    const char *log_path = argv[optind + 1]; /* replay_run() runs getopt again over the node's argv */
    bench_log_t log;
    if (bench_log_read(&log, log_path, err, sizeof(err)) < 0) {
        fprintf(stderr, "ecbs-replay: %s\n", err);
        return EXIT_USAGE;
    }
    replay_result_t res;
    r = replay_run(node, &log, &c.r, c.list, &res, err, sizeof(err));
    if (r < 0) {
        fprintf(stderr, "ecbs-replay: %s\n", err);
        bench_log_free(&log);
        return EXIT_USAGE;
    }
    if (c.json)
        replay_report_json(&res, log_path, stdout);
    else
        replay_report_text(&res, log_path, stdout);
    r = res.divergent_frames ? EXIT_DIVERGED : 0;
    replay_result_free(&res);
    bench_log_free(&log);
    return r;
}
