#!/usr/bin/env bash
# test_realtime_loop.sh - the real-time loop's counts (docs/REALTIME.md), from
# the daemons' own "real time:" lines after a real-time stop20 on vcan:
#   - every wake-up of ecbs-gen, ecbs-bms and ecbs-ebc is a step (one wake-up
#     per cycle: no received frame wakes a timer-stepped node, and no timer
#     wake-up is wasted);
#   - at most one send batch per step, and every step reads its queue (at
#     least one receive batch per step);
#   - the EBC steps on PLANT_RiderInput: most of its steps are on events
#     while the plant runs, and its timer moves with them;
#   - the loop's system calls per step stay at its design's count (GEN and
#     BMS 4 plus the clock offset once a second): at most 6; the EBC 4 on a
#     lever frame (no clock read: the frame's stamp is the step's time), 6 on
#     its fallback timer, so at most 5 while more than half its steps are on
#     the lever frame (checked below).
# Counts, not times: the same under load (a late wake-up is still one step).
set -uo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
cd "$root" || exit 2
. "$root/tests/integration/lib.sh"
rt_setup

before=$(can_receivers "$IF")
for n in ebc gen bms; do rt_start $n "$tmp"; done
wait_receiver "$IF" $((before + 10)) 5 || die "the three daemons did not bind their sockets within 5 s"
rt_start plant "$tmp"
rt_finish "stop20 in real time"

# count NODE WHAT: the number before WHAT in NODE's "real time:" line (-1 and a message if none)
count() {
    local v
    v=$(sed -n "s/.*real time:.*[ (]\([0-9]*\) $2.*/\1/p" "$tmp/$1.log" | tail -n1)
    if [[ -z $v ]]; then
        echo "FAIL: $1: no '$2' in its real-time line" >&2
        v=-1 # fails every check below
    fi
    echo "$v"
}
for n in gen bms ebc; do
    w=$(count $n wake-ups) st=$(count $n steps) rx=$(count $n 'receive batches') tx=$(count $n 'send batches')
    calls=$(count $n 'loop system calls')
    ((st > 100)) || die "$n: $st steps in a stop20 run (expected hundreds)"
    ((w == st)) || die "$n: $w wake-ups for $st steps (one wake-up per step expected)"
    ((tx <= st)) || die "$n: $tx send batches for $st steps (at most one per step)"
    ((rx >= st)) || die "$n: $rx receive batches for $st steps (every step reads its queue)"
    ((calls <= 6 * st)) || die "$n: $calls loop system calls for $st steps (more than 6 a step)"
    echo "ok: $n: $w wake-ups = $st steps, $rx receive / $tx send batches, $(awk -v c="$calls" -v s="$st" \
        'BEGIN { printf "%.2f", c / s }') system calls a step"
done
ev=$(count ebc 'on events') st=$(count ebc steps) moves=$(count ebc 'timer moves')
((2 * ev > st)) || die "ebc: only $ev of $st steps on PLANT_RiderInput"
((moves >= ev)) || die "ebc: $moves timer moves for $ev event steps (the fallback follows each event)"
calls=$(count ebc 'loop system calls')
((calls <= 5 * st)) || die "ebc: $calls loop system calls for $st steps (more than 5 a step: a clock read on the lever path?)"
echo "ok: ebc: $ev of $st steps on PLANT_RiderInput, the fallback timer moved $moves times"
echo "PASS: real-time loop: one wake-up per step, one send batch per step, the EBC on the lever frame"
