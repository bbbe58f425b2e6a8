/*
 * test_rx_stall.c - input timeouts that do not count the receiver's own
 * stalls (common/rx_stall.h, e2e_note_stall(), node_rx_note_stall()).
 *
 * Scripted times, no bus: a sender every 10 ms, a receiver polling every
 * 10 ms half a cycle later, and a host stall in which neither runs. The
 * timeout is the DBC's default, 3 cycles (30 ms).
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "e2e.h"
#include "ecbs_msgs.h"
#include "msg_io.h"
#include "node_rx.h"
#include "rx_stall.h"

#define MS      1000u /* µs */
#define CYCLE   (10u * MS)
#define TIMEOUT (30u * MS)
#define DATA_ID 0x0321u

static e2e_cfg_t cfg(void)
{
    return e2e_cfg_make(DATA_ID, 8, 2, 3, 10); /* 10 ms cycle, 3 cycles, the tolerant defaults */
}

/* One sender: a protected 8-byte frame with the next counter. */
typedef struct {
    e2e_cfg_t cfg;
    e2e_tx_t tx;
} sender_t;

static void send_to(sender_t *s, e2e_rx_t *rx, uint64_t t_us)
{
    uint8_t f[8] = { 0 };

    assert_int_equal(e2e_protect(&s->cfg, &s->tx, f, sizeof f), 0);
    assert_true(e2e_result_is_good(e2e_check(rx, f, sizeof f, t_us)));
}

static void setup(sender_t *s, e2e_rx_t *rx)
{
    s->cfg = cfg();
    e2e_tx_init(&s->tx);
    assert_int_equal(e2e_rx_init(rx, &s->cfg), 0);
}

/* Frames every cycle from 0 to @last_us (inclusive). */
static void send_until(sender_t *s, e2e_rx_t *rx, uint64_t last_us)
{
    for (uint64_t t = 0; t <= last_us; t += CYCLE)
        send_to(s, rx, t);
}

/* The first poll time (on the 5 ms phase, from @from_us) at which @rx times out; 0 if not before @until_us.
 */
static uint64_t first_timeout(e2e_rx_t *rx, uint64_t from_us, uint64_t until_us)
{
    for (uint64_t t = from_us; t <= until_us; t += CYCLE)
        if (e2e_poll(rx, t) == RX_TIMEOUT)
            return t;
    return 0;
}

/* The arithmetic: only the part after the last frame and after the stalls already counted. */
static void test_silence_arithmetic(void **state)
{
    rx_stall_t s = { 0, 0 };
    (void)state;

    assert_int_equal(rx_stall_silence_us(&s, 100, 150), 50);
    assert_int_equal(rx_stall_silence_us(&s, 100, 90), 0); /* a poll before the frame's stamp */
    rx_stall_note(&s, 100, 50, 80);                        /* before the last frame: nothing */
    assert_int_equal(s.stalled_us, 0);
    rx_stall_note(&s, 100, 90, 130); /* from the last frame on: 30 */
    assert_int_equal(s.stalled_us, 30);
    rx_stall_note(&s, 100, 110, 130); /* the same stall again: counted once */
    assert_int_equal(s.stalled_us, 30);
    rx_stall_note(&s, 100, 120, 140); /* overlapping: only the new 10 */
    assert_int_equal(s.stalled_us, 40);
    assert_int_equal(rx_stall_silence_us(&s, 100, 150), 10);
    assert_int_equal(rx_stall_silence_us(&s, 100, 120), 0);
    rx_stall_frame(&s); /* a frame: the stalls before it are forgotten */
    assert_int_equal(rx_stall_silence_us(&s, 150, 170), 20);
    rx_stall_note(&s, 150, 130, 140); /* ended before that frame: nothing */
    assert_int_equal(s.stalled_us, 0);
}

