/*
 * startup_grace.c - the start-up grace every node shares. See startup_grace.h.
 */
#include "startup_grace.h"

#include <string.h>

#include "ecbs_assert.h"

void startup_grace_init(startup_grace_t *g)
{
    ECBS_ASSERT(g != NULL);
    memset(g, 0, sizeof(*g));
}

bool startup_grace_step(startup_grace_t *g, uint64_t now_us, double grace_ms)
{
    ECBS_ASSERT(g != NULL);
    if (!g->started) {
        g->started = true;
        g->start_us = now_us;
    }
    /* A clock behind the first step (a caller's bug) counts as the first step: still within the grace. */
    uint64_t since_us = now_us > g->start_us ? now_us - g->start_us : 0;
    g->in_grace = (double)since_us < grace_ms * 1000.0;
    return g->in_grace;
}

bool startup_grace_excused(startup_grace_t *g, unsigned input, rx_status_t rx)
{
    ECBS_ASSERT(g != NULL && input < STARTUP_GRACE_INPUTS);
    uint32_t bit = UINT32_C(1) << input;

    if (rx == RX_OK) {
        g->seen |= bit;
        return false;
    }
    return g->in_grace && (g->seen & bit) == 0;
}

bool startup_grace_seen(const startup_grace_t *g, unsigned input)
{
    ECBS_ASSERT(g != NULL && input < STARTUP_GRACE_INPUTS);
    return (g->seen & (UINT32_C(1) << input)) != 0;
}
