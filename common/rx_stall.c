/*
 * rx_stall.c - observed silence of one input. See rx_stall.h.
 */
#include "rx_stall.h"

#include "ecbs_assert.h"

void rx_stall_note(rx_stall_t *s, uint64_t last_us, uint64_t from_us, uint64_t to_us)
{
    ECBS_ASSERT(s);
    if (from_us < last_us)
        from_us = last_us;
    if (from_us < s->end_us)
        from_us = s->end_us;
    if (to_us <= from_us)
        return;
    s->stalled_us += to_us - from_us;
    s->end_us = to_us;
}

void rx_stall_frame(rx_stall_t *s)
{
    ECBS_ASSERT(s);
    s->stalled_us = 0;
}

uint64_t rx_stall_silence_us(const rx_stall_t *s, uint64_t last_us, uint64_t now_us)
{
    uint64_t wall_us;

    ECBS_ASSERT(s);
    wall_us = now_us > last_us ? now_us - last_us : 0;
    return wall_us > s->stalled_us ? wall_us - s->stalled_us : 0;
}
