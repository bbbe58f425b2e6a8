/*
 * bench_cli.c - --help, --version, usage errors, number options and the stop signals of the bench tools.
 */
#include "bench_cli.h"

#include <getopt.h>
#include <stdlib.h>

#ifndef ECBS_VERSION
#define ECBS_VERSION "unknown"
#endif

volatile sig_atomic_t bench_stop_requested;

int bench_cli_option(const char *prog, int c, char *const argv[])
{
    if (c == 'h')
        return BENCH_ARGS_HELP;
    if (c == 'V')
        return BENCH_ARGS_VERSION;
    if (opterr == 0) { /* the tool has getopt keep quiet: the message is ours */
        if (c == ':')
            fprintf(stderr, "%s: option '%s' needs a value\n", prog, argv[optind - 1]);
        else
            fprintf(stderr, "%s: unknown option '%s' (try --help)\n", prog, argv[optind - 1]);
    }
    return BENCH_ARGS_BAD;
}

int bench_cli_answer(const char *prog, int parsed, void (*usage)(FILE *out))
{
    switch (parsed) {
    case BENCH_ARGS_RUN:
        return -1;
    case BENCH_ARGS_HELP:
        usage(stdout);
        return 0;
    case BENCH_ARGS_VERSION:
        printf("%s %s\n", prog, ECBS_VERSION);
        return 0;
    default:
        fprintf(stderr, "Try '%s --help'.\n", prog);
        return BENCH_EXIT_USAGE;
    }
}

int bench_cli_number(const char *prog, const char *opt, const char *arg, double lo, double hi,
                     const char *what, double *v)
{
    char *end;
    double x = strtod(arg, &end);

    /* !(x >= lo) also refuses NaN, which every comparison fails */
    if (*end || end == arg || !(x >= lo) || x > hi) {
        fprintf(stderr, "%s: %s %s: %s\n", prog, opt, arg, what);
        return BENCH_ARGS_BAD;
    }
    *v = x;
    return 0;
}

int bench_cli_count(const char *prog, const char *opt, const char *arg, unsigned long lo, unsigned long hi,
                    const char *what, unsigned long *v)
{
    char *end;
    unsigned long x = strtoul(arg, &end, 10);

    /* a leading '-' wraps around to a huge value: refused by @hi */
    if (*end || end == arg || x < lo || x > hi) {
        fprintf(stderr, "%s: %s %s: %s\n", prog, opt, arg, what);
        return BENCH_ARGS_BAD;
    }
    *v = x;
    return 0;
}

static void on_signal(int sig)
{
    (void)sig;
    bench_stop_requested = 1;
}

void bench_cli_catch_stop(void)
{
    signal(SIGINT, on_signal);
    signal(SIGTERM, on_signal);
}
