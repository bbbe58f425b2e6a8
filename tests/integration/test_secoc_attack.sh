#!/usr/bin/env bash
# test_secoc_attack.sh - a device without the key attacks a secured suite on
# vcan while it runs (lockstep, stop60 with 8 s of cruising before the stop
# and 8 s standing after it, [bus] security = secoc).
#
# Run 1 (trip 1, no attacker) is recorded with candump. Run 2 (trip 2) runs
# with ecbs-secoc-attack on the bus, paced on PLANT_Sync: three bursts of 8
# EBC_BrakeCmd frames, one every 10 ticks, the bursts 400 ticks apart (the
# third during the stop; an attacker that falls behind under load has the
# standing time to catch up):
# forged (another torque request, right CRC-8 and counter, random MAC), the
# frames of run 1 replayed, and genuine frames re-sent with their freshness
# raised by one and the old MAC. Cases: (1) both traces are byte-identical
# to ecbs-sim's with the profile on (the attack changes nothing the plant
# records); (2) every frame the generator sent in run 2 but its heartbeat
# decodes exactly as in run 1 (its commands, status and bus values never
# changed); (3) its heartbeat's RxErrorCount rose to the number of frames
# refused, from 0 in run 1; (4) its log and the plant's report each burst
# once when it begins and once when it ends, with the burst's count, never
# a line per frame; (5) ecbs-decode with the key marks every attacker frame
# in the log refused and every genuine one [MAC OK].
set -uo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
cd "$root" || exit 2
. tests/integration/lib.sh
IF=${ECBS_CANIF:?run me through vcan_scripts/vcan-run.sh}
BIN=${ECBS_BIN:-build/bin}
S=stop60
long=(--set scenario.hold_s=8)
BURSTS=3 BURST=8
att=
secoc_setup 5
cleanup_hook() {
    [[ -z $cd_pid ]] || kill "$cd_pid" 2>/dev/null
    [[ -z $att ]] || kill "$att" 2>/dev/null
}
secoc_sim "$S" "${long[@]}"


# What the checks read, and only that, is recorded (a full log of the bus loses frames under load): the
# generator's messages but its Ack, EBC_BrakeCmd, and the EBC's sync (ecbs-decode --key needs it).
gen_ids=$(awk '$1 == "BO_" && $NF == "GEN" && $3 !~ /_(Heartbeat|Ack):$/ { printf "%s%03X", sep, $2; sep = "|" }' dbc/ecbs.dbc)
hb_id=$(awk '$1 == "BO_" && $3 == "GEN_Heartbeat:" { printf "%03X", $2 }' dbc/ecbs.dbc)
cmd_id=$(awk '$1 == "BO_" && $3 == "EBC_BrakeCmd:" { printf "%03X", $2 }' dbc/ecbs.dbc)
ebc_sync=$(sed -n 's/^ *{"EBC", 0x\([0-9A-F]*\)u},.*/\1/p' build/gen/ecbs_secoc.c)
[[ -n $gen_ids && -n $hb_id && -n $cmd_id && -n $ebc_sync ]] || fail "ids not found in dbc/ecbs.dbc and build/gen/ecbs_secoc.c"
rec_ids="$gen_ids|$hb_id|$cmd_id|$ebc_sync"
filters=$(tr '|' '\n' <<<"$rec_ids" | sed 's/$/:7FF/' | paste -sd, -)
expect=$(grep -cE " ($rec_ids)##?[0-9A-F]" "$tmp/sim.log")

for run in 1 2; do
    secoc_candump "$run" "$IF,$filters"
    if [[ $run -eq 2 ]]; then
        "$BIN/ecbs-secoc-attack" -i "$IF" --replay "$tmp/dump1.log" --start 100 --burst $BURST --every 10 \
            --gap 400 >"$tmp/attack.out" 2>&1 &
        att=$!
    fi
    sleep 0.5
    tools/demo/run-scenario.sh "${long[@]}" "${SECOC_KEYS[@]}" --set "bus.freshness_dir=$tmp/fv" "$S" "$tmp/run$run" ||
        fail "run $run: secured $S did not complete: $(tail -5 "$tmp/run$run/$S.lockstep-vcan.log")"
    if [[ $run -eq 2 ]]; then
        wait "$att" || fail "the attacker exited $?: $(cat "$tmp/attack.out")"
        att=
    fi
    # every frame of the secured ecbs-sim's bus, and the attacker's
    n=$((expect + (run - 1) * BURSTS * BURST))
    secoc_candump_done "$run" $n || fail "candump logged $(wc -l <"$tmp/dump$run.log") frames of the $n the run sent at least (load?)"
    cmp -s "$tmp/run$run/$S.lockstep-vcan.csv" "$tmp/sim.csv" ||
        fail "run $run: the secured lockstep trace differs from the secured ecbs-sim's"
