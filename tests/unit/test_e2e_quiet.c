/*
 * test_e2e_quiet.c - e2e_poll()'s shortcut (common/e2e.c): a receiver keeps
 * the time up to which a poll changes nothing (quiet_until_us) and answers
 * such a poll with one compare.
 *
 * The reference is the same receiver with the shortcut defeated: before each
 * call its quiet_until_us is set to 0, so every poll runs the full timeout
 * and hold checks. Both get the same long pseudo-random mix of good, bad,
 * stale, jumping and short frames, receiver stalls, gaps past the timeout
 * and the hold limit, and polls at arbitrary times; after every call both
 * must return the same, and hold the same status and counters.
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "e2e.h"

#define ID 0x0321u

static uint32_t rnd(uint32_t *x)
{
    *x = *x * 1103515245u + 12345u;
    return *x >> 8;
}

/* An 8-byte frame with @counter, its CRC right unless @bad. */
static void frame(uint8_t f[8], uint8_t counter, uint8_t fill, int bad)
{
    f[1] = (uint8_t)(0x50 | (counter & 0x0F));
    for (int i = 2; i < 8; i++)
        f[i] = (uint8_t)(fill * i);
    f[0] = (uint8_t)(e2e_crc(ID, f, 8) ^ (bad ? 0x01 : 0x00));
}

/* The same frame to both receivers: the same outcome. */
static void offer(e2e_rx_t *a, e2e_rx_t *ref, const uint8_t f[8], size_t len, uint64_t now)
{
    assert_int_equal(e2e_check(a, f, len, now), e2e_check(ref, f, len, now));
}

static void same(const e2e_rx_t *a, const e2e_rx_t *ref)
{
    assert_int_equal(e2e_rx_status(a), e2e_rx_status(ref));
    assert_memory_equal(e2e_rx_counters(a), e2e_rx_counters(ref), sizeof(e2e_counters_t));
}

/* One script of @steps events from seed @seed on a receiver with @cfg. Return: the reference's counters. */
static e2e_counters_t run_script(const e2e_cfg_t *cfg, uint32_t seed, int steps)
{
    e2e_rx_t a, ref;
    uint64_t now = 1000;
    uint8_t counter = 0;
    uint32_t x = seed;

    assert_int_equal(e2e_rx_init(&a, cfg), 0);
    assert_int_equal(e2e_rx_init(&ref, cfg), 0);
    for (int i = 0; i < steps; i++) {
        uint32_t r = rnd(&x) % 100;
        uint8_t f[8];

        /* Time: mostly a cycle (10 ms) give or take, sometimes nothing, sometimes past the limits. */
        uint32_t t = rnd(&x) % 16;
        now += t < 2 ? 0 : t < 13 ? 9000u + rnd(&x) % 2000u : rnd(&x) % 60000u;
        ref.quiet_until_us = 0;
        if (r < 55) { /* the next frame */
            frame(f, counter, (uint8_t)i, 0);
            counter = (uint8_t)((counter + 1u) % E2E_COUNTER_MODULO);
            offer(&a, &ref, f, 8, now);
        } else if (r < 62) { /* CRC wrong */
            frame(f, counter, (uint8_t)i, 1);
            offer(&a, &ref, f, 8, now);
        } else if (r < 68) { /* the previous counter again: stale */
            frame(f, (uint8_t)((counter + E2E_COUNTER_MAX) % E2E_COUNTER_MODULO), (uint8_t)i, 0);
            offer(&a, &ref, f, 8, now);
        } else if (r < 72) { /* frames lost: a step of 2..5 */
            counter = (uint8_t)((counter + 1u + rnd(&x) % 5u) % E2E_COUNTER_MODULO);
            frame(f, counter, (uint8_t)i, 0);
            counter = (uint8_t)((counter + 1u) % E2E_COUNTER_MODULO);
            offer(&a, &ref, f, 8, now);
        } else if (r < 75) { /* too short */
            frame(f, counter, (uint8_t)i, 0);
            offer(&a, &ref, f, 7, now);
        } else if (r < 82) { /* the receiver was not running for a while, then polls */
            uint64_t from = now, to = now + 1000u + rnd(&x) % 50000u;

            e2e_note_stall(&a, from, to);
            e2e_note_stall(&ref, from, to);
            same(&a, &ref);
            now = to;
            ref.quiet_until_us = 0;
            assert_int_equal(e2e_poll(&a, now), e2e_poll(&ref, now));
        } else { /* a poll, at once or a little later */
            now += rnd(&x) % 3 == 0 ? rnd(&x) % 30000u : 0;
            assert_int_equal(e2e_poll(&a, now), e2e_poll(&ref, now));
        }
        same(&a, &ref);
    }
    /* the script reached every status, so the shortcut was tried against each */
    assert_true(e2e_rx_counters(&ref)->timeouts > 0);
    assert_true(e2e_rx_counters(&ref)->ok > 0);
    return *e2e_rx_counters(&ref);
}

