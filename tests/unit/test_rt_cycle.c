/*
 * test_rt_cycle.c - when a real-time node steps (common/rt_cycle.h): the
 * timer grid, the event-stepped cycle with its fallback, the overruns. Pure
 * logic: times are given, nothing sleeps.
 */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>

#include "rt_cycle.h"

#define P 10000u /* a 10 ms cycle, in µs */

/* Timer-stepped: deadlines on the grid (multiples of the period plus half of it); one step per wake-up; late
 * wake-ups counted. */
static void test_timer_grid(void **state)
{
    rt_cycle_t c;
    (void)state;

    rt_cycle_init(&c, P, false, 0, 1234567u);
    assert_int_equal(rt_cycle_deadline_us(&c), 1235000u);         /* the next multiple of 10 ms plus 5 ms */
    assert_int_equal(rt_cycle_timer(&c, 1234990u), RT_STEP_NONE); /* early: nothing */
    assert_int_equal(rt_cycle_timer(&c, 1235050u), RT_STEP_CYCLE);
    assert_int_equal(rt_cycle_deadline_us(&c), 1245000u); /* the grid, not 1245050 */
    assert_int_equal(c.overruns, 0);
    /* Woken 2.5 periods late: one step, two cycles passed over. */
    assert_int_equal(rt_cycle_timer(&c, 1270000u), RT_STEP_CYCLE);
    assert_int_equal(c.overruns, 2);
    assert_int_equal(c.max_late_us, 25000u);
    assert_int_equal(rt_cycle_deadline_us(&c), 1275000u);
    /* An event wake-up of a timer-stepped node is a timer wake-up. */
    assert_int_equal(rt_cycle_event(&c, 1274000u), RT_STEP_NONE);
    /* Started before the first half period: the first grid point is at 5 ms. */
    rt_cycle_t c0;
    rt_cycle_init(&c0, P, false, 0, 1000u);
    assert_int_equal(rt_cycle_deadline_us(&c0), 5000u);
    assert_int_equal(c.steps, 2);
    assert_int_equal(c.wakeups, 4);
}

/* Event-stepped: events on time step the cycle and move the fallback; the timer never steps. */
static void test_event_cycle(void **state)
{
    rt_cycle_t c;
    uint64_t t = 500000u;
    (void)state;

    rt_cycle_init(&c, P, true, 0, t);
    assert_int_equal(rt_cycle_deadline_us(&c), t + P + P / 2);
    for (int k = 1; k <= 100; k++) {
        /* the event source's jitter: up to 2 ms either way around its 10 ms grid */
        uint64_t at = t + (uint64_t)k * P + (uint64_t)((k * 7919) % 4000) - 2000u;
        assert_int_equal(rt_cycle_event(&c, at), RT_STEP_CYCLE);
        assert_int_equal(rt_cycle_deadline_us(&c), at + P + P / 2);
    }
    assert_int_equal(c.event_steps, 100);
    assert_int_equal(c.steps, c.wakeups); /* one step per wake-up */
    assert_int_equal(c.overruns + c.fallback_steps + c.extra_steps, 0);
}

/* A lost event: the timer steps half a period after it was due; the next event re-locks. */
static void test_event_fallback(void **state)
{
    rt_cycle_t c;
    uint64_t t = 0;
    (void)state;

    rt_cycle_init(&c, P, true, 2000u, t);
    assert_int_equal(rt_cycle_event(&c, 10100u), RT_STEP_CYCLE);
    /* the event of 20100 is lost: the fallback at 20100 + 2000 */
    assert_int_equal(rt_cycle_deadline_us(&c), 22100u);
    assert_int_equal(rt_cycle_timer(&c, 22150u), RT_STEP_FALLBACK);
    assert_int_equal(rt_cycle_deadline_us(&c), 32100u); /* the next event expected at 30100 */
    assert_int_equal(rt_cycle_event(&c, 30300u), RT_STEP_CYCLE);
    assert_int_equal(rt_cycle_deadline_us(&c), 30300u + P + 2000u);
    assert_int_equal(c.fallback_steps, 1);
    assert_int_equal(c.overruns, 0);
    /* A second event 1 ms after the cycle's step: answered, the cycle keeps its phase. */
    assert_int_equal(rt_cycle_event(&c, 31300u), RT_STEP_EXTRA);
    assert_int_equal(rt_cycle_deadline_us(&c), 30300u + P + 2000u);
    assert_int_equal(c.extra_steps, 1);
    /* The node itself woke 3.5 periods after the fallback deadline: overruns. */
    assert_int_equal(rt_cycle_timer(&c, 42300u + 35000u), RT_STEP_FALLBACK);
    assert_int_equal(c.overruns, 3);
}

/* Stalls: a stepping wake-up more than RT_STALL_MIN_us after its deadline, counted with the longest. */
static void test_stall(void **state)
{
    rt_cycle_t c;
    (void)state;

    rt_cycle_init(&c, P, false, 0, 0);
    assert_int_equal(rt_cycle_stall(&c, 5000u, 4000u), 0); /* early */
    assert_int_equal(rt_cycle_stall(&c, 5000u, 5000u + RT_STALL_MIN_us), 0);
    assert_int_equal(c.stalls, 0);
    assert_int_equal(rt_cycle_stall(&c, 5000u, 35000u), 30000u);
    assert_int_equal(rt_cycle_stall(&c, 45000u, 55000u), 10000u);
    assert_int_equal(c.stalls, 2);
    assert_int_equal(c.max_stall_us, 30000u);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_timer_grid),
        cmocka_unit_test(test_stall),
        cmocka_unit_test(test_event_cycle),
        cmocka_unit_test(test_event_fallback),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