done
echo "attacker: $(cat "$tmp/attack.out")"
read -r forged replayed fresher <<<"$(sed -n 's/.*: \([0-9]*\) forged, \([0-9]*\) replayed, \([0-9]*\) re-freshened.*/\1 \2 \3/p' "$tmp/attack.out")"
total=$((forged + replayed + fresher))
[[ $forged -eq $BURST && $replayed -eq $BURST && $fresher -eq $BURST ]] || fail "the attacker sent $forged/$replayed/$fresher frames, not $BURST of each"
echo "ok: (1) traces of run 1 and of run 2 (under attack) byte-identical to the secured ecbs-sim's ($(($(wc -l <"$tmp/sim.csv") - 1)) ticks)"

# (2) the generator's frames (its DBC messages but the heartbeat and the lockstep Ack), decoded
for run in 1 2; do
    grep -E " ($gen_ids)##?[0-9A-F]" "$tmp/dump$run.log" | "$BIN/ecbs-decode" --no-e2e dbc/ecbs.dbc |
        cut -d' ' -f3- >"$tmp/gen$run.txt"
done
[[ -s $tmp/gen1.txt ]] || fail "no generator frames in run 1's log"
cmp -s "$tmp/gen1.txt" "$tmp/gen2.txt" || fail "the generator's frames changed under attack: $(diff "$tmp/gen1.txt" "$tmp/gen2.txt" | head -5)"
echo "ok: (2) the generator's $(wc -l <"$tmp/gen1.txt") frames ($gen_ids) decode the same with and without the attack"

# (3) its heartbeat counts the refused frames
rxerr() { grep " $hb_id#" "$1" | tail -1 | "$BIN/ecbs-decode" --no-e2e dbc/ecbs.dbc | sed -n 's/.*RxErrorCount=\([0-9]*\).*/\1/p'; }
e1=$(rxerr "$tmp/dump1.log") e2=$(rxerr "$tmp/dump2.log")
[[ $e1 == 0 ]] || fail "run 1: GEN_Heartbeat RxErrorCount '$e1', expected 0"
[[ $e2 == "$total" ]] || fail "run 2: GEN_Heartbeat RxErrorCount '$e2', expected the $total refused frames"
echo "ok: (3) GEN_Heartbeat RxErrorCount 0 without the attack, $e2 after it"

# (4) once per burst in the generator's and the plant's logs
for who in gen plant; do
    log=$tmp/run2/$S.lockstep-vcan.log
    lines=$(grep -c "^$who: .*security:" "$log")
    begins=$(grep -c "^$who: .*security: frames refused .* a burst begins" "$log")
    ends=$(grep "^$who: .*security: burst of" "$log" | sed -n 's/.*burst of \([0-9]*\) refused frames ended (\([0-9]*\) in all).*/\1:\2/p' | tr '\n' ' ')
    [[ $begins -eq $BURSTS ]] || fail "$who: $begins burst starts logged, expected $BURSTS: $(grep "^$who: .*security" "$log")"
    [[ $ends == "$BURST:$BURST $BURST:$((2 * BURST)) $BURST:$total " ]] ||
        fail "$who: burst ends logged '$ends', expected $BURSTS bursts of $BURST"
    [[ $lines -eq $((2 * BURSTS)) ]] || fail "$who: $lines security log lines for $total refused frames"
    echo "ok: (4) $who: $total refused frames, $lines log lines (each burst's start, and its end with its count)"
done

# (5) the decoder with the key: the attacker's frames refused, every genuine one OK
"$BIN/ecbs-decode" --key "$tmp/keys/GEN.key" dbc/ecbs.dbc "$tmp/dump2.log" | grep " $cmd_id \[" >"$tmp/cmd2.txt"
ok=$(grep -c '\[MAC OK\]' "$tmp/cmd2.txt")
bad=$(grep -c '\[MAC [A-Z_]*\]' "$tmp/cmd2.txt")
genuine=$(grep -c " $cmd_id##" "$tmp/dump1.log")
[[ $ok -eq $genuine && $((bad - ok)) -eq $total ]] ||
    fail "ecbs-decode --key: $ok frames [MAC OK] (run 1 had $genuine), $((bad - ok)) refused (the attacker sent $total)"
echo "ok: (5) ecbs-decode --key: $ok EBC_BrakeCmd [MAC OK], $((bad - ok)) refused ($(grep -o '\[MAC [A-Z_]*\]' "$tmp/cmd2.txt" | grep -v OK | sort | uniq -c | tr -s ' ' | tr '\n' ',' | sed 's/,$//'))"
echo "PASS: forged, replayed and re-freshened EBC_BrakeCmd on $IF: nothing a node sends or the plant records changed; counted, logged once per burst"
