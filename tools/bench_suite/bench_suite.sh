#!/usr/bin/env bash
# bench_suite.sh: the suite benchmark of `make bench` (docs/BENCH.md).
#
#   1. ecbs-sim on the urban cycle, run 3 times: simulated seconds per wall
#      second (median), i.e. the speed-up over real time of the in-process bus.
#   2. on vcan (vcan_scripts/vcan-run.sh: native or User-Mode Linux), the real
#      daemons ecbs-ebc, ecbs-gen, ecbs-bms and ecbs-plant --lockstep on a
#      shorter scenario: simulated seconds per wall second and wall time per
#      lockstep tick;
#   3. in the same vcan run, the raw two-process frame round trip
#      (ecbs-bustest echo + ping, p50) and the ratio tick / round trip.
#
# Every number is a ratio against something measured in the same run; nothing
# is judged on time. The script fails (exit 1) only if a run fails. It prints
# one table and writes build/bench/suite.json.
#
# Usage: tools/bench_suite/bench_suite.sh         (from anywhere; `make bench`)
# Environment (defaults in brackets):
#   ECBS_BIN               programs [build/bin]
#   ECBS_BENCH_OUT         output directory [build/bench]
#   ECBS_BENCH_SIM_RUNS    ecbs-sim repetitions [3]
#   ECBS_BENCH_SIM_CONFIG  scenario for ecbs-sim [tools/scenarios/urban.ini]
#   ECBS_BENCH_LS_CONFIG   scenario for lockstep [tools/scenarios/urban.ini]
#   ECBS_BENCH_LS_SET      plant --set for the lockstep scenario, space-separated [events=3]
#   ECBS_BENCH_PINGS       round trips for each raw ping, before and after lockstep [1000]
# The vcan part is this same script run by vcan-run.sh with --vcan DIR.
set -uo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
cd "$root" || exit 2

BIN=${ECBS_BIN:-build/bin}
OUT=${ECBS_BENCH_OUT:-build/bench}
SIM_RUNS=${ECBS_BENCH_SIM_RUNS:-3}
SIM_CONFIG=${ECBS_BENCH_SIM_CONFIG:-tools/scenarios/urban.ini}
LS_CONFIG=${ECBS_BENCH_LS_CONFIG:-tools/scenarios/urban.ini}
LS_SET=${ECBS_BENCH_LS_SET-events=3}
PINGS=${ECBS_BENCH_PINGS:-1000}
PING_ID=0x600 # unused by the DBC; the echo answers on 0x601
SYNC_ID=010   # PLANT_Sync (BO_ 16), as /proc/net/can lists it

prog=bench-suite
# shellcheck source=tools/bench_suite/bench_lib.sh
. "$root/tools/bench_suite/bench_lib.sh"

# median N...: the middle value (the mean of the two middle ones for an even count).
median() {
    printf '%s\n' "$@" | sort -g | awk '{ v[NR] = $1 } END {
        if (NR % 2) printf "%.6g", v[(NR + 1) / 2]; else printf "%.6g", (v[NR / 2] + v[NR / 2 + 1]) / 2 }'
}

set_args_from "$LS_SET"

# ---------------------------------------------------------------------------
# The vcan part: run by vcan-run.sh with ECBS_CANIF set. Writes DIR/vcan.env
# (KEY=number lines) and DIR/lockstep.csv / DIR/lockstep.json.

# wait_rx PATTERN COUNT: wait (at most 5 s) until /proc/net/can/rcvlist_sff
# lists COUNT receivers on $IF whose line matches PATTERN, i.e. the processes
# have bound their sockets and set their filters. Without procfs: a pause.
wait_rx() {
    local list=/proc/net/can/rcvlist_sff _
    if [[ ! -r $list ]]; then
        sleep 1
        return 0
    fi
    for _ in $(seq 1 50); do
        [[ $(grep -Ec "^ +$IF +$1" "$list") -ge $2 ]] && return 0
        sleep 0.1
    done
    say "warning: fewer than $2 receivers on $IF for '$1' after 5 s; going on (the plant repeats its first sync)"
}

