#!/usr/bin/env bash
# bench_realtime_secoc.sh - `make bench`: the real-time lever -> first
# EBC_BrakeCmd latency with the security profile off and on, as ratios.
#
# Two runs of tools/bench_suite/bench_realtime.sh back to back (its
# lever-latency machinery, the minimal node beside the suite, candump open),
# ECBS_BENCH_RT_SECURITY=off then secoc, each into its own directory under
# $OUT/secoc-realtime/. Reported: p50 and p99 of each, on / off, and each
# run's own lever / minimal-node ratio (the load of the moment divided out);
# the machine's load average before and after. Written to
# $OUT/secoc_realtime.json. Nothing is judged on time: the script fails only
# if a run fails. The settings of bench_realtime.sh (ECBS_BENCH_RT_CONFIG,
# ECBS_BENCH_RT_SET, ECBS_BENCH_RT_LOAD) apply to both runs.
set -uo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
cd "$root" || exit 2
OUT=${ECBS_BENCH_OUT:-build/bench}
prog=bench-secoc-realtime
# shellcheck source=tools/bench_suite/bench_lib.sh
. "$root/tools/bench_suite/bench_lib.sh"

load_start=$(cut -d' ' -f1-3 /proc/loadavg)
for sec in off secoc; do
    mkdir -p "$OUT/secoc-realtime/$sec" || fail "cannot make $OUT/secoc-realtime/$sec"
    ECBS_BENCH_RT_SECURITY=$sec ECBS_BENCH_SIM_RUNS=1 ECBS_BENCH_OUT=$OUT/secoc-realtime/$sec \
        tools/bench_suite/bench_realtime.sh >"$OUT/secoc-realtime/$sec.txt" 2>&1 ||
        fail "the real-time run with security $sec failed: $(tail -n 3 "$OUT/secoc-realtime/$sec.txt")"
done
load_end=$(cut -d' ' -f1-3 /proc/loadavg)

# lat SEC WHAT FIELD: a latency field of that run's JSON ("lever_to_brake_cmd_us" or "minimal_request_to_answer_us")
lat() { sed -n "s/.*\"$2\": {[^}]*\"$3\": \([0-9.]*\).*/\1/p" "$OUT/secoc-realtime/$1/realtime.json" | head -n1; }
for sec in off secoc; do
    for f in p50 p99; do
        declare "lever_${sec}_$f=$(lat $sec lever_to_brake_cmd_us $f)" "min_${sec}_$f=$(lat $sec minimal_request_to_answer_us $f)"
    done
done
[[ -n $lever_off_p50 && -n $lever_secoc_p50 ]] || fail "no lever latency in $OUT/secoc-realtime/*/realtime.json"
{
    printf '{"loadavg_start": "%s", "loadavg_end": "%s",\n' "$load_start" "$load_end"
    printf ' "lever_to_brake_cmd_us": {"off": {"p50": %s, "p99": %s}, "secoc": {"p50": %s, "p99": %s}},\n' \
        "$lever_off_p50" "$lever_off_p99" "$lever_secoc_p50" "$lever_secoc_p99"
    printf ' "minimal_request_to_answer_us": {"off": {"p50": %s, "p99": %s}, "secoc": {"p50": %s, "p99": %s}},\n' \
        "$min_off_p50" "$min_off_p99" "$min_secoc_p50" "$min_secoc_p99"
    printf ' "secoc_over_off": {"p50": %s, "p99": %s},\n' "$(div "$lever_secoc_p50" "$lever_off_p50")" \
        "$(div "$lever_secoc_p99" "$lever_off_p99")"
    printf ' "vs_minimal_node": {"off": {"p50": %s, "p99": %s}, "secoc": {"p50": %s, "p99": %s}}}\n' \
        "$(div "$lever_off_p50" "$min_off_p50")" "$(div "$lever_off_p99" "$min_off_p99")" \
        "$(div "$lever_secoc_p50" "$min_secoc_p50")" "$(div "$lever_secoc_p99" "$min_secoc_p99")"
} >"$OUT/secoc_realtime.json" || fail "cannot write $OUT/secoc_realtime.json"
echo "security profile in real time on vcan (load $load_start at start, $load_end at end): lever -> first EBC_BrakeCmd"
printf '  security off:   p50 %6s us  p99 %6s us  (minimal node p50 %s us, p99 %s us)\n' \
    "$lever_off_p50" "$lever_off_p99" "$min_off_p50" "$min_off_p99"
printf '  security secoc: p50 %6s us  p99 %6s us  (minimal node p50 %s us, p99 %s us)\n' \
    "$lever_secoc_p50" "$lever_secoc_p99" "$min_secoc_p50" "$min_secoc_p99"
echo "  on / off: p50 $(div "$lever_secoc_p50" "$lever_off_p50"), p99 $(div "$lever_secoc_p99" "$lever_off_p99");" \
    "over the minimal node of the same run: off $(div "$lever_off_p50" "$min_off_p50") / $(div "$lever_off_p99" "$min_off_p99")," \
    "on $(div "$lever_secoc_p50" "$min_secoc_p50") / $(div "$lever_secoc_p99" "$min_secoc_p99") (p50 / p99)"
echo "  $OUT/secoc_realtime.json"