/* On time (no stall noted): the timeout as always, within 3 cycles + one step of the last frame. */
static void test_on_time_loss(void **state)
{
    sender_t s;
    e2e_rx_t rx;
    (void)state;

    setup(&s, &rx);
    send_until(&s, &rx, 100 * MS); /* the sender dies after 100 ms */
    uint64_t t = first_timeout(&rx, 105 * MS, 1000 * MS);
    assert_int_equal(t, 135 * MS);
    assert_true(t <= 100 * MS + TIMEOUT + CYCLE);
    assert_int_equal(e2e_rx_counters(&rx)->timeouts, 1);
}

/*
 * A host stall of 43 ms (103 to 146 ms): the receiver, due at 105 ms, wakes at
 * 146 ms; the sender, starved too, sends its next frame at 147 ms. Without
 * the stall noted the receiver times out on its own starvation; with it, not.
 */
static void test_self_stall_not_a_fault(void **state)
{
    sender_t s, s_blind;
    e2e_rx_t rx, blind;
    (void)state;

    setup(&s, &rx);
    setup(&s_blind, &blind);
    send_until(&s, &rx, 100 * MS);
    send_until(&s_blind, &blind, 100 * MS);
    assert_int_equal(e2e_poll(&rx, 95 * MS), RX_OK);

    e2e_note_stall(&rx, 105 * MS, 146 * MS);
    assert_int_equal(e2e_poll(&rx, 146 * MS), RX_OK);         /* observed: 46 - 41 = 5 ms */
    assert_int_equal(e2e_poll(&blind, 146 * MS), RX_TIMEOUT); /* the old rule: 46 ms */

    send_to(&s, &rx, 147 * MS); /* the late frame comes: no fault */
    for (uint64_t t = 150; t <= 400; t += 10) {
        send_to(&s, &rx, t * MS);
        assert_int_equal(e2e_poll(&rx, t * MS + 5 * MS), RX_OK);
    }
    assert_int_equal(e2e_rx_counters(&rx)->timeouts, 0);
    assert_int_equal(e2e_rx_counters(&rx)->errors, 0);
}

/*
 * The sender dies at the start of the stall. Detected once the receiver has
 * observed 30 ms of silence: within the timeout + one step after the stall.
 */
static void test_loss_during_stall(void **state)
{
    sender_t s;
    e2e_rx_t rx;
    (void)state;

    setup(&s, &rx);
    send_until(&s, &rx, 100 * MS);
    e2e_note_stall(&rx, 105 * MS, 146 * MS);
    assert_int_equal(e2e_poll(&rx, 146 * MS), RX_OK);
    /* observed silence 5 ms at 146 ms, then the receiver runs on time: 30 ms observed at 171 ms */
    uint64_t t = first_timeout(&rx, 155 * MS, 1000 * MS);
    assert_int_equal(t, 175 * MS);
    assert_true(t <= 146 * MS + TIMEOUT + CYCLE);
    assert_int_equal(e2e_poll(&rx, 175 * MS), RX_TIMEOUT);
    /* The sender back: the first good frame resynchronises as after any timeout. */
    send_to(&s, &rx, 180 * MS);
    assert_int_equal(e2e_rx_status(&rx), RX_OK);
}

/*
 * A receiver stalled 8 ms of every 10: the lost input is still detected,
 * after 30 ms of observed time (the stall time is all it does not count).
 */
static void test_repeated_stalls_bounded(void **state)
{
    sender_t s;
    e2e_rx_t rx;
    uint64_t t, detected = 0;
    (void)state;

    setup(&s, &rx);
    send_until(&s, &rx, 100 * MS);
    for (t = 105 * MS; t < 2000 * MS && !detected; t += CYCLE) {
        e2e_note_stall(&rx, t, t + 8 * MS); /* due at t, woke at t + 8 ms */
        if (e2e_poll(&rx, t + 8 * MS) == RX_TIMEOUT)
            detected = t + 8 * MS;
    }
    assert_true(detected != 0);
    /* observed: the wall silence less 8 ms for each stall noted (the poll's own included) */
    uint64_t observed = (detected - 100 * MS) - ((detected - 105 * MS) / CYCLE + 1) * 8 * MS;
    assert_true(observed > TIMEOUT);
    assert_true(observed <= TIMEOUT + CYCLE);
}

