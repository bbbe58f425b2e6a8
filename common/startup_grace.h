/*
 * startup_grace.h - a node's start-up grace, the one every node uses.
 *
 * The suite's programs start in any order, so at start-up a node's inputs
 * come at different times. Within the grace an input that has never had a
 * valid frame (never RX_OK) is not a fault: the node's safe reaction for a
 * missing input still applies (no regeneration on its account), but no fault
 * is latched, counted or reported. Once the input has been seen, the normal
 * rules hold: its loss is a fault at once, grace or not. An input still never
 * seen when the grace ends is a fault then, so a node that never comes is
 * still detected: startup_grace_ms after the receiver's first step, within
 * one step (plus the receiver's own debounce where it has one).
 *
 * The grace runs from the node's first step, not from process start: in real
 * time that is its first wake-up with the bus up (the time a program needs to
 * start, slow under User-Mode Linux, is not taken from it); in lockstep and
 * in ecbs-sim its first tick.
 *
 * Configured the same way in every node, a `startup_grace_ms` key of the
 * node's section (STARTUP_GRACE_ROW below: one default, range and help).
 *
 * Pure: time and receive statuses come in as arguments.
 */
#ifndef ECBS_STARTUP_GRACE_H
#define ECBS_STARTUP_GRACE_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "params.h"
#include "rx_status.h"

#define STARTUP_GRACE_INPUTS 32 /* inputs one grace can follow (bits of seen) */

/* The config row of a node's section: `startup_grace_ms`, a double field of the same name in @type. */
#define STARTUP_GRACE_DEFAULT_ms 2000.0
#define STARTUP_GRACE_HELP       "an input never received yet is no fault before this (from the first step), ms"
#define STARTUP_GRACE_ROW(section, type)                                               \
    {                                                                                  \
        (section), "startup_grace_ms", PARAM_DOUBLE, offsetof(type, startup_grace_ms), \
            STARTUP_GRACE_DEFAULT_ms, 0.0, 60000.0, false, false, STARTUP_GRACE_HELP   \
    }

typedef struct {
    bool started;      /* a step has run: start_us is valid */
    bool in_grace;     /* this step is within the grace */
    uint64_t start_us; /* the first step */
    uint32_t seen;     /* bit i: input i has been RX_OK at least once */
} startup_grace_t;

/* startup_grace_init() - before the first step: no input seen. */
void startup_grace_init(startup_grace_t *g);

/*
 * startup_grace_step() - a step of the node at @now_us (monotonic µs), with
 * the grace @grace_ms (read each step, so a reload takes effect). The first
 * call starts the grace.
 * Return: whether this step is within the grace (also kept in g->in_grace).
 */
bool startup_grace_step(startup_grace_t *g, uint64_t now_us, double grace_ms);

/*
 * startup_grace_excused() - input @input (0..STARTUP_GRACE_INPUTS-1, the
 * node's own numbering) has receive status @rx in this step. Call it once per
 * input and step, after startup_grace_step(): RX_OK marks the input seen.
 * Return: true if its not being RX_OK is no fault now (never seen, within
 * the grace); false otherwise (RX_OK, seen before, or the grace is over).
 */
bool startup_grace_excused(startup_grace_t *g, unsigned input, rx_status_t rx);

/* startup_grace_seen() - whether input @input has been RX_OK at least once. */
bool startup_grace_seen(const startup_grace_t *g, unsigned input);

#endif /* ECBS_STARTUP_GRACE_H */
