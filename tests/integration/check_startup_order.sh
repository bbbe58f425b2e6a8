#!/usr/bin/env bash
# check_startup_order.sh - the suite starts in real time without a fault
# whatever the order its four programs start in, as long as they all start
# within the nodes' start-up grace (startup_grace_ms of [ebc], [generator] and
# [bms], 2000 ms by default from each node's first step: an input never
# received yet is not a fault before it; common/startup_grace.h).
#
# For a few orders of ecbs-ebc, ecbs-gen, ecbs-bms and ecbs-plant (the
# plant first, last, and two mixed), each program launched 200 ms after the
# one before on a fixed schedule (the last 600 ms after the first: a slow
# launch does not push the later ones back), a real-time stop20 on vcan with
# candump recording; then:
#   - no row of the plant's trace has a fault (its faults column is the
#     EBC's fault code, GEN's fault bits and the BMS's code, from their
#     heartbeats), from the first row on;
#   - the EBC latched no fault, GEN and the BMS logged no fault event.
# Counts, not times: a start-up fault is a fault whatever the load. Each run
# also says how far apart the four programs came up on the bus (first
# heartbeat of each, from the candump log): that spread, launch spread plus
# each program's own start-up time, is what the grace has to cover, and a
# failure says when it did not, and which sender was silent longest once all
# four were up (a fault after start-up that the grace cannot explain: load).
#
# Not a test_*.sh of `make test`: a fault here can be the host's load (under
# User-Mode Linux at load 6 to 9 senders went silent 40 to 200 ms after
# start-up, docs/REALTIME.md, "Start-up in any order"), so it is a benchmark:
# the bench-startup step of `make bench` runs it at the targets' condition
# and counts the orders that started clean (tools/bench_suite/bench_startup.sh,
# from the line "start orders: N tried, M started clean"). By hand:
#   vcan_scripts/vcan-run.sh tests/integration/check_startup_order.sh
set -uo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
cd "$root" || exit 2
. "$root/tests/integration/lib.sh"
DEC=${ECBS_DECODE:-${ECBS_BIN:-build/bin}/ecbs-decode}
rt_setup "$DEC"
need_tools candump
GAP_us=200000
# The smallest grace of the three nodes, from their own --dump-config (what they run with).
grace_ms=$(for n in ebc gen bms; do "$BIN/ecbs-$n" --config "$cfg" --dump-config; done |
    sed -n 's/^\[[a-z]*\] startup_grace_ms = \([0-9.]*\).*/\1/p' | sort -g | head -n1)
[[ -n $grace_ms ]] || die "no startup_grace_ms in the nodes' --dump-config"

# now_us: the wall clock in microseconds (bash's EPOCHREALTIME)
now_us() { echo "${EPOCHREALTIME/./}"; }

# bus_up_spread DUMP: "SPREAD_ms FIRST LAST", how far apart the four programs' first heartbeats came
bus_up_spread() {
    "$DEC" --no-e2e dbc/ecbs.dbc "$1" 2>/dev/null | awk '
        { name = $5; sub(/:$/, "", name) }
        name ~ /^(EBC|GEN|BMS|PLANT)_Heartbeat$/ && !(name in t) { t[name] = substr($1, 2, length($1) - 2) + 0 }
        END {
            n = 0
            for (k in t) { if (!n++ || t[k] < lo) { lo = t[k]; first = k } if (t[k] >= hi) { hi = t[k]; last = k } }
            if (n < 4) print "? only-" n "-of-4-heartbeats"
            else printf "%.0f %s %s\n", (hi - lo) * 1000, first, last
        }'
}

# longest_silence DUMP: "NAME GAP_ms T_s", the 10 ms message (the DBC's fast cyclic ones: a mean period under
# 20 ms) with the longest gap once all four programs were up, T_s after the last of them came up
longest_silence() {
    "$DEC" --no-e2e dbc/ecbs.dbc "$1" 2>/dev/null | awk '
        { t = substr($1, 2, length($1) - 2) + 0; name = $5; sub(/:$/, "", name) }
        name ~ /^(EBC|GEN|BMS|PLANT)_Heartbeat$/ && !(name in up) { up[name] = t; if (++n == 4) all = t }
        n == 4 {
            if (name in last && t - last[name] > gap[name]) { gap[name] = t - last[name]; at[name] = t - all }
            if (!(name in from)) from[name] = t
            last[name] = t; cnt[name]++
        }
        END {
            for (k in gap)
                if (cnt[k] > 1 && (last[k] - from[k]) / (cnt[k] - 1) < 0.02 && gap[k] > g) { g = gap[k]; w = k; a = at[k] }
            printf "%s %.0f %.2f\n", (w == "" ? "-" : w), g * 1000, a
        }'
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

runs=0 clean=0
for order in "plant ebc gen bms" "ebc gen bms plant" "bms plant gen ebc" "gen ebc plant bms"; do
    run=run$((runs += 1))
    mkdir -p "$tmp/$run"
    plant_pid=
    candump -ta "$IF" >"$tmp/$run/bus.dump" 2>"$tmp/$run/candump.err" &
    dump_pid=$!
    sleep 0.2 # candump listening before the first frame
    t0=$(now_us)
    k=0
    for p in $order; do
        # launch k at t0 + k * GAP_us, whatever the launches before it took
        wait_us=$((t0 + k * GAP_us - $(now_us)))
        ((wait_us > 0)) && sleep "$(printf '%d.%06d' $((wait_us / 1000000)) $((wait_us % 1000000)))"
        k=$((k + 1))
        rt_start "$p" "$tmp/$run"
    done
    launch_ms=$((($(now_us) - t0) / 1000))
    rt_finish "$run ($order)"
    kill -TERM "$dump_pid"
    wait "$dump_pid" 2>/dev/null
    read -r spread_ms first_up last_up <<<"$(bus_up_spread "$tmp/$run/bus.dump")"
    [[ $spread_ms =~ ^[0-9]+$ ]] || die "$run ($order): the bus log has $first_up (candump: $(head -c 200 "$tmp/$run/candump.err"))"
    up="launched within $launch_ms ms, up on the bus within $spread_ms ms ($first_up first, $last_up last)"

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
    if ((ok)); then
        clean=$((clean + 1))
        echo "ok: $run: started $order, $((GAP_us / 1000)) ms apart, $up: $rows trace rows, none with a fault; EBC, GEN, BMS no faults"
    else
        over=$(awk -v s="$spread_ms" -v g="$grace_ms" 'BEGIN { print (s >= g ? "more than" : "within") }')
        read -r quiet_name quiet_ms quiet_at <<<"$(longest_silence "$tmp/$run/bus.dump")"
        echo "     $run: $up: $over the ${grace_ms} ms start-up grace;" \
            "once all were up, $quiet_name silent $quiet_ms ms at $quiet_at s"
    fi
done
# the line tools/bench_suite/bench_startup.sh reads
echo "start orders: $runs tried, $clean started clean"
((failed == 0)) || die "real-time start-up: $failed failed checks over $runs start orders"
echo "PASS: real-time start-up: $runs start orders within the start-up grace, no fault"
