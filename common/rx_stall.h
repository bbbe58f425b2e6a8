/*
 * rx_stall.h - observed silence of one input: the time since its last good
 * frame, less the time the receiver itself was not running.
 *
 * A receiver that woke late (its host did not run it) could not watch its
 * input meanwhile, and on a shared host its senders were starved by the same
 * cause: their frames come late, not never. So an input's timeout runs on
 * observed silence (docs/REALTIME.md, "Jitter without blindness"):
 *
 *   observed = (now - last good frame) - (the receiver's stalls since it)
 *
 * With no stall noted it is the wall silence: nothing changes on a host that
 * runs the node on time. A lost input is still detected once the receiver
 * has been running for the timeout after the last frame; in wall time that
 * is later by the length of the stalls in between, never more.
 *
 * Pure: times (monotonic µs) come in as arguments.
 */
#ifndef ECBS_RX_STALL_H
#define ECBS_RX_STALL_H

#include <stdint.h>

typedef struct {
    uint64_t stalled_us; /* stall time counted since the last good frame */
    uint64_t end_us;     /* the end of the last stall counted (so none is counted twice) */
} rx_stall_t;

/*
 * rx_stall_note() - the receiver was not running from @from_us to @to_us.
 * The part after @last_us (the input's last good frame) and after the stalls
 * already counted is added.
 */
void rx_stall_note(rx_stall_t *s, uint64_t last_us, uint64_t from_us, uint64_t to_us);

/* rx_stall_frame() - a good frame came: the stalls before it no longer count. */
void rx_stall_frame(rx_stall_t *s);

/* rx_stall_silence_us() - observed silence at @now_us since the last good frame at @last_us. */
uint64_t rx_stall_silence_us(const rx_stall_t *s, uint64_t last_us, uint64_t now_us);

#endif /* ECBS_RX_STALL_H */
