#!/usr/bin/env bash
# bench_startup.sh: the start-up order part of `make bench` (docs/BENCH.md,
# "Start-up in any order").
#
# One vcan run (vcan_scripts/vcan-run.sh: native or User-Mode Linux) of
# tests/integration/check_startup_order.sh: the four programs started in four
# orders, 200 ms apart, each order a real-time stop20 with candump recording,
# and an order is clean when nothing faulted (no trace row with a fault, no
# EBC fault latched, no GEN or BMS fault event). With ECBS_BENCH_RT_LOAD=build
# a `nice -n 19 make -j1` of this tree loops on the host during the run, as in
# bench_realtime.sh: the targets' condition.
#
# A start order with a fault is a result (counted), not a failure: the script
# fails only if the check did not run to its end (no "start orders:" line).
# Writes build/bench/startup.json; the check's output in build/bench/startup/.
#
# Environment (defaults in brackets):
#   ECBS_BIN              programs [build/bin]
#   ECBS_BENCH_OUT        output directory [build/bench]
#   ECBS_BENCH_RT_LOAD    none, or build: the niced build looping beside the run [none]
set -uo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
cd "$root" || exit 2

BIN=${ECBS_BIN:-build/bin}
OUT=${ECBS_BENCH_OUT:-build/bench}
RT_LOAD=${ECBS_BENCH_RT_LOAD:-none}

prog=bench-startup
# shellcheck source=tools/bench_suite/bench_lib.sh
. "$root/tools/bench_suite/bench_lib.sh"

if [[ ${1:-} == -h || ${1:-} == --help ]]; then
    echo "usage: tools/bench_suite/${0##*/}   (no arguments; settings in the environment: see the script's header)"
    exit 0
fi
[[ $# -eq 0 ]] || {
    echo "usage: tools/bench_suite/${0##*/}   (settings: see the header)" >&2
    exit 2
}
for p in ecbs-plant ecbs-ebc ecbs-gen ecbs-bms ecbs-decode; do
    [[ -x $BIN/$p ]] || fail "$BIN/$p not built (run: make all)"
done
command -v candump >/dev/null || fail "candump not installed (can-utils: vcan_scripts/setup.sh)"
extra_load_check "$RT_LOAD"
work=$OUT/startup
rm -rf "$work"
mkdir -p "$work" || fail "cannot make $work"
load_start=$(cut -d' ' -f1-3 /proc/loadavg)

extra_load_start "$RT_LOAD" "$work/load-build"
say "on vcan: tests/integration/check_startup_order.sh, candump open, extra load: $RT_LOAD"
env $(guest_placement "$RT_LOAD" 0) ECBS_BIN=$BIN vcan_scripts/vcan-run.sh -- tests/integration/check_startup_order.sh >"$work/check.out" 2>"$work/vcan-run.err"
rc=$?
extra_load_stop
load_end=$(cut -d' ' -f1-3 /proc/loadavg)

read -r tried clean < <(sed -n 's/^start orders: \([0-9]*\) tried, \([0-9]*\) started clean$/\1 \2/p' "$work/check.out")
[[ -n ${tried:-} && -n ${clean:-} ]] ||
    fail "the start-up check did not finish (status $rc; $work/check.out: $(tail -n 3 "$work/check.out" | tr '\n' ' '))"
vcan_way=$(sed -n 's/^vcan-run: \(native\|user-mode-linux [^ ]*\) .*/\1/p' "$work/vcan-run.err" | head -n1)

# per order: "runN ORDER|clean|SPREAD" from the check's ok: / FAIL: lines
orders=$(awk '
    /^ok: run[0-9]+: started / { r = $2; sub(/:$/, "", r); o = $0; sub(/^ok: run[0-9]+: started /, "", o); sub(/, [0-9]+ ms apart.*/, "", o)
        s = $0; sub(/.*up on the bus within /, "", s); sub(/ ms.*/, "", s); print r "|" o "|clean|" s }
    /^FAIL: run[0-9]+ \(/ { r = $2; if (r in seen) next; seen[r] = 1; o = $0; sub(/^FAIL: run[0-9]+ \(/, "", o); sub(/\).*/, "", o)
        first[r] = o }
    /^     run[0-9]+: / { r = $1; sub(/:$/, "", r); s = $0; sub(/.*up on the bus within /, "", s); sub(/ ms.*/, "", s)
        print r "|" first[r] "|fault|" s }
' "$work/check.out" | sort)

{
    printf '{\n  "host": "%s", "nproc": %s, "loadavg_start": "%s", "loadavg_end": "%s", "vcan": "%s",\n' \
        "$(uname -n)" "$(nproc)" "$load_start" "$load_end" "${vcan_way:-unknown}"
    printf '  "load": "%s", "candump": true, "orders_tried": %s, "orders_clean": %s,\n  "orders": [' \
        "$RT_LOAD" "$tried" "$clean"
    sep=
    while IFS='|' read -r run order result spread; do
        [[ -n $run ]] || continue
        printf '%s\n    {"run": "%s", "order": "%s", "result": "%s", "up_spread_ms": %s}' "$sep" "$run" "$order" \
            "$result" "${spread:-null}"
        sep=,
    done <<<"$orders"
    printf '\n  ]\n}\n'
} >"$OUT/startup.json" || fail "cannot write $OUT/startup.json"

echo
echo "start-up order benchmark ($(nproc) cores, load $load_start at start, $load_end at end; vcan: ${vcan_way:-unknown}; extra load: $RT_LOAD; candump open)"
printf '  %-6s %-20s %-6s %s\n' run order result "up on the bus within (ms)"
while IFS='|' read -r run order result spread; do
    [[ -n $run ]] && printf '  %-6s %-20s %-6s %s\n' "$run" "$order" "$result" "$spread"
done <<<"$orders"
echo "  start orders: $tried tried, $clean started clean"
grep -E '^(FAIL|     run)' "$work/check.out" | sed 's/^/  /'
echo "  $OUT/startup.json"
exit 0
