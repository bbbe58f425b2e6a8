/*
 * test_startup_grace.c - the start-up grace every node shares
 * (common/startup_grace.h): an input never received yet is excused within
 * the grace and a fault after it; an input seen once is never excused again;
 * the grace runs from the first step, not from time zero.
 *
 * Scripted steps every 10 ms, no bus. The grace is 1000 ms here (the default, 2000 ms, in the row test).
 */
#include <errno.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "params.h"
#include "startup_grace.h"

#define MS       1000u /* µs */
#define CYCLE    (10u * MS)
#define GRACE_ms 1000.0

/* The first step at which input 0, never received, is no longer excused (0: excused to @end_us). */
static uint64_t first_unexcused(startup_grace_t *g, uint64_t from_us, uint64_t end_us)
{
    for (uint64_t t = from_us; t <= end_us; t += CYCLE) {
        startup_grace_step(g, t, GRACE_ms);
        if (!startup_grace_excused(g, 0, RX_TIMEOUT))
            return t;
    }
    return 0;
}

/* Never received: excused for the whole grace, a fault from the step at 1000 ms on. */
static void test_never_seen_within_and_after(void **state)
{
    startup_grace_t g;
    (void)state;

    startup_grace_init(&g);
    assert_int_equal(first_unexcused(&g, 0, 5000 * MS), 1000 * MS);
    /* and it stays a fault: the grace does not come back */
    startup_grace_step(&g, 1010 * MS, GRACE_ms);
    assert_false(startup_grace_excused(&g, 0, RX_TIMEOUT));
    assert_false(startup_grace_excused(&g, 0, RX_ERROR));
    assert_false(startup_grace_seen(&g, 0));
}

/* The grace runs from the first step: a node whose first step is at 7.5 s has it until 8.5 s. */
static void test_grace_from_first_step(void **state)
{
    startup_grace_t g;
    (void)state;

    startup_grace_init(&g);
    assert_true(startup_grace_step(&g, 7500 * MS, GRACE_ms));
    assert_int_equal(g.start_us, 7500 * MS);
    assert_int_equal(first_unexcused(&g, 7510 * MS, 20000 * MS), 8500 * MS);
    assert_false(g.in_grace);
}

/* Seen then lost within the grace: the normal rules, a fault at once; other inputs keep their grace. */
static void test_seen_then_lost(void **state)
{
    startup_grace_t g;
    (void)state;

    startup_grace_init(&g);
    startup_grace_step(&g, 0, GRACE_ms);
    assert_true(startup_grace_excused(&g, 1, RX_TIMEOUT));
    startup_grace_step(&g, 10 * MS, GRACE_ms);
    assert_false(startup_grace_excused(&g, 1, RX_OK)); /* received: nothing to excuse */
    assert_true(startup_grace_seen(&g, 1));
    startup_grace_step(&g, 50 * MS, GRACE_ms);
    assert_true(g.in_grace);
    assert_false(startup_grace_excused(&g, 1, RX_TIMEOUT));
    assert_false(startup_grace_excused(&g, 1, RX_ERROR));
    /* input 2, never received, is still excused in the same step; input 31 (the last) too */
    assert_true(startup_grace_excused(&g, 2, RX_TIMEOUT));
    assert_true(startup_grace_excused(&g, STARTUP_GRACE_INPUTS - 1, RX_ERROR));
    assert_false(startup_grace_seen(&g, 2));
}

/* A frame that fails its checks (RX_ERROR) is not a reception: within the grace it is excused like silence.
 */
static void test_error_before_first_frame(void **state)
{
    startup_grace_t g;
    (void)state;

    startup_grace_init(&g);
    startup_grace_step(&g, 0, GRACE_ms);
    assert_true(startup_grace_excused(&g, 0, RX_ERROR));
    assert_false(startup_grace_seen(&g, 0));
}

/* A zero grace excuses nothing; a grace read each step follows a reload; a clock behind the start is in it.
 */
static void test_zero_reload_and_clock(void **state)
{
    startup_grace_t g;
    (void)state;

    startup_grace_init(&g);
    assert_false(startup_grace_step(&g, 0, 0.0));
    assert_false(startup_grace_excused(&g, 0, RX_TIMEOUT));

    startup_grace_init(&g);
    assert_true(startup_grace_step(&g, 100 * MS, GRACE_ms));
    assert_false(startup_grace_step(&g, 600 * MS, 500.0)); /* reloaded to 500 ms: over at 600 ms */
    assert_true(startup_grace_step(&g, 600 * MS, 2000.0));
    assert_true(startup_grace_step(&g, 50 * MS, GRACE_ms)); /* behind the first step: counts as it */
}

/* The config row: the same key, default and range in every node's section. */
typedef struct {
    double startup_grace_ms;
} cfg_t;

static void test_param_row(void **state)
{
    static const param_def_t defs[] = { STARTUP_GRACE_ROW("gen", cfg_t) };
    cfg_t c = { 0 };
    char err[256];
    (void)state;

    params_defaults(defs, 1, &c);
    assert_true(c.startup_grace_ms == STARTUP_GRACE_DEFAULT_ms);
    assert_true(c.startup_grace_ms == 2000.0);
    assert_string_equal(defs[0].name, "startup_grace_ms");
    assert_int_equal(params_set(defs, 1, &c, "startup_grace_ms=2500", err, sizeof err), 0);
    assert_true(c.startup_grace_ms == 2500.0);
    assert_int_equal(params_set(defs, 1, &c, "startup_grace_ms=-1", err, sizeof err), -EINVAL);
    assert_int_equal(params_set(defs, 1, &c, "startup_grace_ms=60001", err, sizeof err), -EINVAL);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_never_seen_within_and_after),
        cmocka_unit_test(test_grace_from_first_step),
        cmocka_unit_test(test_seen_then_lost),
        cmocka_unit_test(test_error_before_first_frame),
        cmocka_unit_test(test_zero_reload_and_clock),
        cmocka_unit_test(test_param_row),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
