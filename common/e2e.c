/*
 * e2e.c - E2E protect and check (the contract and the state rules are in e2e.h).
 */
#include "e2e.h"

#include <errno.h>

#include "crc8.h"
#include "ecbs_assert.h"

#define COUNTER_MASK 0x0Fu

e2e_cfg_t e2e_cfg_make(uint16_t data_id, uint8_t dlc, uint8_t max_delta, uint32_t timeout_cycles,
                       uint32_t cycle_ms)
{
    e2e_cfg_t c = { 0 };
    uint64_t t_us;

    c.data_id = data_id;
    c.dlc = dlc;
    c.max_delta_counter = max_delta ? max_delta : E2E_DEFAULT_MAX_DELTA;
    if (timeout_cycles == 0)
        timeout_cycles = E2E_DEFAULT_TIMEOUT_CYC;
    t_us = (uint64_t)timeout_cycles * cycle_ms * 1000u;
    /* An absurd product saturates rather than wraps into a short timeout. */
    c.timeout_us = t_us > UINT32_MAX ? UINT32_MAX : (uint32_t)t_us;
    c.recovery_frames = E2E_DEFAULT_RECOVERY;
    e2e_cfg_set_tolerance(&c, E2E_DEFAULT_MAX_ERRORS, 0, cycle_ms);
    return c;
}

void e2e_cfg_set_tolerance(e2e_cfg_t *cfg, uint8_t max_errors, uint8_t window_cycles, uint32_t cycle_ms)
{
    ECBS_ASSERT(cfg);
    if (window_cycles == 0)
        window_cycles = E2E_DEFAULT_WINDOW;
    cfg->window_frames = window_cycles > E2E_WINDOW_MAX ? E2E_WINDOW_MAX : window_cycles;
    cfg->max_errors = max_errors;
    /* One cycle of a held value, one to the frame after it, half a cycle of jitter. */
    cfg->hold_us = cycle_ms > UINT32_MAX / 2500u ? UINT32_MAX : cycle_ms * 2500u;
}

int e2e_cfg_valid(const e2e_cfg_t *cfg)
{
    if (!cfg)
        return -EINVAL;
    if (cfg->dlc < E2E_MIN_DLC || cfg->dlc > E2E_MAX_DLC)
        return -EINVAL;
    if (cfg->max_delta_counter < 1 || cfg->max_delta_counter > E2E_COUNTER_MAX)
        return -EINVAL;
    if (cfg->recovery_frames < 1)
        return -EINVAL;
    if (cfg->window_frames < 1 || cfg->window_frames > E2E_WINDOW_MAX || cfg->max_errors > cfg->window_frames)
        return -EINVAL;
    return 0;
}

uint8_t e2e_crc(uint16_t data_id, const uint8_t *data, size_t len)
{
    ECBS_ASSERT(data && len >= 1);
    /* The data id low byte first, then the payload after the CRC byte: one stream. */
    return crc8_final(crc8_update_pair(crc8_init(), (uint8_t)(data_id & 0xFFu), (uint8_t)(data_id >> 8),
                                       data + 1, len - 1));
}

void e2e_tx_init(e2e_tx_t *tx)
{
    ECBS_ASSERT(tx);
    tx->counter = 0;
}

int e2e_protect(const e2e_cfg_t *cfg, e2e_tx_t *tx, uint8_t *data, size_t len)
{
    if (e2e_cfg_valid(cfg) != 0 || !tx || !data || len != cfg->dlc)
        return -EINVAL;
    data[1] = (uint8_t)((data[1] & ~COUNTER_MASK) | (tx->counter & COUNTER_MASK));
    data[0] = e2e_crc(cfg->data_id, data, len);
    tx->counter = (uint8_t)((tx->counter + 1u) % E2E_COUNTER_MODULO);
    return 0;
}

const char *e2e_result_name(e2e_result_t r)
{
    static const char *const names[E2E_RESULT_COUNT] = {
        [E2E_OK] = "OK",
        [E2E_OK_LOST] = "OK_LOST",
        [E2E_INITIAL] = "INITIAL",
        [E2E_REPEATED] = "REPEATED",
        [E2E_WRONG_SEQUENCE] = "WRONG_SEQUENCE",
        [E2E_WRONG_CRC] = "WRONG_CRC",
        [E2E_WRONG_DLC] = "WRONG_DLC",
        [E2E_BAD_COUNTER] = "BAD_COUNTER",
    };

    if ((unsigned)r >= E2E_RESULT_COUNT)
        return "?";
    return names[r];
}