# rtt_ping TAG: the raw round trip between two processes on the bus
# (ecbs-bustest echo + ping, $PINGS round trips); appends TAG_p50_us,
# TAG_p99_us and TAG_min_us to $dir/vcan.env.
rtt_ping() {
    local tag=$1 line rc p50 p99 rtmin
    "$BIN/ecbs-bustest" echo -i "$IF" -n 0 --id "$PING_ID" -q >"$logs/echo-$tag.log" 2>&1 &
    bg_pid[echo]=$!
    wait_rx "${PING_ID#0x} " 1
    line=$("$BIN/ecbs-bustest" ping -i "$IF" -n "$PINGS" --id "$PING_ID" 2>"$logs/ping-$tag.err")
    rc=$?
    stop_all
    [[ $rc -eq 0 ]] || fail "ecbs-bustest ping ($tag) exited with status $rc: $line $(cat "$logs/ping-$tag.err")"
    p50=$(sed -n 's/.* p50_us=\([0-9]*\).*/\1/p' <<<"$line")
    p99=$(sed -n 's/.* p99_us=\([0-9]*\).*/\1/p' <<<"$line")
    rtmin=$(sed -n 's/.* min_us=\([0-9]*\).*/\1/p' <<<"$line")
    [[ -n $p50 && -n $p99 && -n $rtmin ]] || fail "cannot read min/p50/p99 from ecbs-bustest ping: '$line'"
    printf '%s_p50_us=%s\n%s_p99_us=%s\n%s_min_us=%s\n' "$tag" "$p50" "$tag" "$p99" "$tag" "$rtmin" >>"$dir/vcan.env"
}

tmp=
dir=
logs=
vcan_part() {
    local rc t0 t1
    dir=$1
    IF=$ECBS_CANIF
    # Traces to the guest's own tmpfs where there is one: under UML the
    # host's files come through hostfs, which is slow and not what is measured.
    if [[ -d /dev/shm && -w /dev/shm ]]; then
        tmp=$(mktemp -d /dev/shm/ecbs-bench.XXXXXX) || fail "mktemp in /dev/shm"
    else
        tmp=$(mktemp -d "${TMPDIR:-/tmp}/ecbs-bench.XXXXXX") || fail "mktemp"
    fi
    logs=$dir/logs
    mkdir -p "$logs"
    trap 'stop_all; [[ -n $tmp ]] && rm -rf "$tmp"' EXIT
    trap 'exit 130' INT
    trap 'exit 143' TERM

    : >"$dir/vcan.env" || fail "cannot write $dir/vcan.env"
    # The round trip is measured before and after the lockstep run, so that a
    # change of load during the run shows (and averages out in the ratio).
    rtt_ping before

    # --- lockstep: the three daemons, then the plant as time master.
    "$BIN/ecbs-ebc" --lockstep --config "$LS_CONFIG" -i "$IF" -q >"$logs/ebc.log" 2>&1 &
    bg_pid[ebc]=$!
    "$BIN/ecbs-gen" --lockstep --config "$LS_CONFIG" -i "$IF" -q >"$logs/gen.log" 2>&1 &
    bg_pid[gen]=$!
    "$BIN/ecbs-bms" --lockstep --config "$LS_CONFIG" -i "$IF" -q \
        --state-file "$tmp/bms.state" >"$logs/bms.log" 2>&1 &
    bg_pid[bms]=$!
    wait_rx "$SYNC_ID " 3
    t0=$(now_s)
    "$BIN/ecbs-plant" --lockstep --config "$LS_CONFIG" "${set_args[@]}" -i "$IF" -q \
        -t "$tmp/lockstep.csv" -j "$tmp/lockstep.json" -m lockstep-vcan >"$logs/plant.log" 2>&1
    rc=$?
    t1=$(now_s)
    stop_all
    if [[ $rc -ne 0 ]]; then
        sed 's/^/  plant | /' "$logs/plant.log" >&2
        tail -n 5 "$logs"/{ebc,gen,bms}.log >&2
        fail "ecbs-plant --lockstep exited with status $rc (logs in $logs)"
    fi
    cp "$tmp/lockstep.csv" "$tmp/lockstep.json" "$dir/" || fail "cannot copy the lockstep outputs to $dir"

    rtt_ping after
    echo "ls_wall_s=$(sub "$t1" "$t0")" >>"$dir/vcan.env"
    return 0
}

dispatch "$@"

# ---------------------------------------------------------------------------
# The host part.
for p in ecbs-sim ecbs-plant ecbs-ebc ecbs-gen ecbs-bms ecbs-bustest; do
    [[ -x $BIN/$p ]] || fail "$BIN/$p not built (run: make all)"
done
[[ $SIM_RUNS =~ ^[1-9][0-9]*$ ]] || fail "ECBS_BENCH_SIM_RUNS='$SIM_RUNS' is not a positive count"
[[ $PINGS =~ ^[1-9][0-9]*$ ]] || fail "ECBS_BENCH_PINGS='$PINGS' is not a positive count"
for c in "$SIM_CONFIG" "$LS_CONFIG"; do
    [[ -r $c ]] || fail "scenario $c not readable"
