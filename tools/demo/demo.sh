#!/usr/bin/env bash
# demo.sh: the ECBS suite end to end on a vcan interface.
#
#   1. the bus: two processes talk through the project's CAN layer while
#      candump watches (ecbs-bustest send/recv, $ECBS_DEMO_FRAMES frames);
#   2. every scenario of tools/scenarios/ in lockstep with the real daemons
#      (ecbs-ebc, ecbs-gen, ecbs-bms, ecbs-plant --lockstep), through
#      tools/demo/run-scenario.sh;
#   3. stop40 once more in real time (every program on its own 10 ms timer);
#   4. every scenario in the in-process simulator ecbs-sim;
#   5. tools/demo/report.sh: build/demo/summary.json, every run beside the
#      paper's numbers, lockstep traces against sim traces, the real-time run
#      against the lockstep one. Exits 0 only if all of that holds.
# Outputs in build/demo/ (ECBS_DEMO_OUT): <scenario>.<mode>.csv traces,
# .json summaries, .log program messages, summary.json.
#
# Run it as `make demo`, or directly: without ECBS_CANIF it re-runs itself
# under vcan_scripts/vcan-run.sh. ECBS_DEMO_SCENARIOS="stop20 stop40" runs a
# subset (the checks then cover what ran). ECBS_DEMO_SECURITY=secoc runs the
# lockstep, real-time and ecbs-sim runs with the security profile on
# (docs/SECURITY.md; fresh keys and freshness files under $OUT/secoc/, the
# simulator's own freshness files in $OUT/secoc/fv-sim): the report's
# byte-for-byte comparison then holds between the secured bus and the
# secured simulator, and the paper's numbers are checked on secured runs. The demo is a list of steps (STEPS
# below), each a function step_<name> returning 0 or failing with a message;
# everything started in the background is registered with start_bg and
# stopped on exit.
set -uo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
cd "$root" || exit 2

if [[ -z ${ECBS_CANIF:-} ]]; then
    exec vcan_scripts/vcan-run.sh -- tools/demo/demo.sh "$@"
fi

IF=$ECBS_CANIF
BIN=${ECBS_BIN:-build/bin}
FRAMES=${ECBS_DEMO_FRAMES:-100}
OUT=${ECBS_DEMO_OUT:-build/demo}
SCENARIOS=${ECBS_DEMO_SCENARIOS:-stop20 stop40 stop60 baseline-stop20 baseline-stop40 baseline-stop60 urban highway urban-physical highway-physical}
ID=0x123
SECURITY=${ECBS_DEMO_SECURITY:-off}
sec_sets=()
sim_sets=()
case $SECURITY in
off) ;;
secoc)
    rm -rf "$OUT/secoc" && mkdir -p "$OUT/secoc/keys" "$OUT/secoc/fv" || exit 2
    "$BIN/ecbs-keygen" --id 1 "$OUT/secoc/keys/"{EBC,GEN,BMS,PLANT}.key 2>/dev/null || exit 2
    sec_sets=(--set bus.security=secoc --set bus.key_id=1 --set "bus.key_dir=$OUT/secoc/keys"
        --set "bus.freshness_dir=$OUT/secoc/fv")
    sim_sets=("${sec_sets[@]}" --set "bus.freshness_dir=$OUT/secoc/fv-sim")
    mkdir -p "$OUT/secoc/fv-sim" || exit 2
    ;;
*)
    echo "demo: ECBS_DEMO_SECURITY='$SECURITY': expected off or secoc" >&2
    exit 2
    ;;
esac

demo_t0=$(date +%s.%N)
logdir=$(mktemp -d "${TMPDIR:-/tmp}/ecbs-demo.XXXXXX") || exit 2
declare -A bg_pid=()

say() { echo "demo: $*"; }
fail() {
    echo "demo: $*" >&2
    return 1
}

# start_bg NAME CMD...: run CMD in the background, output to $logdir/NAME.log.
start_bg() {
    local name=$1
    shift
    "$@" >"$logdir/$name.log" 2>&1 &
    bg_pid[$name]=$!
}

# wait_bg NAME: wait for a background process to end; its exit status.
wait_bg() {
    local name=$1 rc
    wait "${bg_pid[$name]}"
    rc=$?
    unset "bg_pid[$name]"
    return "$rc"
}

# stop_bg NAME: SIGTERM it (programs here exit cleanly on it) and reap it.
stop_bg() {
    local name=$1
    [[ -n ${bg_pid[$name]:-} ]] || return 0
    kill -TERM "${bg_pid[$name]}" 2>/dev/null
    wait "${bg_pid[$name]}" 2>/dev/null
    unset "bg_pid[$name]"
}

cleanup() {
    local n
    for n in "${!bg_pid[@]}"; do
        stop_bg "$n"
    done
    rm -rf "$logdir"
}
trap cleanup EXIT
trap 'exit 130' INT
trap 'exit 143' TERM

