/*
 * e2e.h - end-to-end protection of safety frames (AUTOSAR E2E profile 1 style).
 *
 * Frame layout (docs/E2E.md, docs/PROTOCOL_PLAN.md "E2E layout"):
 *   byte 0        CRC-8/SAE-J1850 (common/crc8.h)
 *   byte 1 0..3   alive counter 0..14, +1 per transmission, 14 -> 0 (15 never sent)
 *   byte 1 4..7   free for signals (kept as packed)
 *   bytes 2..     signals
 * CRC input: data ID low byte, data ID high byte, then frame bytes 1..DLC-1.
 *
 * Sender:   e2e_tx_init(&tx); ... pack ...; e2e_protect(&cfg, &tx, data, dlc);
 * Receiver: e2e_rx_init(&rx, &cfg); on each frame e2e_check(&rx, data, dlc, now_us);
 *           on each tick e2e_poll(&rx, now_us); the node reads e2e_rx_status(&rx).
 *
 * Receive status (rx_status_t):
 *   RX_TIMEOUT  at start and whenever no frame was accepted for more than
 *               timeout_us. Bad frames do not leave RX_TIMEOUT (nothing valid
 *               arrived). The first good frame in RX_TIMEOUT becomes the
 *               counter reference and makes the status RX_OK at once,
 *               unless it repeats the counter last accepted before the
 *               timeout (REPEATED: a stuck transmitter stays timed out).
 *   RX_ERROR    after a check failure while not timed out that the
 *               tolerance below does not absorb. It stays until
 *               recovery_frames consecutive good frames (OK or OK_LOST)
 *               arrive; then RX_OK.
 *   RX_OK       otherwise.
 *
 * Tolerance (AUTOSAR E2E state machine style): a failed check (CRC, length,
 * counter 15, repeated counter) while RX_OK is tolerated when it is isolated:
 * the status stays RX_OK, the frame is refused (the node keeps the last valid
 * value) and the error is counted in `tolerated`. It is not isolated, and the
 * status becomes RX_ERROR, when
 *   - the frame before it failed as well (a value is held for one frame at
 *     most), or
 *   - more than max_errors of the last window_frames checked frames failed, or
 *   - no good frame follows within hold_us of the last accepted one (polled).
 * A late frame, its counter 1..max_delta_counter behind the reference (two
 * frames swapped on the way), is REPEATED (stale) for a tolerant receiver,
 * not a new reference. WRONG_SEQUENCE (frames lost beyond max_delta_counter)
 * is never tolerated.
 * max_errors = 0 is the strict one-strike receiver: every failure is RX_ERROR.
 *
 * A frame is "accepted" (refreshes the timeout) when its length and CRC are
 * right and its counter moved forward: OK, OK_LOST, INITIAL and also
 * WRONG_SEQUENCE, whose counter becomes the new reference (the sender is alive
 * but frames were lost: reported as an error, resynchronised, as AUTOSAR P1's
 * WRONGSEQUENCE). Stale (repeated counter), CRC and length failures never
 * refresh the timeout, so a transmitter stuck repeating one frame times out.
 *
 * Stalls of the receiver (docs/REALTIME.md, "Jitter without blindness"): a
 * receiver that was itself not running could not watch its input, and on a
 * shared host its senders were starved by the same cause. e2e_note_stall()
 * tells the receiver the interval it was not running; the part of it after
 * the last accepted frame is not counted as silence (common/rx_stall.h). The
 * timeout and the hold limit run on observed silence: now - last accepted -
 * stall time in between. With no stall noted nothing changes; a stall never
 * lengthens the observed time a lost input needs to be detected (the timeout
 * plus one step of the node), only the wall time, by the stall's own length.
 *
 * Time is a parameter (now_us, monotonic microseconds); nothing here reads a
 * clock, allocates, or prints. No dependence on generated code: the node's
 * I/O layer fills e2e_cfg_t from the generated message table, e.g.
 *   const ecbs_msg_info_t *m = ecbs_msg_find(ECBS_GEN_STATUS_FRAME_ID, false);
 *   e2e_cfg_t cfg = e2e_cfg_make(m->e2e_data_id, m->length, m->e2e_max_delta_counter,
 *                                m->e2e_timeout_cycles, m->cycle_time_ms);
 */
#ifndef ECBS_E2E_H
#define ECBS_E2E_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "rx_stall.h"
#include "rx_status.h"

