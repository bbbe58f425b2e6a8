#!/usr/bin/env bash
# check.sh BIN_DIR: the monitor-check step of `make test` (on the host, through
# tmux): ecbs-monitor replaying the lockstep log of stop40 (ecbs-sim --candump)
#   1. paused at 3.0 s and at 5.5 s of log time: its panes show what the
#      plant's trace holds for the tick shown (mon_trace_row() says which row);
#   2. the generator's frames cut from the log after 4.0 s, replayed at the
#      recorded pace from a pause at 4.0 s: the GEN pane says SILENT and its
#      messages LATE within one second.
# The same on a live vcan bus: tests/integration/test_bench_tools.sh.
set -uo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
. "$root/tools/monitor/tmux-lib.sh"
# shellcheck source=tools/bench/check-lib.sh
. "$root/tools/bench/check-lib.sh"
check_setup monitor-check "${1:-}"
command -v tmux >/dev/null || { echo "monitor-check: FAIL: tmux not installed (vcan_scripts/setup.sh)"; exit 1; }
S=ecbs-monitor-check-$$
trap 'tmux kill-session -t "$S" 2>/dev/null' EXIT

log=$out/stop40.log trace=$out/stop40.csv
"$bin/ecbs-sim" -q -c tools/scenarios/stop40.ini -t "$trace" --candump "$log" >/dev/null 2>&1 ||
    { echo "monitor-check: FAIL: ecbs-sim failed"; exit 1; }

# check_tick T: the panes paused at T s of log time against the trace's row for the tick shown
check_tick() {
    local T=$1 row tick scr=$out/screen.$1.txt
    mon_start "$S" "$bin/ecbs-monitor" -r "$log" --speed 0 --stop-at "$T"
    mon_wait "$S" '^PAUSED ' 5 || { die "t=$T: the monitor did not pause"; return; }
    sleep 0.3
    mon_screen "$S" >"$scr"
    mon_stop "$S"
    tick=$(mon_number "$(mon_value "$scr" 3 tick)")
    awk -v n="$tick" -v t="$T" 'BEGIN { exit !(n != "" && n >= t * 100 - 1.5 && n <= t * 100 + 0.5) }' ||
        { die "t=$T: the tick shown is '$tick'"; return; }
    row=$(mon_trace_row "$trace" "$tick")
    [[ -n $row ]] || { die "no trace row for tick $tick"; return; }
    if mon_matches_trace "$scr" "$trace" "$row"; then
        echo "monitor-check: t=$T s (tick $tick): mode, regen request, torque, bus V/A, power, SOC A/B, charge pack equal the trace"
    else
        die "t=$T s (tick $tick): $MON_MISMATCH"
    fi
}
check_tick 3.0
check_tick 5.5

# The generator stops sending at 4.0 s.
gen_ids=$(awk '$1 == "BO_" && $5 == "GEN" { printf "%s%03X", sep, $2; sep = "|" }' dbc/ecbs.dbc)
awk -F'[()# ]+' -v ids="^($gen_ids)\$" '!($2 > 4.0 && $4 ~ ids)' "$log" >"$out/gen-stops.log"
mon_start "$S" "$bin/ecbs-monitor" -r "$out/gen-stops.log" --speed 1 --stop-at 4.0 --refresh 50
if mon_wait "$S" 'PAUSED' 10; then
    mon_screen "$S" | grep -q 'GEN \[OK\]' || die "GEN is not OK at 4.0 s: $(mon_screen "$S" | sed -n 3p)"
    t0=$(date +%s.%N)
    mon_keys "$S" p
    if mon_wait "$S" 'GEN \[SILENT [0-9]+ ms\]' 3; then
        dt=$(awk -v a="$t0" -v b="$(date +%s.%N)" 'BEGIN { printf "%.2f", b - a }')
        mon_screen "$S" >"$out/screen.silent.txt"
        grep -q '^GEN_Status .* LATE$' "$out/screen.silent.txt" || die "GEN_Status is not marked LATE"
        grep -q '^EBC_BrakeCmd .* LATE$' "$out/screen.silent.txt" && die "EBC_BrakeCmd marked LATE"
        if awk -v d="$dt" 'BEGIN { exit !(d < 1.0) }'; then
            echo "monitor-check: the generator silent from 4.0 s of the log: GEN [SILENT] shown $dt s after the replay resumed"
        else
            die "GEN [SILENT] took $dt s (more than 1 s)"
        fi
    else
        die "GEN never shown SILENT: $(mon_screen "$S" | sed -n 3p)"
    fi
else
    die "the monitor did not pause at 4.0 s"
fi
mon_stop "$S"
check_end
