#!/usr/bin/env bash
# check_startup_order.sh - the suite starts in real time without a fault
# whatever the order its four programs start in, as long as they all start
# within the nodes' start-up grace (startup_grace_ms, 1000 ms by default:
# an input never received yet is not a fault before it).
#
# For a few orders of ecbs-ebc, ecbs-gen, ecbs-bms and ecbs-plant (the
# plant first, last, and two mixed), each program 200 ms after the one before
# (the last 600 ms after the first), a real-time stop20 on vcan; then:
#   - no row of the plant's trace has a fault (its faults column is the
#     EBC's fault code, GEN's fault bits and the BMS's code, from their
#     heartbeats), from the first row on;
#   - the EBC latched no fault, GEN and the BMS logged no fault event.
# Counts, not times: a start-up fault is a fault whatever the load.
#
# Not a test_*.sh of `make test` yet: it fails today (docs/REALTIME.md,
# "Start-up in any order": GEN and the BMS have no start-up grace). Run it by
# hand: vcan_scripts/vcan-run.sh tests/integration/check_startup_order.sh
set -uo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
cd "$root" || exit 2
. "$root/tests/integration/lib.sh"
IF=${ECBS_CANIF:?run me through vcan_scripts/vcan-run.sh}
BIN=${ECBS_BIN:-build/bin}
need_built "$BIN/ecbs-ebc" "$BIN/ecbs-gen" "$BIN/ecbs-bms" "$BIN/ecbs-plant"
tmp_setup
FAIL_TAIL_FILES=('*.log')
cfg=tools/scenarios/stop20.ini
GAP_S=0.2

# start NAME RUN: start one program of run RUN in the background (its pid in pids, the plant's in plant_pid)
start() {
    local d=$tmp/$2
    case $1 in
    ebc) "$BIN/ecbs-ebc" --config "$cfg" -i "$IF" >"$d/ebc.log" 2>&1 & ;;
    gen) "$BIN/ecbs-gen" --config "$cfg" -i "$IF" >"$d/gen.log" 2>&1 & ;;
    bms) "$BIN/ecbs-bms" --config "$cfg" -i "$IF" --state-file "$d/bms.state" >"$d/bms.log" 2>&1 & ;;
    plant)
        "$BIN/ecbs-plant" --config "$cfg" -i "$IF" -q -t "$d/rt.csv" -j "$d/rt.json" -m realtime-vcan \
            >"$d/plant.log" 2>&1 &
        plant_pid=$!
        return
        ;;
    esac
    pids+=($!)
}

# field FILE SED: the last number the sed expression prints from FILE (empty if none)
field() { sed -n "$2" "$1" | tail -n1; }

# check OK MSG: count a failed check of this run and go on to the next order (all orders are reported)
failed=0
check() {
    (($1)) && return 0
    echo "FAIL: $2"
    failed=$((failed + 1))
    return 1
}

runs=0
for order in "plant ebc gen bms" "ebc gen bms plant" "bms plant gen ebc" "gen ebc plant bms"; do
    run=run$((runs += 1))
    mkdir -p "$tmp/$run"
    plant_pid=
    first=1
    for p in $order; do
        ((first)) || sleep "$GAP_S"
        first=0
        start "$p" "$run"
    done
    wait "$plant_pid" || die "$run ($order): ecbs-plant exited with status $?"
    for p in "${pids[@]}"; do kill -TERM "$p"; done
    for p in "${pids[@]}"; do wait "$p" || die "$run ($order): a daemon exited with status $? after SIGTERM"; done
    pids=()

    d=$tmp/$run
    rows=$(($(wc -l <"$d/rt.csv") - 1))
    ((rows > 100)) || die "$run ($order): $rows trace rows (a stop20 run has hundreds)"
    bad=$(awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == "faults") c = i; next }
        c && $c != 0 { if (!n++) first = $1 " s: " $c } END { print n + 0, (c ? "" : "no-faults-column"), first }' "$d/rt.csv")
    ebc_faults=$(field "$d/ebc.log" 's/.*EBC: .* \([0-9]*\) faults.*/\1/p')
    gen_faults=$(field "$d/gen.log" 's/.*stopping: .* \([0-9]*\) fault events.*/\1/p')
    bms_faults=$(field "$d/bms.log" 's/.*stopping: .* \([0-9]*\) fault events.*/\1/p')
    ok=1
    check "$([[ $bad == "0 "* && $bad != *no-faults-column* ]] && echo 1 || echo 0)" \
        "$run ($order): trace rows with a fault: $bad (count, then the first: time and faults column)" || ok=0
    check "$([[ $ebc_faults == 0 ]] && echo 1 || echo 0)" \
        "$run ($order): the EBC latched '${ebc_faults:-?}' faults (none expected)" || ok=0
    check "$([[ $gen_faults == 0 ]] && echo 1 || echo 0)" \
        "$run ($order): GEN logged '${gen_faults:-?}' fault events (none expected)" || ok=0
    check "$([[ $bms_faults == 0 ]] && echo 1 || echo 0)" \
        "$run ($order): the BMS logged '${bms_faults:-?}' fault events (none expected)" || ok=0
    ((ok)) && echo "ok: $run: started $order, ${GAP_S} s apart: $rows trace rows, none with a fault; EBC, GEN, BMS no faults"
done
((failed == 0)) || die "real-time start-up: $failed failed checks over $runs start orders"
echo "PASS: real-time start-up: $runs start orders within the start-up grace, no fault"