done
mkdir -p "$OUT" || fail "cannot make $OUT"
work=$OUT/suite
rm -rf "$work"
mkdir -p "$work" || fail "cannot make $work"
load_start=$(cut -d' ' -f1-3 /proc/loadavg)
bench_t0=$(now_s)

# 1. ecbs-sim on the urban cycle.
say "ecbs-sim $SIM_CONFIG, $SIM_RUNS runs"
sim_ratios=()
sim_walls=()
sim_dur=
for i in $(seq 1 "$SIM_RUNS"); do
    t0=$(now_s)
    "$BIN/ecbs-sim" --config "$SIM_CONFIG" -q -t "$work/sim.csv" -j "$work/sim.json" >"$work/sim.log" 2>&1 ||
        fail "ecbs-sim run $i exited with status $?: $(grep -m1 'error' "$work/sim.log") (log: $work/sim.log)"
    t1=$(now_s)
    sim_dur=$(json_num "$work/sim.json" duration_s)
    [[ -n $sim_dur ]] || fail "no duration_s in $work/sim.json"
    w=$(sub "$t1" "$t0")
    sim_walls+=("$w")
    sim_ratios+=("$(div "$sim_dur" "$w")")
    say "  run $i: $sim_dur s simulated in $w s wall"
done
sim_ratio=$(median "${sim_ratios[@]}")
sim_wall=$(median "${sim_walls[@]}")
sim_ticks=$(($(wc -l <"$work/sim.csv") - 1))

# The same scenario as the lockstep run, in ecbs-sim: its trace must equal the
# lockstep one (reported, not judged: that is the demo's check).
"$BIN/ecbs-sim" --config "$LS_CONFIG" "${set_args[@]}" -q -t "$work/sim-ls.csv" -j "$work/sim-ls.json" \
    >"$work/sim-ls.log" 2>&1 ||
    fail "ecbs-sim on the lockstep scenario exited with status $?: $(grep -m1 'error' "$work/sim-ls.log") (log: $work/sim-ls.log)"

# 2 + 3. lockstep and the raw round trip, in one vcan run.
say "on vcan: $PINGS raw round trips, lockstep $LS_CONFIG ${LS_SET:+(--set $LS_SET)}, $PINGS round trips again"
vcan_t0=$(now_s)
ECBS_VCAN_TIMEOUT=${ECBS_VCAN_TIMEOUT:-600} vcan_scripts/vcan-run.sh -- tools/bench_suite/bench_suite.sh --vcan "$work" 2> >(tee "$work/vcan-run.err" >&2)
rc=$?
vcan_t1=$(now_s)
sleep 0.1 # let tee flush
[[ $rc -eq 0 && -r $work/vcan.env ]] || fail "the vcan run exited with status $rc"
vcan_way=$(sed -n 's/^vcan-run: \(native\|user-mode-linux [^ ]*\) .*/\1/p' "$work/vcan-run.err" | head -n1)
[[ -n $vcan_way ]] || vcan_way=unknown
# env_num KEY: a number from the vcan part's KEY=VALUE file (read, not sourced).
env_num() {
    local v
    v=$(sed -n "s/^$1=\([0-9.]*\)\$/\1/p" "$work/vcan.env" | head -n1)
    [[ -n $v ]] || fail "no $1 in $work/vcan.env"
    echo "$v"
}
ls_wall_s=$(env_num ls_wall_s) || exit 1
rtt_before_p50_us=$(env_num before_p50_us) || exit 1
rtt_before_p99_us=$(env_num before_p99_us) || exit 1
rtt_before_min_us=$(env_num before_min_us) || exit 1
rtt_after_p50_us=$(env_num after_p50_us) || exit 1
rtt_after_p99_us=$(env_num after_p99_us) || exit 1
rtt_after_min_us=$(env_num after_min_us) || exit 1
# The baseline: the mean of the two medians around the lockstep run.
rtt_p50_us=$(awk -v a="$rtt_before_p50_us" -v b="$rtt_after_p50_us" 'BEGIN { printf "%.1f", (a + b) / 2 }')

ls_dur=$(json_num "$work/lockstep.json" duration_s)
[[ -n $ls_dur ]] || fail "no duration_s in $work/lockstep.json"
ls_ticks=$(($(wc -l <"$work/lockstep.csv") - 1))
ticks_expected=$(awk -v d="$ls_dur" 'BEGIN { printf "%d", d / 0.01 + 0.5 }')
ls_ratio=$(div "$ls_dur" "$ls_wall_s")
tick_us=$(awk -v w="$ls_wall_s" -v n="$ls_ticks" 'BEGIN { printf "%.1f", w * 1e6 / n }')
tick_per_rtt=$(div "$tick_us" "$rtt_p50_us")
sim_tick_us=$(awk -v w="$sim_wall" -v n="$sim_ticks" 'BEGIN { printf "%.2f", w * 1e6 / n }')
ls_vs_sim=$(div "$tick_us" "$sim_tick_us")
if cmp -s "$work/lockstep.csv" "$work/sim-ls.csv"; then
    trace_same=true
