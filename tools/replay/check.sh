#!/usr/bin/env bash
# check.sh BIN_DIR: the replay-check step of `make test` (on the host).
#
# Lockstep logs of the suite's own runs, from ecbs-sim --candump (the same
# frames, in the same order, as a candump of the lockstep run on vcan;
# tests/integration/test_bench_tools.sh checks that on the bus):
#   1. the log of every scenario of `make demo` through the EBC, the generator and the BMS:
#      no divergence;
#   2. a log recorded with a changed EBC parameter, through the EBC with
#      the scenario's own parameters: a divergence, first at the line where
#      that log first differs from the unchanged one (found by cmp, not by
#      the replay), and the same in --json;
#   3. the same log through the EBC given the changed parameter too: none.
set -uo pipefail
# shellcheck source=tools/bench/check-lib.sh
. "$(dirname "${BASH_SOURCE[0]}")/../bench/check-lib.sh"
check_setup replay-check "${1:-}"

# The demo's scenarios (tools/demo/demo.sh), each log removed once replayed (the cycles' are ~100 MB).
for s in ${ECBS_REPLAY_SCENARIOS:-stop20 stop40 stop60 baseline-stop20 baseline-stop40 baseline-stop60 urban highway urban-physical highway-physical}; do
    cfg=tools/scenarios/$s.ini
    "$bin/ecbs-sim" -q -c "$cfg" --candump "$out/$s.log" >/dev/null 2>"$out/$s.sim.err" ||
        { die "$s: ecbs-sim failed: $(tail -n 3 "$out/$s.sim.err")"; continue; }
    frames=$(wc -l <"$out/$s.log")
    for n in ebc gen bms; do
        if "$bin/ecbs-replay" -q -c "$cfg" "$n" "$out/$s.log" >"$out/$s.$n.txt" 2>&1; then
            echo "replay-check: $s through $n: $frames frames, no divergence"
        else
            die "$s through $n: $(grep -m1 -A3 DIVERGED "$out/$s.$n.txt" || tail -n 3 "$out/$s.$n.txt")"
        fi
    done
    [[ $s == stop40 ]] || rm -f "$out/$s.log"
done

# A changed parameter: the regen share margin k of the allocation.
s=stop40 cfg=tools/scenarios/stop40.ini set=alloc_margin_k=0.8
"$bin/ecbs-sim" -q -c "$cfg" --set "$set" --candump "$out/$s.k.log" >/dev/null 2>&1 || die "ecbs-sim --set $set failed"
expect=$(cmp "$out/$s.log" "$out/$s.k.log" | sed -n 's/.* line \([0-9]*\)$/\1/p')
[[ -n $expect ]] || die "the log with $set does not differ from the unchanged one"
"$bin/ecbs-replay" -q -c "$cfg" ebc "$out/$s.k.log" >"$out/$s.k.txt" 2>&1
rc=$?
got=$(sed -n 's/^DIVERGED: .* first at line \([0-9]*\)$/\1/p' "$out/$s.k.txt")
if [[ $rc -eq 1 && -n $expect && $got == "$expect" ]]; then
    echo "replay-check: $s recorded with $set, through ebc with the scenario's parameters: first divergence at line $got, where the logs first differ"
else
    die "$s with $set: exit $rc, first divergence at line '${got}', expected $expect"
fi
"$bin/ecbs-replay" -q -c "$cfg" --json ebc "$out/$s.k.log" >"$out/$s.k.json" 2>/dev/null
grep -q "\"first_divergence\":{\"line\":$expect," "$out/$s.k.json" || die "--json does not name line $expect"
if "$bin/ecbs-replay" -q -c "$cfg" --set "$set" ebc "$out/$s.k.log" >"$out/$s.k2.txt" 2>&1; then
    echo "replay-check: the same log through ebc with $set: no divergence"
else
    die "the same log through ebc with $set diverged: $(grep -m1 DIVERGED "$out/$s.k2.txt")"
fi

# Bad input is refused with a message naming it.
printf '(1.0) vcan0 080#00\nnot a frame\n' >"$out/bad.log"
msg=$("$bin/ecbs-replay" ebc "$out/bad.log" 2>&1)
[[ $? -eq 2 && $msg == *"bad.log:2:"* ]] || die "a malformed log line: '$msg'"
msg=$("$bin/ecbs-replay" plant "$out/$s.log" 2>&1)
[[ $? -eq 2 && $msg == *"unknown node 'plant'"* ]] || die "an unknown node: '$msg'"
msg=$("$bin/ecbs-replay" --set nope=1 ebc "$out/$s.log" 2>&1)
[[ $? -eq 2 && $msg == *nope* ]] || die "an unknown parameter: '$msg'"

check_end
