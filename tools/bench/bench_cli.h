/*
 * bench_cli.h - what the bench tools' main()s share (ecbs-bustest's too): the
 * end of the getopt switch, the answer to --help, --version and a usage error,
 * the checks of a number option's value, and a stop flag for SIGINT / SIGTERM.
 */
#ifndef ECBS_BENCH_CLI_H
#define ECBS_BENCH_CLI_H

#include <signal.h>
#include <stdio.h>

#define BENCH_EXIT_USAGE 2

/* What a tool's option parser returns. */
enum { BENCH_ARGS_RUN = 0, BENCH_ARGS_HELP = 1, BENCH_ARGS_VERSION = 2, BENCH_ARGS_BAD = -1 };

/*
 * bench_cli_option() - the default case of a tool's getopt_long() switch: @c is
 * none of the tool's own options. 'h' is --help, 'V' --version; anything else is
 * a usage error. getopt has said what was wrong, unless opterr is 0 (an
 * optstring starting with ':'): then this says it on stderr, "PROG: option 'OPT'
 * needs a value" (@c ':') or "PROG: unknown option 'OPT' (try --help)", OPT
 * being the argument getopt stopped at in @argv.
 * Return: BENCH_ARGS_HELP, BENCH_ARGS_VERSION or BENCH_ARGS_BAD.
 */
int bench_cli_option(const char *prog, int c, char *const argv[]);

/*
 * bench_cli_answer() - print the help or the version, or point to --help after
 * a usage error (the parser has said what was wrong).
 * Return: -1 to go on (BENCH_ARGS_RUN), else the exit status.
 */
int bench_cli_answer(const char *prog, int parsed, void (*usage)(FILE *out));

/*
 * bench_cli_number() - @arg of option @opt as a number in [@lo, @hi] (strtod;
 * the whole argument, NaN refused; @hi may be INFINITY). Otherwise print
 * "PROG: OPT ARG: WHAT" on stderr, WHAT saying what is wanted.
 * Return: 0 and the number in *@v, or -1 (the parser's BENCH_ARGS_BAD).
 */
int bench_cli_number(const char *prog, const char *opt, const char *arg, double lo, double hi,
                     const char *what, double *v);

/* bench_cli_count() - the same for a whole number in [@lo, @hi] (strtoul, base 10). */
int bench_cli_count(const char *prog, const char *opt, const char *arg, unsigned long lo, unsigned long hi,
                    const char *what, unsigned long *v);

/* Set once SIGINT or SIGTERM arrived (after bench_cli_catch_stop()). */
extern volatile sig_atomic_t bench_stop_requested;

/* bench_cli_catch_stop() - SIGINT and SIGTERM set bench_stop_requested instead of ending the program. */
void bench_cli_catch_stop(void);

#endif /* ECBS_BENCH_CLI_H */