#define E2E_COUNTER_MAX         14u /* counter runs 0..14, then 0 */
#define E2E_COUNTER_MODULO      15u
#define E2E_MIN_DLC             2u  /* CRC byte + counter byte */
#define E2E_MAX_DLC             8u  /* classical CAN */
#define E2E_DEFAULT_MAX_DELTA   2u  /* PROTOCOL_PLAN default of E2EMaxDeltaCounter */
#define E2E_DEFAULT_TIMEOUT_CYC 3u  /* PROTOCOL_PLAN default of E2ETimeoutCycles */
#define E2E_DEFAULT_RECOVERY    2u  /* good frames that end RX_ERROR */
#define E2E_DEFAULT_MAX_ERRORS  2u  /* default of E2EMaxErrors: failed frames tolerated per window */
#define E2E_DEFAULT_WINDOW      10u /* default of E2EWindowCycles: the window, in frames */
#define E2E_WINDOW_MAX          32u /* the window is a 32-bit history */

/* The configuration of one protected message. */
typedef struct {
    uint16_t data_id;          /* E2EDataID, both bytes enter the CRC (low first) */
    uint8_t dlc;               /* the frame length in bytes, E2E_MIN_DLC..E2E_MAX_DLC */
    uint8_t max_delta_counter; /* largest accepted counter step, 1..14 (1: no frame may be lost) */
    uint32_t timeout_us;       /* RX_TIMEOUT when nothing accepted for longer; 0 = never */
    uint8_t recovery_frames;   /* good frames in a row that end RX_ERROR, >= 1 */
    uint8_t max_errors;        /* failed frames tolerated within window_frames; 0 = one strike */
    uint8_t window_frames;     /* 1..E2E_WINDOW_MAX */
    uint32_t hold_us;          /* after a tolerated failure, RX_ERROR if no good frame within this
                                * of the last accepted one; 0 = only the timeout applies */
} e2e_cfg_t;

/*
 * e2e_cfg_make() - a configuration from the DBC's attributes.
 * @data_id:        E2EDataID
 * @dlc:            frame length
 * @max_delta:      E2EMaxDeltaCounter (0 -> E2E_DEFAULT_MAX_DELTA)
 * @timeout_cycles: E2ETimeoutCycles (0 -> E2E_DEFAULT_TIMEOUT_CYC)
 * @cycle_ms:       GenMsgCycleTime; 0 (event-only message) disables the timeout
 * recovery_frames is set to E2E_DEFAULT_RECOVERY; change the field to taste.
 * The tolerance gets its defaults: e2e_cfg_set_tolerance(c, E2E_DEFAULT_MAX_ERRORS, 0, cycle_ms).
 * Return: the configuration; check it with e2e_cfg_valid().
 */
e2e_cfg_t e2e_cfg_make(uint16_t data_id, uint8_t dlc, uint8_t max_delta, uint32_t timeout_cycles,
                       uint32_t cycle_ms);

/*
 * e2e_cfg_set_tolerance() - the error tolerance from the DBC's attributes.
 * @max_errors:    E2EMaxErrors, failed frames tolerated per window (0 = one strike)
 * @window_cycles: E2EWindowCycles (0 -> E2E_DEFAULT_WINDOW; above E2E_WINDOW_MAX -> the max)
 * @cycle_ms:      GenMsgCycleTime; the hold limit is 2.5 cycles (a held value
 *                 is used for one cycle, plus half a cycle of arrival jitter);
 *                 0 (event-only) disables it
 */
void e2e_cfg_set_tolerance(e2e_cfg_t *cfg, uint8_t max_errors, uint8_t window_cycles, uint32_t cycle_ms);

/* e2e_cfg_valid() - 0 if @cfg is usable, -EINVAL if a field is out of its range (see e2e_cfg_t). */
int e2e_cfg_valid(const e2e_cfg_t *cfg);

/*
 * e2e_crc() - the CRC of a protected frame: over data ID (low, high) and
 * @data[1..len-1]. Byte 0 is not read. @len >= 1.
 */
uint8_t e2e_crc(uint16_t data_id, const uint8_t *data, size_t len);

/* Sender state: the counter the next frame carries. */
typedef struct {
    uint8_t counter; /* 0..14 */
} e2e_tx_t;

/* e2e_tx_init() - the first protected frame will carry counter 0. */
void e2e_tx_init(e2e_tx_t *tx);

/*
 * e2e_protect() - stamp a packed frame before sending: write the counter into
 * the low nibble of byte 1 (the high nibble is kept), then the CRC into byte
 * 0, and advance the counter (14 -> 0).
 * Return: 0, or -EINVAL if @len differs from cfg->dlc or @cfg is invalid
 * (then neither the frame nor the counter changes).
 */
int e2e_protect(const e2e_cfg_t *cfg, e2e_tx_t *tx, uint8_t *data, size_t len);

/* The outcome of checking one received frame. */
typedef enum {
    E2E_OK = 0,         /* counter +1 */
    E2E_OK_LOST,        /* counter +2..max_delta: some frames lost, still within the limit */
    E2E_INITIAL,        /* first good frame after start or timeout: taken as the reference */
    E2E_REPEATED,       /* counter equal to the last one (tolerant: or just behind it): stale, ignored */
    E2E_WRONG_SEQUENCE, /* counter step beyond max_delta: error, but taken as the new reference */
    E2E_WRONG_CRC,      /* CRC mismatch: ignored */
    E2E_WRONG_DLC,      /* length differs from the configured DLC: ignored */
    E2E_BAD_COUNTER,    /* CRC right but counter 15, which no sender sends: ignored */
    E2E_RESULT_COUNT
} e2e_result_t;

