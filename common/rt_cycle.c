/*
 * rt_cycle.c - the real-time step decision. See rt_cycle.h.
 */
#include "rt_cycle.h"

#include <string.h>

#include "ecbs_assert.h"

void rt_cycle_init(rt_cycle_t *c, uint32_t period_us, bool event_stepped, uint32_t fallback_us,
                   uint64_t now_us)
{
    ECBS_ASSERT(c && period_us > 0);
    memset(c, 0, sizeof(*c));
    c->period_us = period_us;
    c->event_stepped = event_stepped;
    c->fallback_us = fallback_us ? fallback_us : period_us / 2;
    if (event_stepped) {
        c->next_us = now_us + period_us;
    } else {
        uint64_t phase_us = period_us / 2; /* half a period after the plant's ticks (rt_cycle.h) */
        c->next_us =
            now_us < phase_us ? phase_us : ((now_us - phase_us) / period_us + 1) * period_us + phase_us;
    }
}

uint64_t rt_cycle_deadline_us(const rt_cycle_t *c)
{
    return c->event_stepped ? c->next_us + c->fallback_us : c->next_us;
}

rt_step_t rt_cycle_timer(rt_cycle_t *c, uint64_t now_us)
{
    uint64_t deadline = rt_cycle_deadline_us(c), late, passed;

    c->wakeups++;
    if (now_us < deadline)
        return RT_STEP_NONE;
    late = now_us - deadline;
    passed = late / c->period_us; /* further deadlines behind us: cycles without a step */
    if (late > c->max_late_us)
        c->max_late_us = late;
    c->overruns += passed;
    c->next_us += (passed + 1) * c->period_us;
    c->steps++;
    if (!c->event_stepped)
        return RT_STEP_CYCLE;
    c->fallback_steps++;
    return RT_STEP_FALLBACK;
}

rt_step_t rt_cycle_event(rt_cycle_t *c, uint64_t now_us)
{
    if (!c->event_stepped)
        return rt_cycle_timer(c, now_us);
    c->wakeups++;
    c->steps++;
    if (now_us + c->period_us / 2 < c->next_us) {
        c->extra_steps++;
        return RT_STEP_EXTRA;
    }
    /* Late beyond the fallback means the timer wake-up itself was late: those are overruns. */
    if (now_us > c->next_us + c->fallback_us)
        c->overruns += (now_us - c->next_us - c->fallback_us) / c->period_us;
    c->event_steps++;
    c->next_us = now_us + c->period_us; /* follow the event source's phase */
    return RT_STEP_CYCLE;
}

uint64_t rt_cycle_stall(rt_cycle_t *c, uint64_t due_us, uint64_t now_us)
{
    uint64_t stall_us;

    ECBS_ASSERT(c);
    if (now_us <= due_us || now_us - due_us <= RT_STALL_MIN_us)
        return 0;
    stall_us = now_us - due_us;
    c->stalls++;
    if (stall_us > c->max_stall_us)
        c->max_stall_us = stall_us;
    return stall_us;
}