else
    trace_same=false
fi
load_end=$(cut -d' ' -f1-3 /proc/loadavg)
total_s=$(sub "$(now_s)" "$bench_t0")
vcan_total_s=$(sub "$vcan_t1" "$vcan_t0")

{
    printf '{\n'
    printf '  "host": "%s", "nproc": %s, "loadavg_start": "%s", "loadavg_end": "%s",\n' \
        "$(uname -n)" "$(nproc)" "$load_start" "$load_end"
    printf '  "vcan": "%s", "vcan_run_wall_s": %.2f, "bench_wall_s": %.2f,\n' "$vcan_way" "$vcan_total_s" "$total_s"
    printf '  "sim": {"scenario": "%s", "runs": %d, "simulated_s": %s, "wall_s": [%s], "wall_median_s": %s,\n' \
        "$SIM_CONFIG" "$SIM_RUNS" "$sim_dur" "$(
            IFS=,
            echo "${sim_walls[*]}"
        )" "$sim_wall"
    printf '          "ticks": %d, "wall_per_tick_us": %s, "sim_s_per_wall_s": %s},\n' "$sim_ticks" "$sim_tick_us" "$sim_ratio"
    printf '  "lockstep": {"scenario": "%s", "set": "%s", "simulated_s": %s, "wall_s": %s, "ticks": %d,\n' \
        "$LS_CONFIG" "$LS_SET" "$ls_dur" "$ls_wall_s" "$ls_ticks"
    printf '          "ticks_from_duration": %d, "wall_per_tick_us": %s, "sim_s_per_wall_s": %s,\n' \
        "$ticks_expected" "$tick_us" "$ls_ratio"
    printf '          "trace_equals_sim": %s, "tick_vs_sim_tick": %s},\n' "$trace_same" "$ls_vs_sim"
    printf '  "round_trip": {"count_each": %d, "p50_us": %s,\n' "$PINGS" "$rtt_p50_us"
    printf '          "before": {"min_us": %s, "p50_us": %s, "p99_us": %s},\n' \
        "$rtt_before_min_us" "$rtt_before_p50_us" "$rtt_before_p99_us"
    printf '          "after": {"min_us": %s, "p50_us": %s, "p99_us": %s}},\n' \
        "$rtt_after_min_us" "$rtt_after_p50_us" "$rtt_after_p99_us"
    printf '  "tick_per_round_trip": %s\n' "$tick_per_rtt"
    printf '}\n'
} >"$OUT/suite.json" || fail "cannot write $OUT/suite.json"

row() { printf '  %-44s %14s  %s\n' "$1" "$2" "$3"; }
echo
echo "suite benchmark ($(nproc) cores, load $load_start at start, $load_end at end; vcan: $vcan_way)"
row "measure" "value" "baseline / note"
row "ecbs-sim $(basename "$SIM_CONFIG" .ini): simulated s per wall s" "$sim_ratio" \
    "x real time, median of $SIM_RUNS (${sim_dur} s simulated, ${sim_wall} s wall)"
row "ecbs-sim: wall per tick (us)" "$sim_tick_us" "$sim_ticks ticks"
row "lockstep vcan: simulated s per wall s" "$ls_ratio" "x real time ($ls_dur s simulated, $ls_wall_s s wall)"
row "lockstep vcan: wall per tick (us)" "$tick_us" "$ls_ticks ticks (duration / 0.01 s = $ticks_expected)"
row "raw round trip before: p50 / p99 (us)" "$rtt_before_p50_us / $rtt_before_p99_us" \
    "ecbs-bustest echo + ping, $PINGS round trips, min $rtt_before_min_us"
row "raw round trip after:  p50 / p99 (us)" "$rtt_after_p50_us / $rtt_after_p99_us" \
    "the same after the lockstep run, min $rtt_after_min_us"
row "lockstep tick / raw round trip p50" "$tick_per_rtt" "round trips per tick (p50: mean of before/after, $rtt_p50_us us)"
row "lockstep tick / ecbs-sim tick" "$ls_vs_sim" "cost of the real bus and 4 processes"
row "lockstep trace == ecbs-sim trace" "$trace_same" "$(basename "$LS_CONFIG" .ini) ${LS_SET}"
echo "  bench wall time ${total_s} s (vcan run ${vcan_total_s} s); $OUT/suite.json"
exit 0