/* e2e_result_name() - a short upper-case name ("OK", "WRONG_CRC", ...); "?" for out-of-range values. */
const char *e2e_result_name(e2e_result_t r);

/* e2e_result_is_good() - true for OK, OK_LOST and INITIAL: the frame's signals may be used. */
bool e2e_result_is_good(e2e_result_t r);

/* Named fault and traffic counters of one received message (they saturate, never wrap). */
typedef struct {
    uint32_t ok;             /* E2E_OK */
    uint32_t ok_lost;        /* E2E_OK_LOST */
    uint32_t initial;        /* E2E_INITIAL */
    uint32_t repeated;       /* E2E_REPEATED */
    uint32_t wrong_sequence; /* E2E_WRONG_SEQUENCE */
    uint32_t wrong_crc;      /* E2E_WRONG_CRC */
    uint32_t wrong_dlc;      /* E2E_WRONG_DLC */
    uint32_t bad_counter;    /* E2E_BAD_COUNTER */
    uint32_t lost_frames;    /* frames missing, from counter steps > 1 (OK_LOST and WRONG_SEQUENCE) */
    uint32_t timeouts;       /* entries into RX_TIMEOUT after having been OK or ERROR */
    uint32_t tolerated;      /* failed frames absorbed by the tolerance (status stayed RX_OK) */
    uint32_t errors;         /* entries into RX_ERROR */
} e2e_counters_t;

/* Receiver state of one message. Read it through the functions below. */
typedef struct {
    e2e_cfg_t cfg;           /* copied at init */
    rx_status_t status;      /* what the node reads */
    e2e_counters_t cnt;      /* named counters */
    uint64_t last_accept_us; /* when the last frame was accepted */
    uint8_t last_counter;    /* the reference, valid when has_ref */
    bool has_ref;            /* false at start and after a timeout */
    bool has_last;           /* last_counter holds a frame once accepted (kept across a timeout) */
    uint8_t good_run;        /* good frames in a row while RX_ERROR */
    uint32_t err_hist;       /* bit i: the frame checked i frames ago failed (window) */
    bool held;               /* the last checked frame failed and was tolerated */
    rx_stall_t stall;        /* the receiver's own stalls since last_accept_us (e2e_note_stall()) */
    uint64_t quiet_until_us; /* e2e_poll() up to this time changes nothing: the earliest hold or timeout
                              * limit, kept by every change of the state (a poll is then one compare) */
} e2e_rx_t;

/*
 * e2e_rx_init() - start in RX_TIMEOUT with no reference and zero counters.
 * Return: 0, or -EINVAL if @cfg is invalid (then @rx is unusable).
 */
int e2e_rx_init(e2e_rx_t *rx, const e2e_cfg_t *cfg);

/*
 * e2e_check() - check a received frame and update the state.
 * First applies e2e_poll(@now_us), so a frame after a long silence is treated
 * as the first after a timeout. @now_us must not go backwards.
 * Return: the outcome (the frame's signals may be used iff
 * e2e_result_is_good()); the status and counters are updated.
 */
e2e_result_t e2e_check(e2e_rx_t *rx, const uint8_t *data, size_t len, uint64_t now_us);

/*
 * e2e_poll() - detect the timeout: when nothing was accepted for more than
 * cfg.timeout_us of observed time (measured from the last accepted frame,
 * less the receiver's own stalls since, e2e_note_stall(); before the first
 * one the status is RX_TIMEOUT anyway) enter RX_TIMEOUT and drop the counter
 * reference. Call once per tick. Return: the status after the check.
 */
rx_status_t e2e_poll(e2e_rx_t *rx, uint64_t now_us);

/*
 * e2e_note_stall() - the receiver was not running from @from_us to @to_us
 * (it woke that late). The part after the last accepted frame (and after a
 * stall already noted) is added to the time e2e_poll() does not count as
 * silence; it is dropped at the next accepted frame. Before the first frame
 * or while timed out it changes nothing. Call it after the frames that came
 * before @to_us were checked and before e2e_poll(@to_us or later).
 */
void e2e_note_stall(e2e_rx_t *rx, uint64_t from_us, uint64_t to_us);

/* e2e_rx_status() - the current receive status. */
rx_status_t e2e_rx_status(const e2e_rx_t *rx);

/* e2e_rx_counters() - the named counters. */
const e2e_counters_t *e2e_rx_counters(const e2e_rx_t *rx);

#endif /* ECBS_E2E_H */