bool e2e_result_is_good(e2e_result_t r)
{
    return r == E2E_OK || r == E2E_OK_LOST || r == E2E_INITIAL;
}

/* @a + @b, saturating: a limit past the end of time is never reached. */
static uint64_t add_sat(uint64_t a, uint64_t b)
{
    return UINT64_MAX - a < b ? UINT64_MAX : a + b;
}

/*
 * The time up to which e2e_poll() finds nothing to do, from the state now.
 * Silence past a limit L (silence = now - last accepted - stalls, or 0) is
 * the same as now > last accepted + stalls + L, so each limit is one time.
 * Without a reference the status is RX_TIMEOUT and nothing is held: no limit.
 * Called after every change of the fields the limits read.
 */
static void rearm(e2e_rx_t *rx)
{
    uint64_t until = UINT64_MAX;

    if (rx->has_ref) {
        uint64_t base = add_sat(rx->last_accept_us, rx->stall.stalled_us);

        if (rx->cfg.timeout_us != 0)
            until = add_sat(base, rx->cfg.timeout_us);
        if (rx->held && rx->status == RX_OK && rx->cfg.hold_us != 0 && add_sat(base, rx->cfg.hold_us) < until)
            until = add_sat(base, rx->cfg.hold_us);
    }
    rx->quiet_until_us = until;
}

/* Counters saturate: a fault counter that wraps to 0 would read as "healthy". */
static void bump(uint32_t *c, uint32_t by)
{
    *c = (UINT32_MAX - *c < by) ? UINT32_MAX : *c + by;
}

int e2e_rx_init(e2e_rx_t *rx, const e2e_cfg_t *cfg)
{
    if (!rx || e2e_cfg_valid(cfg) != 0)
        return -EINVAL;
    *rx = (e2e_rx_t){ 0 };
    rx->cfg = *cfg;
    rx->status = RX_TIMEOUT;
    rearm(rx);
    return 0;
}

/* Enter RX_ERROR (counted once per entry). */
static void to_error(e2e_rx_t *rx)
{
    if (rx->status != RX_ERROR)
        bump(&rx->cnt.errors, 1);
    rx->status = RX_ERROR;
    rx->held = false;
}

void e2e_note_stall(e2e_rx_t *rx, uint64_t from_us, uint64_t to_us)
{
    ECBS_ASSERT(rx);
    if (rx->has_ref) { /* else nothing to wait for: timed out already, or never received */
        rx_stall_note(&rx->stall, rx->last_accept_us, from_us, to_us);
        rearm(rx);
    }
}

rx_status_t e2e_poll(e2e_rx_t *rx, uint64_t now_us)
{
    uint64_t silence_us;

    ECBS_ASSERT(rx);
    if (now_us <= rx->quiet_until_us) /* no limit passed: what the checks below would find */
        return rx->status;
    silence_us = rx_stall_silence_us(&rx->stall, rx->last_accept_us, now_us);
    /* A tolerated failure holds the last value; no good frame after it in time is a loss. */
    if (rx->held && rx->status == RX_OK && rx->cfg.hold_us != 0 && silence_us > rx->cfg.hold_us) {
        to_error(rx);
        rx->good_run = 0;
    }
    if (rx->has_ref && rx->cfg.timeout_us != 0 && silence_us > rx->cfg.timeout_us) {
        rx->status = RX_TIMEOUT;
        rx->has_ref = false;
        rx->good_run = 0;
        rx->held = false;
        rx->err_hist = 0;
        bump(&rx->cnt.timeouts, 1);
    }
    rearm(rx);
    return rx->status;
}

static uint32_t window_mask(const e2e_cfg_t *c)
{
    return c->window_frames >= 32u ? UINT32_MAX : (1u << c->window_frames) - 1u;
}

/* Failed frames among the last window_frames checked (bit 0 the newest). */
static unsigned window_errors(const e2e_rx_t *rx)
{
    return (unsigned)__builtin_popcount(rx->err_hist & window_mask(&rx->cfg));
}

/*
 * A check failed. In RX_TIMEOUT nothing valid has arrived, so the status
 * stays. While RX_OK an isolated failure is tolerated (e2e.h); @tolerable is
 * false for failures that never are (WRONG_SEQUENCE).
 */
