/*
 * rt_cycle.h - when a real-time node steps: one step per cycle, on its cycle
 * timer or on an event frame, with the overruns counted.
 *
 * Pure logic over monotonic microseconds (no clock, no timer): the daemon
 * shell (node_daemon.c) arms one absolute CLOCK_MONOTONIC timer at
 * rt_cycle_deadline_us(), and on every wake-up tells this module what woke
 * it; the answer says whether the node steps.
 *
 * Timer-stepped node (GEN, BMS): the cycle is a fixed grid on
 * CLOCK_MONOTONIC, k x period_us + period_us / 2: half a period after the
 * plant's ticks (k x period_us), so these nodes read the cycle's plant and
 * EBC frames and the plant reads theirs at its next tick (the lockstep
 * chain's order), and the host runs two short bursts a cycle instead of
 * every process at the same instant. A late wake-up does not shift the
 * later ones. A wake-up that
 * comes after one or more further grid points steps once; the grid points
 * passed over are counted in `overruns`.
 *
 * Event-stepped node (the EBC on the rider's lever frame): the node steps
 * when an event frame arrives, so a lever change is answered in the wake-up
 * that brings it, and the cycle follows the event source (the next event is
 * expected one period later). The timer is only the fallback: if no event
 * came fallback_us after the expected time, the node steps on the timer
 * (counted in `fallback_steps`: the event source is late or lost) and
 * expects the next event one period after the missed one. An event that
 * comes more than half a period before the expected time is an extra step
 * (`extra_steps`), not a new cycle: the node answers it but the cycle keeps
 * its phase.
 */
#ifndef ECBS_RT_CYCLE_H
#define ECBS_RT_CYCLE_H

#include <stdbool.h>
#include <stdint.h>

typedef enum {
    RT_STEP_NONE = 0,     /* nothing to do (a timer wake-up before the deadline) */
    RT_STEP_CYCLE = 1,    /* the cycle's step (timer-stepped, or the expected event) */
    RT_STEP_EXTRA = 2,    /* event-stepped: an event within the cycle already stepped */
    RT_STEP_FALLBACK = 3, /* event-stepped: no event in time, the timer steps */
} rt_step_t;

typedef struct {
    uint64_t period_us;
    uint64_t fallback_us; /* event-stepped: the timer's delay after the expected event */
    bool event_stepped;
    uint64_t next_us; /* the next grid point, or the time the next event is expected */
    /* counters (never reset) */
    uint64_t wakeups;        /* rt_cycle_timer() + rt_cycle_event() calls */
    uint64_t steps;          /* wake-ups that stepped, whatever the reason */
    uint64_t event_steps;    /* RT_STEP_CYCLE on an event */
    uint64_t extra_steps;    /* RT_STEP_EXTRA */
    uint64_t fallback_steps; /* RT_STEP_FALLBACK */
    uint64_t overruns;       /* cycles passed over without a step (the node woke too late) */
    uint64_t max_late_us;    /* the latest a timer wake-up came after its deadline */
    uint64_t stalls;         /* stepped wake-ups more than RT_STALL_MIN_us after their deadline */
    uint64_t max_stall_us;   /* the longest of them */
} rt_cycle_t;

/*
 * A wake-up later than this after its deadline is a stall: the host did not
 * run the node (the same 2 ms after which the bench calls a send late). A
 * timer-stepped node that steps at the grid point its timer reached sees a
 * stall only from one period late on; below that its step time is on time.
 */
#define RT_STALL_MIN_us 2000u

/*
 * rt_cycle_init() - start at @now_us. Timer-stepped: the first deadline is the
 * first grid point (a multiple of @period_us plus half of it) after @now_us. Event-stepped: the first event
 * is expected within one period; the fallback is @fallback_us after that
 * (0: half a period). @period_us must be > 0.
 */
void rt_cycle_init(rt_cycle_t *c, uint32_t period_us, bool event_stepped, uint32_t fallback_us,
                   uint64_t now_us);

/* rt_cycle_deadline_us() - when the timer should fire next (absolute, monotonic µs). */
uint64_t rt_cycle_deadline_us(const rt_cycle_t *c);

/* rt_cycle_timer() - the timer fired and the clock says @now_us. */
rt_step_t rt_cycle_timer(rt_cycle_t *c, uint64_t now_us);

/* rt_cycle_event() - an event frame woke the node at @now_us (event-stepped nodes; a
 * timer-stepped node treats it as a timer wake-up). */
rt_step_t rt_cycle_event(rt_cycle_t *c, uint64_t now_us);

/*
 * rt_cycle_stall() - a stepping wake-up at @now_us whose timer was due at
 * @due_us. Later than RT_STALL_MIN_us: a stall from @due_us to @now_us,
 * counted in stalls and max_stall_us. Return: its length in µs, 0 for none.
 */
uint64_t rt_cycle_stall(rt_cycle_t *c, uint64_t due_us, uint64_t now_us);

#endif /* ECBS_RT_CYCLE_H */