# wait_rx LIST PATTERN: wait (at most 5 s) until the kernel's CAN receive
# list /proc/net/can/rcvlist_LIST has an entry on $IF matching PATTERN, i.e.
# a process has bound its socket and set its filter. Without /proc/net/can
# (can.ko without procfs) fall back to a fixed pause.
wait_rx() {
    local list=/proc/net/can/rcvlist_$1 pattern=$2
    if [[ ! -r $list ]]; then
        sleep 1
        return 0
    fi
    for _ in $(seq 1 50); do
        grep -Eq "^ +$IF +$pattern" "$list" && return 0
        sleep 0.1
    done
    fail "no receiver on $IF matching '$pattern' in $list after 5 s"
}

# ---------------------------------------------------------------------------
step_check() {
    [[ -x $BIN/ecbs-bustest ]] || fail "$BIN/ecbs-bustest not built (run: make all)" || return 1
    command -v candump >/dev/null || fail "candump not found (install can-utils)" || return 1
    say "bus $IF, $FRAMES frames on id $ID"
}

step_candump() {
    start_bg candump candump -ta "$IF"
    # candump without filters registers in the "all" list.
    wait_rx all '000 +00000000'
}

step_recv() {
    start_bg recv "$BIN/ecbs-bustest" recv -i "$IF" -n "$FRAMES" --id "$ID"
    wait_rx sff "${ID#0x} "
}

step_send() {
    "$BIN/ecbs-bustest" send -i "$IF" -n "$FRAMES" --id "$ID" ||
        fail "ecbs-bustest send failed (status $?)"
}

step_recv_done() {
    wait_bg recv
    local rc=$?
    sed 's/^/  recv | /' "$logdir/recv.log"
    [[ $rc -eq 0 ]] || fail "ecbs-bustest recv failed (status $rc)"
}

step_candump_show() {
    # Give candump a moment for the last frame, then stop it (it flushes).
    sleep 0.2
    stop_bg candump
    local seen
    seen=$(grep -Ec "  $IF  ${ID#0x} " "$logdir/candump.log")
    say "candump saw $seen frames on id $ID; the first ones:"
    head -n 8 "$logdir/candump.log" | sed 's/^/  candump | /'
    [[ $seen -eq $FRAMES ]] || fail "candump saw $seen frames, expected $FRAMES"
}

# ---------------------------------------------------------------------------
# The suite

# elapsed SECONDS_START: "12.3 s"
elapsed() { awk -v a="$1" -v b="$(date +%s.%N)" 'BEGIN { printf "%.1f s", b - a }'; }

step_suite_setup() {
    local p
    for p in ecbs-ebc ecbs-gen ecbs-bms ecbs-plant ecbs-sim; do
        [[ -x $BIN/$p ]] || fail "$BIN/$p not built (run: make all)" || return 1
    done
    mkdir -p "$OUT" || fail "cannot make $OUT" || return 1
    rm -f "$OUT"/*.csv "$OUT"/*.json "$OUT"/*.log "$OUT"/*.state
    say "scenarios: $SCENARIOS (security profile: $SECURITY)"
}

step_suite_lockstep() {
    local s t0
    for s in $SCENARIOS; do
        t0=$(date +%s.%N)
        tools/demo/run-scenario.sh "${sec_sets[@]}" "$s" "$OUT" || fail "$s in lockstep failed (see $OUT/$s.lockstep-vcan.log)" ||
            return 1
        say "$s lockstep-vcan: $(tail -n 1 "$OUT/$s.lockstep-vcan.json" | sed 's/.*"energy_Wh": \([0-9.]*\).*"duration_s": \([0-9.]*\).*/\1 Wh regenerated, \2 s simulated/') in $(elapsed "$t0")"
    done
}

step_suite_realtime() {
    local t0
    [[ " $SCENARIOS " == *" stop40 "* ]] || return 0
    t0=$(date +%s.%N)
    tools/demo/run-scenario.sh "${sec_sets[@]}" --realtime stop40 "$OUT" || fail "stop40 in real time failed (see $OUT/stop40.realtime-vcan.log)" ||
        return 1
    say "stop40 realtime-vcan in $(elapsed "$t0")"
}

step_suite_sim() {
    local s
    for s in $SCENARIOS; do
        "$BIN/ecbs-sim" -q -c "tools/scenarios/$s.ini" "${sim_sets[@]}" -t "$OUT/$s.sim.csv" -j "$OUT/$s.sim.json" \
            >/dev/null 2>"$OUT/$s.sim.log" || fail "ecbs-sim $s failed: $(tail -n 3 "$OUT/$s.sim.log")" || return 1
    done
    say "ecbs-sim ran $(wc -w <<<"$SCENARIOS") scenarios"
}

step_report() {
    tools/demo/report.sh "$OUT" || fail "the results do not hold (above)"
}

STEPS=(check candump recv send recv_done candump_show suite_setup suite_lockstep suite_realtime suite_sim report)

for s in "${STEPS[@]}"; do
    say "-- $s"
    "step_$s" || {
        echo "demo: FAILED at step '$s'" >&2
        exit 1
    }
done
say "OK: the bus carried $FRAMES frames end to end, every scenario ran and every check held in $(elapsed "$demo_t0"); results in $OUT/"
