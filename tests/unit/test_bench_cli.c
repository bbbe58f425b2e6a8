/*
 * test_bench_cli.c - the command-line helpers of the bench tools (tools/bench/bench_cli.c):
 * the number options (what is accepted, what is refused, and that a refusal leaves the
 * value alone) and the end of the getopt switch (what it answers, what it says).
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <float.h>
#include <getopt.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

#include <cmocka.h>

#include "tools/bench/bench_cli.h"

static void test_number(void **state)
{
    double v = 7.0;

    (void)state;
    assert_int_equal(bench_cli_number("t", "--x", "2.5", 0.0, 10.0, "0..10", &v), 0);
    assert_true(v == 2.5);
    assert_int_equal(bench_cli_number("t", "--x", "0", 0.0, 10.0, "0..10", &v), 0);
    assert_true(v == 0.0);
    assert_int_equal(bench_cli_number("t", "--x", "10", 0.0, 10.0, "0..10", &v), 0);
    assert_true(v == 10.0);
    v = 7.0;
    /* out of range, trailing text, empty, not a number, NaN: refused, the value untouched */
    assert_int_equal(bench_cli_number("t", "--x", "-1", 0.0, 10.0, "0..10", &v), BENCH_ARGS_BAD);
    assert_int_equal(bench_cli_number("t", "--x", "10.5", 0.0, 10.0, "0..10", &v), BENCH_ARGS_BAD);
    assert_int_equal(bench_cli_number("t", "--x", "3s", 0.0, 10.0, "0..10", &v), BENCH_ARGS_BAD);
    assert_int_equal(bench_cli_number("t", "--x", "", 0.0, 10.0, "0..10", &v), BENCH_ARGS_BAD);
    assert_int_equal(bench_cli_number("t", "--x", "abc", 0.0, 10.0, "0..10", &v), BENCH_ARGS_BAD);
    assert_int_equal(bench_cli_number("t", "--x", "nan", 0.0, 10.0, "0..10", &v), BENCH_ARGS_BAD);
    assert_true(v == 7.0);
    /* "> 0" as DBL_TRUE_MIN, no upper bound as INFINITY */
    assert_int_equal(bench_cli_number("t", "--x", "0", DBL_TRUE_MIN, INFINITY, "> 0", &v), BENCH_ARGS_BAD);
    assert_int_equal(bench_cli_number("t", "--x", "1e-300", DBL_TRUE_MIN, INFINITY, "> 0", &v), 0);
    assert_int_equal(bench_cli_number("t", "--x", "1e300", DBL_TRUE_MIN, INFINITY, "> 0", &v), 0);
    assert_true(v == 1e300);
}

static void test_count(void **state)
{
    unsigned long v = 7;

    (void)state;
    assert_int_equal(bench_cli_count("t", "--n", "10", 10, 10000, "10..10000", &v), 0);
    assert_int_equal(v, 10);
    assert_int_equal(bench_cli_count("t", "--n", "10000", 10, 10000, "10..10000", &v), 0);
    assert_int_equal(v, 10000);
    v = 7;
    assert_int_equal(bench_cli_count("t", "--n", "9", 10, 10000, "10..10000", &v), BENCH_ARGS_BAD);
    assert_int_equal(bench_cli_count("t", "--n", "10001", 10, 10000, "10..10000", &v), BENCH_ARGS_BAD);
    assert_int_equal(bench_cli_count("t", "--n", "-20", 10, 10000, "10..10000", &v), BENCH_ARGS_BAD);
    assert_int_equal(bench_cli_count("t", "--n", "2.5", 0, 10000, "0..10000", &v), BENCH_ARGS_BAD);
    assert_int_equal(bench_cli_count("t", "--n", "", 0, 10000, "0..10000", &v), BENCH_ARGS_BAD);
    assert_int_equal(bench_cli_count("t", "--n", "99999999999999999999999", 0, 10000, "0..10000", &v),
                     BENCH_ARGS_BAD);
    assert_int_equal(v, 7);
}

/* What bench_cli_option(@c) writes on stderr, into @buf; its answer as the return value. */
static int option_said(int c, char *const argv[], char *buf, size_t size)
{
    FILE *f = tmpfile();
    int saved = dup(STDERR_FILENO), r;
    size_t n;

    assert_non_null(f);
    assert_true(saved >= 0);
    fflush(stderr);
    assert_true(dup2(fileno(f), STDERR_FILENO) >= 0);
    r = bench_cli_option("t", c, argv);
    fflush(stderr);
    assert_true(dup2(saved, STDERR_FILENO) >= 0);
    close(saved);
    rewind(f);
    n = fread(buf, 1, size - 1, f);
    buf[n] = '\0';
    fclose(f);
    return r;
}

static void test_option(void **state)
{
    char *argv[] = { "t", "--nope", NULL };
    char said[128];

    (void)state;
    optind = 2; /* getopt stopped after argv[1] */
    opterr = 1; /* getopt has said what was wrong: nothing more */
    assert_int_equal(option_said('h', argv, said, sizeof(said)), BENCH_ARGS_HELP);
    assert_string_equal(said, "");
    assert_int_equal(option_said('V', argv, said, sizeof(said)), BENCH_ARGS_VERSION);
    assert_int_equal(option_said('?', argv, said, sizeof(said)), BENCH_ARGS_BAD);
    assert_string_equal(said, "");
    opterr = 0; /* a quiet getopt: the message is the helper's */
    assert_int_equal(option_said('?', argv, said, sizeof(said)), BENCH_ARGS_BAD);
    assert_string_equal(said, "t: unknown option '--nope' (try --help)\n");
    argv[1] = "-n";
    assert_int_equal(option_said(':', argv, said, sizeof(said)), BENCH_ARGS_BAD);
    assert_string_equal(said, "t: option '-n' needs a value\n");
    assert_int_equal(option_said('h', argv, said, sizeof(said)), BENCH_ARGS_HELP);
    assert_string_equal(said, "");
    opterr = 1;
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_number),
        cmocka_unit_test(test_count),
        cmocka_unit_test(test_option),
    };

    return cmocka_run_group_tests(tests, NULL, NULL);
}
