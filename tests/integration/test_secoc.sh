#!/usr/bin/env bash
# test_secoc.sh - the security profile ([bus] security = secoc) on vcan.
#
# Cases: (1) stop20 in lockstep with every program secured completes and its
# trace is byte-identical to ecbs-sim's with the profile on (same keys, a
# fresh freshness file each: both on trip 1), and to the unsecured
# ecbs-sim's (the profile changes nothing a node computes); every frame the
# EBC, GEN and BMS sent on vcan (their Acks aside) is byte for byte the
# frame they sent on ecbs-sim's bus, freshness and MAC included; on the bus
# every secured message is a CAN FD frame of its profile length (none in the
# classical format), each node sent its sync.
# (2) A second run (every program restarted: a new trip) also equals
# ecbs-sim; then the generator, started alone on trip 3, is given every
# frame recorded on the first run (canplayer): none is accepted (its exit
# log counts 0 authentic frames and the replayed syncs refused as an earlier
# trip). (3) Missing, world-readable and wrong-id key files: exit 2 with the
# file named, the key never in the message.
set -uo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
cd "$root" || exit 2
. tests/integration/lib.sh
IF=${ECBS_CANIF:?run me through vcan_scripts/vcan-run.sh}
BIN=${ECBS_BIN:-build/bin}
secoc_setup 3
cleanup_hook() { [[ -z $cd_pid ]] || kill "$cd_pid" 2>/dev/null; }
sec=("${SECOC_KEYS[@]}" --set "bus.freshness_dir=$tmp/fv")

"$BIN/ecbs-sim" -q -c tools/scenarios/stop20.ini -t "$tmp/plain.csv" >/dev/null 2>&1 || fail "ecbs-sim stop20"
secoc_sim stop20
cmp -s "$tmp/sim.csv" "$tmp/plain.csv" || fail "secured ecbs-sim's trace differs from the unsecured one"
echo "ok: secured ecbs-sim stop20: trace equal to the unsecured ecbs-sim's, $(grep -c '##' "$tmp/sim.log") CAN FD frames on its bus"


# (1) and (2): two secured lockstep runs, the first one recorded
for run in 1 2; do
    secoc_candump "$run" "$IF"
    tools/demo/run-scenario.sh "${sec[@]}" stop20 "$tmp/run$run" || fail "secured stop20 run $run did not complete"
    secoc_candump_done "$run" "$(wc -l <"$tmp/sim.log")" ||
        fail "run $run: candump logged $(wc -l <"$tmp/dump$run.log") frames of the $(wc -l <"$tmp/sim.log") on ecbs-sim's bus (load?)"
    cmp -s "$tmp/run$run/stop20.lockstep-vcan.csv" "$tmp/sim.csv" ||
        fail "run $run: the secured lockstep trace differs from the secured ecbs-sim's"
    echo "ok: run $run: secured lockstep stop20 ($(($(wc -l <"$tmp/sim.csv") - 1)) ticks) byte-identical to the secured ecbs-sim's"
done

# Run 1 and the secured ecbs-sim are both trip 1 of the same keys: the nodes' frames are the same bytes.
node_ids=$(awk '$1 == "BO_" && $NF ~ /^(EBC|GEN|BMS)$/ && $3 !~ /_Ack:$/ { printf "%s%03X", sep, $2; sep = "|" }' dbc/ecbs.dbc)
sync_ids=$(sed -n 's/^ *{"\(EBC\|GEN\|BMS\)", 0x\([0-9A-F]*\)u},.*/\2/p' build/gen/ecbs_secoc.c | tr '\n' '|')
[[ -n $node_ids && -n $sync_ids ]] || fail "no node messages or syncs found in the DBC and build/gen/ecbs_secoc.c"
for f in dump1 sim; do
    grep -E " (${sync_ids}${node_ids})##?[0-9A-F]" "$tmp/$f.log" | cut -d' ' -f3 >"$tmp/$f.nodes"
done
# (the daemons' frames at SIGTERM come after the run: ecbs-sim's bus has stopped by then)
n=$(wc -l <"$tmp/sim.nodes")
head -n "$n" "$tmp/dump1.nodes" | cmp -s - "$tmp/sim.nodes" ||
    fail "the nodes' frames on vcan differ from those on ecbs-sim's bus: $(head -n "$n" "$tmp/dump1.nodes" | diff - "$tmp/sim.nodes" | head -4)"