/* A stall noted while timed out, or before any frame, changes nothing. */
static void test_stall_without_reference(void **state)
{
    sender_t s;
    e2e_rx_t rx;
    (void)state;

    setup(&s, &rx);
    e2e_note_stall(&rx, 0, 50 * MS); /* never received: stays TIMEOUT */
    assert_int_equal(e2e_poll(&rx, 50 * MS), RX_TIMEOUT);
    send_until(&s, &rx, 100 * MS);
    assert_int_equal(first_timeout(&rx, 105 * MS, 1000 * MS), 135 * MS);
    e2e_note_stall(&rx, 140 * MS, 400 * MS); /* timed out already */
    assert_int_equal(e2e_poll(&rx, 400 * MS), RX_TIMEOUT);
    assert_int_equal(e2e_rx_counters(&rx)->timeouts, 1);
}

/* The hold limit after a tolerated bad frame runs on observed time as well. */
static void test_hold_limit_observed(void **state)
{
    sender_t s;
    e2e_rx_t rx;
    uint8_t bad[8] = { 0 };
    (void)state;

    setup(&s, &rx);
    send_until(&s, &rx, 100 * MS);
    bad[0] = 0x55; /* a CRC that does not match: tolerated, the last value held */
    assert_int_equal(e2e_check(&rx, bad, sizeof bad, 110 * MS), E2E_WRONG_CRC);
    assert_int_equal(e2e_rx_status(&rx), RX_OK);
    e2e_note_stall(&rx, 115 * MS, 140 * MS);
    assert_int_equal(e2e_poll(&rx, 140 * MS), RX_OK); /* 40 wall, 15 observed: within the 25 ms hold */
    send_to(&s, &rx, 141 * MS);
    assert_int_equal(e2e_rx_status(&rx), RX_OK);
    assert_int_equal(e2e_rx_counters(&rx)->errors, 0);
}

/* node_rx_note_stall() reaches every entry of a node's list (GEN's, from the DBC). */
static void test_node_rx_every_entry(void **state)
{
    node_rx_t r;
    msg_tx_t tx;
    struct can_frame f;
    ecbs_gen_rx_phys_t phys;
    uint8_t raw[256] = { 0 };
    (void)state;

    assert_int_equal(node_rx_init(&r, ecbs_gen_rx_ids, ECBS_GEN_RX_COUNT), 0);
    assert_int_equal(msg_tx_init(&tx, ECBS_EBC_BRAKE_CMD_FRAME_ID), 0);
    for (uint64_t t = 0; t <= 100 * MS; t += CYCLE) {
        memset(&f, 0, sizeof f);
        assert_int_equal(msg_tx_frame(&tx, raw, &f), 0);
        assert_int_equal(node_rx_frame(&r, &f, t, &phys), ECBS_GEN_RX_EBC_BRAKE_CMD);
    }
    node_rx_note_stall(&r, 105 * MS, 146 * MS);
    assert_int_equal(node_rx_poll(&r, ECBS_GEN_RX_EBC_BRAKE_CMD, 146 * MS), RX_OK);
    assert_int_equal(node_rx_poll(&r, ECBS_GEN_RX_EBC_BRAKE_CMD, 165 * MS), RX_OK);
    assert_int_equal(node_rx_poll(&r, ECBS_GEN_RX_EBC_BRAKE_CMD, 175 * MS), RX_TIMEOUT);
    /* never received: a stall does not make it OK */
    assert_int_equal(node_rx_poll(&r, ECBS_GEN_RX_BMS_LIMITS, 175 * MS), RX_TIMEOUT);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_silence_arithmetic),      cmocka_unit_test(test_on_time_loss),
        cmocka_unit_test(test_self_stall_not_a_fault),  cmocka_unit_test(test_loss_during_stall),
        cmocka_unit_test(test_repeated_stalls_bounded), cmocka_unit_test(test_stall_without_reference),
        cmocka_unit_test(test_hold_limit_observed),     cmocka_unit_test(test_node_rx_every_entry),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
