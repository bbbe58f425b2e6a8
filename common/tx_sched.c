/*
 * tx_sched.c - cyclic-TX scheduler (the timing rules are in tx_sched.h).
 */
#include "tx_sched.h"

#include <errno.h>
#include <string.h>

#include "ecbs_assert.h"

static void bump(uint32_t *c, uint64_t by)
{
    *c = (UINT32_MAX - *c < by) ? UINT32_MAX : (uint32_t)(*c + by);
}

int tx_sched_init(tx_sched_t *s, const tx_sched_entry_t *table, size_t n, tx_sched_slot_t *slots,
                  uint64_t late_tol_us, uint64_t now_us)
{
    if (!s || !table || !slots || n == 0)
        return -EINVAL;
    for (size_t i = 0; i < n; i++)
        if (table[i].period_ms > 0 && table[i].offset_ms >= table[i].period_ms)
            return -EINVAL;
    *s = (tx_sched_t){ .table = table, .slots = slots, .n = n, .late_tol_us = late_tol_us };
    for (size_t i = 0; i < n; i++)
        slots[i] = (tx_sched_slot_t){ .next_us = now_us + (uint64_t)table[i].offset_ms * 1000u };
    return 0;
}

/*
 * Is cyclic entry i due at now? If so, account for lateness and skipped grid
 * points and move next_us to the first grid point after now.
 */
static bool cyclic_due(tx_sched_t *s, size_t i, uint64_t now_us)
{
    tx_sched_slot_t *sl = &s->slots[i];
    uint64_t period_us = (uint64_t)s->table[i].period_ms * 1000u;
    uint64_t lateness, passed;

    if (period_us == 0 || now_us + s->early_tol_us < sl->next_us)
        return false;
    lateness = now_us > sl->next_us ? now_us - sl->next_us : 0;
    /* grid points after next_us that are also behind us (mostly none: no division for that) */
    passed = lateness < period_us ? 0 : lateness / period_us;
    if (passed > 0) {
        bump(&sl->skipped, passed);
        bump(&s->skipped, passed);
    }
    /* Lateness of this send relative to the grid point it stands for (the latest one passed). */
    if (lateness - passed * period_us > s->late_tol_us) {
        bump(&sl->late, 1);
        bump(&s->late, 1);
    }
    sl->next_us += (passed + 1) * period_us;
    return true;
}

/* May the pending event of entry i go out now without breaking its minimum spacing? */
static bool event_may_send(const tx_sched_t *s, size_t i, uint64_t now_us)
{
    const tx_sched_slot_t *sl = &s->slots[i];
    uint64_t gap_us = sl->min_gap_us;

    if (gap_us == 0)
        return true;
    return sl->sent == 0 || now_us - sl->last_sent_us >= gap_us; /* else too soon after the previous send */
}

/* An event sent less than min_gap before the entry's grid point stands for
 * that grid point: the cyclic send is not waited for (the event would be
 * late) nor repeated right after it (the gap would break). */
static void event_takes_grid_point(tx_sched_t *s, size_t i, uint64_t now_us)
{
    tx_sched_slot_t *sl = &s->slots[i];
    uint64_t period_us = (uint64_t)s->table[i].period_ms * 1000u;

    if (period_us > 0 && sl->min_gap_us > 0 && sl->next_us - now_us < sl->min_gap_us) {
        sl->next_us += period_us;
        bump(&sl->advanced, 1);
    }
}

int tx_sched_due(tx_sched_t *s, uint64_t now_us, size_t *due, size_t max)
{
    size_t k = 0;

    if (!s || (!due && max > 0))
        return -EINVAL;
    for (size_t i = 0; i < s->n && k < max; i++) {
        tx_sched_slot_t *sl = &s->slots[i];
        bool cyc = cyclic_due(s, i, now_us);
        if (cyc || (sl->event && event_may_send(s, i, now_us))) {
            if (sl->event)
                bump(cyc ? &sl->merged : &sl->early, 1);
            if (!cyc)
                event_takes_grid_point(s, i, now_us);
            sl->event = false;
            sl->last_sent_us = now_us;
            bump(&sl->sent, 1);
            due[k++] = i;
        }
    }
    return (int)k;
}

int tx_sched_trigger(tx_sched_t *s, size_t index)
{
    if (!s || index >= s->n)
        return -EINVAL;
    s->slots[index].event = true;
    return 0;
}

int tx_sched_set_min_gap(tx_sched_t *s, size_t index, uint32_t gap_ms)
{
    if (!s || index >= s->n)
        return -EINVAL;
    s->slots[index].min_gap_us = (uint64_t)gap_ms * 1000u;
    return 0;
}

int tx_sched_set_early_tol(tx_sched_t *s, uint64_t early_tol_us)
{
    if (!s)
        return -EINVAL;
    s->early_tol_us = early_tol_us;
    return 0;
}

int tx_sched_find(const tx_sched_t *s, uint32_t frame_id)
{
    ECBS_ASSERT(s);
    for (size_t i = 0; i < s->n; i++)
        if (s->table[i].frame_id == frame_id)
            return (int)i;
    return -ENOENT;
}

/* The first time a call sends the slot's next grid point. */
static uint64_t sends_from(const tx_sched_t *s, const tx_sched_slot_t *sl)
{
    return sl->next_us > s->early_tol_us ? sl->next_us - s->early_tol_us : 0;
}

uint64_t tx_sched_next_us(const tx_sched_t *s, uint64_t now_us)
{
    uint64_t next = UINT64_MAX;

    ECBS_ASSERT(s);
    for (size_t i = 0; i < s->n; i++) {
        const tx_sched_slot_t *sl = &s->slots[i];
        if (sl->event) {
            uint64_t gap_us = sl->min_gap_us;
            uint64_t t = now_us;
            if (gap_us && sl->sent > 0 && sl->last_sent_us + gap_us > t)
                t = sl->last_sent_us + gap_us;
            if (t < next)
                next = t;
        }
        if (s->table[i].period_ms > 0 && sends_from(s, sl) < next)
            next = sends_from(s, sl);
    }
    return next;
}

const tx_sched_slot_t *tx_sched_slot(const tx_sched_t *s, size_t index)
{
    if (!s || index >= s->n)
        return NULL;
    return &s->slots[index];
}

int tx_sched_frames(tx_sched_t *s, uint64_t now_us, void *ctx, struct can_frame *frames, size_t max,
                    uint32_t *build_errors)
{
    size_t due[TX_SCHED_FRAMES_MAX];
    int n, out = 0;

    if (!s || (!frames && max > 0))
        return -EINVAL;
    n = tx_sched_due(s, now_us, due, max < TX_SCHED_FRAMES_MAX ? max : TX_SCHED_FRAMES_MAX);
    for (int i = 0; i < n; i++) {
        const tx_sched_entry_t *e = &s->table[due[i]];
        struct can_frame *f = &frames[out];
        uint8_t len = 0;

        memset(f, 0, sizeof(*f));
        if (e->build == NULL || e->build(ctx, f->data, &len) != 0) {
            if (build_errors && *build_errors < UINT32_MAX)
                (*build_errors)++;
            continue;
        }
        f->can_id = e->frame_id;
        f->len = len;
        out++;
    }
    return out;
}