/* Cases: the DBC's tolerant receiver (2 errors per 10 frames, hold 25 ms, timeout 30 ms), 20 seeds. */
static void test_tolerant_matches_full_poll(void **state)
{
    e2e_cfg_t c = e2e_cfg_make(ID, 8, 2, 3, 10);

    (void)state;
    for (uint32_t seed = 1; seed <= 20; seed++) {
        e2e_counters_t n = run_script(&c, seed, 5000);

        /* held values, errors (the hold limit among their causes) and recoveries all happened */
        assert_true(n.tolerated > 0 && n.errors > 0 && n.initial > 1);
    }
}

/* Cases: the strict one-strike receiver, and one with no hold limit (event-only cycle for the hold). */
static void test_strict_and_unheld_match_full_poll(void **state)
{
    e2e_cfg_t strict = e2e_cfg_make(ID, 8, 2, 3, 10);
    e2e_cfg_t unheld = e2e_cfg_make(ID, 8, 3, 4, 10);

    (void)state;
    e2e_cfg_set_tolerance(&strict, 0, 0, 10);
    e2e_cfg_set_tolerance(&unheld, 3, 8, 0);
    for (uint32_t seed = 100; seed < 110; seed++) {
        assert_int_equal(run_script(&strict, seed, 5000).tolerated, 0);
        (void)run_script(&unheld, seed, 5000);
    }
}

/* Cases: the limit itself: a poll exactly at last accepted + timeout is quiet, 1 µs later it times out;
 * with a stall noted the limit moves by the stall; a held value's limit comes before the timeout's. */
static void test_limits_at_the_microsecond(void **state)
{
    e2e_cfg_t c = e2e_cfg_make(ID, 8, 2, 3, 10); /* timeout 30 000 µs, hold 25 000 µs */
    e2e_rx_t rx;
    uint8_t f[8];

    (void)state;
    assert_int_equal(e2e_rx_init(&rx, &c), 0);
    assert_int_equal(rx.quiet_until_us, UINT64_MAX); /* nothing received: nothing to time out */
    frame(f, 0, 1, 0);
    assert_int_equal(e2e_check(&rx, f, 8, 5000), E2E_INITIAL);
    assert_int_equal(rx.quiet_until_us, 35000);
    assert_int_equal(e2e_poll(&rx, 35000), RX_OK);
    e2e_note_stall(&rx, 20000, 24000); /* 4 ms not running */
    assert_int_equal(rx.quiet_until_us, 39000);
    assert_int_equal(e2e_poll(&rx, 39000), RX_OK);
    assert_int_equal(e2e_poll(&rx, 39001), RX_TIMEOUT);
    assert_int_equal(rx.quiet_until_us, UINT64_MAX);

    assert_int_equal(e2e_rx_init(&rx, &c), 0);
    frame(f, 0, 1, 0);
    assert_int_equal(e2e_check(&rx, f, 8, 0), E2E_INITIAL);
    frame(f, 1, 1, 1); /* a bad CRC, tolerated: the value is held */
    assert_int_equal(e2e_check(&rx, f, 8, 10000), E2E_WRONG_CRC);
    assert_int_equal(rx.quiet_until_us, 25000);
    assert_int_equal(e2e_poll(&rx, 25000), RX_OK);
    assert_int_equal(e2e_poll(&rx, 25001), RX_ERROR);
    assert_int_equal(rx.quiet_until_us, 30000); /* the timeout is next */
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_tolerant_matches_full_poll),
        cmocka_unit_test(test_strict_and_unheld_match_full_poll),
        cmocka_unit_test(test_limits_at_the_microsecond),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
