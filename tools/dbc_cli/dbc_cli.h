/*
 * dbc_cli.h - the command line the DBC's generators share (dbc2c, secoc-gen,
 * shift-ref-gen): the DBC parsed or its error printed, and the plain
 * "PROG -o OUT DBC" form with --help. Linked into those boot programs only,
 * not into libecbs.a: it prints, which library functions never do.
 */
#ifndef ECBS_DBC_CLI_H
#define ECBS_DBC_CLI_H

#include "dbc.h"

/*
 * dbc_cli_load() - parse the DBC at @path with @opt (NULL: the defaults).
 * On an error prints "PROG: file:line:col: message" on stderr ("file:line:col:
 * message" when @prog is NULL). Return: 0 (*dbc set: dbc_free() it), or 2, the
 * exit status of a program whose input is wrong.
 */
int dbc_cli_load(const char *prog, const char *path, const dbc_options_t *opt, dbc_t **dbc);

/*
 * dbc_cli_start() - the start of a generator's main() for "PROG -o OUT DBC".
 * --help or -h prints "usage: PROG -o OUT DBC" (OUT named @out_what) and
 * @about on stdout; another command line prints the usage line on stderr;
 * else the DBC is loaded as by dbc_cli_load(). Return: -1 to go on (*out and
 * *dbc set), or the exit status to return at once: 0 after --help, 2 after a
 * usage or DBC error.
 */
int dbc_cli_start(int argc, char **argv, const char *prog, const char *out_what, const char *about,
                  const char **out, dbc_t **dbc);

#endif /* ECBS_DBC_CLI_H */
