/*
 * dbc_cli.c - the command line the DBC's generators share (dbc_cli.h).
 */
#include "tools/dbc_cli/dbc_cli.h"

#include <stdio.h>
#include <string.h>

int dbc_cli_load(const char *prog, const char *path, const dbc_options_t *opt, dbc_t **dbc)
{
    dbc_error_t err;
    char buf[2 * DBC_ERROR_TEXT + 32];

    if (dbc_parse_file_opt(path, opt, dbc, &err) == 0)
        return 0;
    dbc_error_format(&err, buf, sizeof(buf));
    if (prog != NULL)
        fprintf(stderr, "%s: %s\n", prog, buf);
    else
        fprintf(stderr, "%s\n", buf);
    return 2;
}

int dbc_cli_start(int argc, char **argv, const char *prog, const char *out_what, const char *about,
                  const char **out, dbc_t **dbc)
{
    if (argc == 2 && (strcmp(argv[1], "--help") == 0 || strcmp(argv[1], "-h") == 0)) {
        printf("usage: %s -o %s DBC\n%s", prog, out_what, about);
        return 0;
    }
    if (argc != 4 || strcmp(argv[1], "-o") != 0) {
        fprintf(stderr, "usage: %s -o %s DBC (see --help)\n", prog, out_what);
        return 2;
    }
    *out = argv[2];
    return dbc_cli_load(prog, argv[3], NULL, dbc) != 0 ? 2 : -1;
}
