/*
 * test_bench_cli.c - the number options of the bench tools (tools/bench/bench_cli.c):
 * what is accepted, what is refused, and that a refusal leaves the value alone.
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <float.h>
#include <math.h>
#include <stdint.h>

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

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_number),
        cmocka_unit_test(test_count),
    };

    return cmocka_run_group_tests(tests, NULL, NULL);
}