echo "ok: the $n frames of EBC, GEN and BMS (${sync_ids}${node_ids}) on vcan equal ecbs-sim's byte for byte, MACs included ($(($(wc -l <"$tmp/dump1.nodes") - n)) more at their stop)"
grep -q "trip = 2" "$tmp/fv/EBC.fv" || fail "EBC's freshness file after two starts: $(cat "$tmp/fv/EBC.fv")"
grep -q "peer EBC = 2" "$tmp/fv/GEN.fv" || fail "GEN did not persist the EBC's trip 2: $(cat "$tmp/fv/GEN.fv")"

# The bus of run 1: secured ids only as FD frames of their length; a sync from every node.
check_ids=$(sed -n 's/^ *{0x\([0-9A-F]*\)u, [0-9]*u, [0-9]*u, \([0-9]*\)u,.*/\1:\2/p' build/gen/ecbs_secoc.c | tr '\n' ' ')
[[ -n $check_ids ]] || fail "no secured messages in build/gen/ecbs_secoc.c"
for pair in $check_ids; do
    id=${pair%%:*} len=${pair##*:}
    fd=$(grep -c " $id##" "$tmp/dump1.log")
    classic=$(grep -c " $id#[0-9A-F]*\$" "$tmp/dump1.log")
    [[ $fd -gt 0 ]] || fail "0x$id: no CAN FD frame on the bus"
    [[ $classic -eq 0 ]] || fail "0x$id: $classic classical frames on the bus"
    bad=$(grep " $id##" "$tmp/dump1.log" | awk -v n=$((2 * len + 1)) '{ split($3, a, "##"); if (length(a[2]) != n) c++ } END { print c + 0 }')
    [[ $bad -eq 0 ]] || fail "0x$id: $bad FD frames not of length $len"
done
for id in 711 712 713 714; do
    grep -q " $id##" "$tmp/dump1.log" || fail "no sync 0x$id on the bus"
done
echo "ok: secured messages on the bus only as CAN FD of their profile length ($check_ids), every node's sync seen"

# (2) replay of the first run into a generator on its third trip
"$BIN/ecbs-gen" -i "$IF" --config tools/scenarios/stop20.ini "${sec[@]}" 2>"$tmp/gen3.err" &
gen=$!
sleep 0.5
canplayer -I "$tmp/dump1.log" "vcan0=$IF" || fail "canplayer"
sleep 0.3
kill -TERM "$gen"
wait "$gen" || fail "the generator exited $? after the replay: $(cat "$tmp/gen3.err")"
summary=$(grep 'security:' "$tmp/gen3.err" | tail -1)
[[ -n $summary ]] || fail "no security summary in the generator's log: $(cat "$tmp/gen3.err")"
[[ $summary == *" 0 authentic"* ]] || fail "replayed frames accepted: $summary"
refused=$(sed -n 's/.*syncs [0-9]* taken, \([0-9]*\) refused.*/\1/p' <<<"$summary")
[[ ${refused:-0} -gt 0 ]] || fail "the replayed syncs were not refused: $summary"
taken=$(sed -n 's/.*syncs \([0-9]*\) taken.*/\1/p' <<<"$summary")
[[ $taken -eq 0 ]] || fail "a replayed sync was taken: $summary"
echo "ok: $(grep -c '##' "$tmp/dump1.log") FD frames of trip 1 replayed into the generator on trip 3: none accepted ($summary)"

# (3) key files refused with exit 2
chk() { # chk WHAT EXPECTED-TEXT ARGS...
    local what=$1 want=$2 rc
    shift 2
    "$BIN/ecbs-ebc" -i "$IF" "$@" 2>"$tmp/k.err" >/dev/null
    rc=$?
    [[ $rc -eq 2 ]] || fail "$what: exit $rc, expected 2"
    grep -q "$want" "$tmp/k.err" || fail "$what: message: $(cat "$tmp/k.err")"
    grep -q "$(sed -n 's/^key = //p' "$tmp/keys/GEN.key")" "$tmp/k.err" && fail "$what: the key is in the message"
    echo "ok: $what: exit 2, $(grep -o 'error: .*' "$tmp/k.err")"
}
chk "wrong key id" "holds key id 3, the configuration expects 4" "${sec[@]}" --set bus.key_id=4
chmod 644 "$tmp/keys/EBC.key"
chk "world-readable key file" "EBC.key: mode 0644" "${sec[@]}"
rm -f "$tmp/keys/EBC.key"
chk "missing key file" "EBC.key: No such file" "${sec[@]}"
echo "PASS: security profile on $IF: lockstep equals ecbs-sim, earlier trip replayed and refused, key files checked"