static void fail(e2e_rx_t *rx, bool tolerable)
{
    rx->good_run = 0;
    if (rx->status == RX_TIMEOUT)
        return;
    rx->err_hist = (rx->err_hist << 1) | 1u;
    if (rx->status == RX_OK && tolerable && !rx->held && rx->cfg.max_errors > 0 &&
        window_errors(rx) <= rx->cfg.max_errors) {
        rx->held = true;
        bump(&rx->cnt.tolerated, 1);
        return;
    }
    to_error(rx);
}

static void accept(e2e_rx_t *rx, uint8_t counter, uint64_t now_us)
{
    rx->last_counter = counter;
    rx->has_ref = true;
    rx->has_last = true;
    rx->last_accept_us = now_us;
    rx_stall_frame(&rx->stall);
}

/* A good in-sequence frame: counts towards recovery from RX_ERROR. */
static void good(e2e_rx_t *rx)
{
    rx->err_hist <<= 1;
    rx->held = false;
    if (rx->status == RX_ERROR) {
        if (++rx->good_run >= rx->cfg.recovery_frames) {
            rx->status = RX_OK;
            rx->good_run = 0;
        }
    } else {
        rx->status = RX_OK;
    }
}

/* e2e_check() without the poll before it and the limits after it. */
static e2e_result_t check_frame(e2e_rx_t *rx, const uint8_t *data, size_t len, uint64_t now_us)
{
    uint8_t counter;
    unsigned delta;

    if (!data || len != rx->cfg.dlc) {
        bump(&rx->cnt.wrong_dlc, 1);
        fail(rx, true);
        return E2E_WRONG_DLC;
    }
    if (data[0] != e2e_crc(rx->cfg.data_id, data, len)) {
        bump(&rx->cnt.wrong_crc, 1);
        fail(rx, true);
        return E2E_WRONG_CRC;
    }
    counter = data[1] & COUNTER_MASK;
    if (counter > E2E_COUNTER_MAX) {
        bump(&rx->cnt.bad_counter, 1);
        fail(rx, true);
        return E2E_BAD_COUNTER;
    }
    if (!rx->has_ref) {
        /*
         * Start or after a timeout: nothing to compare with, resynchronise,
         * except on the very counter last accepted: a transmitter stuck
         * repeating one frame must not come back as RX_OK after each timeout.
         */
        if (rx->has_last && counter == rx->last_counter) {
            bump(&rx->cnt.repeated, 1);
            return E2E_REPEATED;
        }
        accept(rx, counter, now_us);
        rx->status = RX_OK;
        rx->good_run = 0;
        rx->held = false;
        rx->err_hist = 0;
        bump(&rx->cnt.initial, 1);
        return E2E_INITIAL;
    }

    /* Step modulo 15, so 14 -> 0 is +1 and 13 -> 1 is +3. */
    delta = (counter + E2E_COUNTER_MODULO - rx->last_counter) % E2E_COUNTER_MODULO;
    /*
     * Equal, or (tolerant receiver) up to max_delta_counter behind: a stale or
     * late frame (repeated, or overtaken by its successor); the reference stays.
     */
    if (delta == 0 || (rx->cfg.max_errors > 0 && delta >= E2E_COUNTER_MODULO - rx->cfg.max_delta_counter)) {
        bump(&rx->cnt.repeated, 1);
        fail(rx, true);
        return E2E_REPEATED;
    }
    accept(rx, counter, now_us);
    if (delta > rx->cfg.max_delta_counter) {
        bump(&rx->cnt.wrong_sequence, 1);
        bump(&rx->cnt.lost_frames, delta - 1);
        fail(rx, false);
        return E2E_WRONG_SEQUENCE;
    }
    good(rx);
    if (delta > 1) {
        bump(&rx->cnt.ok_lost, 1);
        bump(&rx->cnt.lost_frames, delta - 1);
        return E2E_OK_LOST;
    }
    bump(&rx->cnt.ok, 1);
    return E2E_OK;
}

e2e_result_t e2e_check(e2e_rx_t *rx, const uint8_t *data, size_t len, uint64_t now_us)
{
    e2e_result_t r;

    ECBS_ASSERT(rx);
    e2e_poll(rx, now_us);
    r = check_frame(rx, data, len, now_us);
    rearm(rx);
    return r;
}

rx_status_t e2e_rx_status(const e2e_rx_t *rx)
{
    ECBS_ASSERT(rx);
    return rx->status;
}

const e2e_counters_t *e2e_rx_counters(const e2e_rx_t *rx)
{
    ECBS_ASSERT(rx);
    return &rx->cnt;
}
