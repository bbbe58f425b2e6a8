#!/usr/bin/env bash
# test_bms_daemon.sh - the real ecbs-bms daemon in lockstep on vcan, with this
# script playing the plant: PLANT_PackSense for both packs (E2E, CRC-8 computed
# by lib.sh), PLANT_Solar and PLANT_Sync(Tick = n) each tick, then the EBC's
# EBC_Ack(n), on which the BMS steps in lockstep. The pack switches
# follow the BMS's own BMS_PackSwitchCmd (read back from a candump of 0x0B1),
# so the break-before-make sequence closes for real. Packs of 1 Ah make SOC
# move visibly; the state file is written every 500 ms (50 ticks).
#
# Runs and checks:
#   1  no state file: warning naming it; both packs rest 500 ms, SOC from OCV
#      (A 76.76 V = 20 x 3.838 V -> 50 %, B 80.52 V = 20 x 4.026 V -> 80 %);
#      the fuller B discharges, A charges; B then carries 30 A and A takes
#      10 A of solar; kill -9 after tick 180.
#   2  restart on the same state file and its journal: the state file holds a value within one
#      interval's charge (30 A x 0.5 s = 4.17 mAh = 0.42 % of 1 Ah) of the SOC at the kill; the journal,
#      written whenever SOC moved 0.002 % (every tick at 30 A on 1 Ah), is newer: "state restored from
#      ...journal", and SOC continues from the SOC at the kill (within the last status's age), nowhere near
#      the OCV value; solar counted separately (regen 0); SIGTERM -> exit 0 and a final write matching the
#      last reported SOC.
#   3  a corrupt state file, previous copy and journal (one digit changed): the warnings name the file,
#      "checksum" and the journal, the daemon survives, initialises from OCV (B 80 % again),
#      runs and acks.
#   4  real time (no --lockstep) with no plant: BMS_Limits at about 100 /s, all
#      zero, heartbeat INIT, then FAULT/BOTH_PACKS once SENSE latches (the start-up grace, 2 s, and the
#      sense debounce after it: a plant that never comes is detected); SIGTERM exits 0 and, as no SOC was
#      ever known (no state file, no sensing), writes no state file.
#   plus: a cross-parameter configuration error exits 2 naming the key; every
#   BMS frame passes the decoder's E2E check.
set -uo pipefail
IF=${ECBS_CANIF:?run through vcan_scripts/vcan-run.sh (ECBS_CANIF not set)}
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
BMS=${ECBS_BMS:-$root/build/bin/ecbs-bms}
DEC=${ECBS_DECODE:-$root/build/bin/ecbs-decode}
DBC=$root/dbc/ecbs.dbc
# shellcheck source=tests/integration/lib.sh
. "$root/tests/integration/lib.sh"
tmp_setup
STATE=$tmp/bms.state
FAIL_TAIL_LINES=20 FAIL_TAIL_FILES=('*.err')
need_built "$BMS" "$DEC"
need_tools canplayer candump jq awk

# ---- configuration error: exit 2, message names the key ---------------------
"$BMS" -i "$IF" --set bms.a_uv_V=90 2>"$tmp/cfg.err"
rc=$?
[[ $rc -eq 2 ]] || fail "a_uv_V above a_ov_V gave exit $rc, expected 2"
grep -q "a_uv_V" "$tmp/cfg.err" || fail "the configuration error does not name a_uv_V: $(cat "$tmp/cfg.err")"
echo "ok: configuration error -> exit 2: $(cat "$tmp/cfg.err")"

# ---- E2E encoder (tests/integration/lib.sh): the catalogue check value, then a golden frame
crc8_selfcheck
# Golden PLANT_PackSense (tests/unit/test_bms_io.c): pack A, counter 0, 76.80 V, -25 A, 25 degC, DISCHARGE_BUS.
e2e_frame 0x130 0x130 7 $((7680 << 16 | (-500 & 0x7FFF) << 30 | 130 << 45 | 1 << 54))
[[ $FRAME == "130#BD00001E835F50" ]] || fail "encoder self-check: golden PLANT_PackSense is $FRAME"

# ---- the plant side ---------------------------------------------------------
c_sense=0 c_sync=0
# Frames are queued per block of ticks and sent with one canplayer run (a process per frame is slow
# under User-Mode Linux); the BMS reads them in bus order, so lockstep sees the same thing either way.
BLOCK=
send() { BLOCK+="(0.000000) $IF $FRAME"$'\n'; }
flush() {
    printf '%s' "$BLOCK" >"$tmp/block.log"
    BLOCK=
    canplayer -t -g 1 -I "$tmp/block.log" || fail "canplayer failed"
}
# PLANT_PackSense: Pack 12|2, Voltage 16|14 (0.01 V), Current 30|15 signed (0.05 A), Temperature 45|9
# (0.5 degC, -40), SwitchFeedback 54|2. Args: PACK VOLT_RAW CURRENT_RAW FB (25 degC = raw 130).
send_sense() {
    e2e_frame 0x130 0x130 7 $((c_sense << 8 | $1 << 12 | $2 << 16 | ($3 & 0x7FFF) << 30 | 130 << 45 | $4 << 54))
    next c_sense
    send
}
# PLANT_Solar (plain): SolarCurrent 0|11 (0.01 A), SolarVoltage 11|14 (0.01 V), MpptState 25|2
send_solar() {
    plain_frame 0x140 4 $(($1 | 7676 << 11 | 1 << 25))
    send
}
send_sync() {
    e2e_frame 0x010 0x010 7 $((c_sync << 8 | 10 << 16 | $1 << 24))
    next c_sync
    send
}
# EBC_Ack (plain): Tick 0|32. In lockstep the BMS steps on the EBC's Ack of the tick (the chain
# Sync -> EBC -> BMS -> GEN), so this script plays the EBC's Ack too.
send_ebc_ack() {
    plain_frame 0x6F1 4 "$1"
    send
}
# The pack switches follow the last BMS_PackSwitchCmd seen (byte 1: A at bits 4..5, B at 6..7).
FB_A=0 FB_B=0
read_switches() {
    local line d
    line=$(tail -n 1 "$tmp/sw.log" 2>/dev/null)
    FB_A=0 FB_B=0
    [[ $line =~ 0B1#([0-9A-F]{4}) ]] || return 0
    d=$((16#${BASH_REMATCH[1]:2:2}))
    FB_A=$(((d >> 4) & 3)) FB_B=$(((d >> 6) & 3))
}
VA=7676 VB=8052 # 76.76 V (50 % OCV), 80.52 V (80 % OCV)
# tick N LOAD: one tick of the plant. LOAD 1: 30 A out of the pack on the discharge bus, 10 A of solar
# into the pack on the charge bus.
tick() {
    local n=$1 load=$2 ia=0 ib=0 solar=0
    if ((load)); then
        solar=1000
        ((FB_A == 1)) && ia=-600
        ((FB_B == 1)) && ib=-600
        ((FB_A == 2)) && ia=$((ia + 200))
        ((FB_B == 2)) && ib=$((ib + 200))
    fi
    send_sense 0 $VA $ia $FB_A
    send_sense 1 $VB $ib $FB_B
    send_solar $solar # every tick (its cycle is 100 ms): a solar step lands in the same tick as the pack's
    send_sync "$n"
    send_ebc_ack "$n"
}
# wait_ack N: until BMS_Ack(N) is on the bus.
wait_ack() {
    local hex i
    printf -v hex '%02X%02X%02X%02X' $(($1 & 0xFF)) $((($1 >> 8) & 0xFF)) $((($1 >> 16) & 0xFF)) $((($1 >> 24) & 0xFF))
    for ((i = 0; i < 200; i++)); do
        grep -q " $IF 6F3#$hex" "$tmp/bus.log" && return 0
        sleep 0.05
    done
    fail "no BMS_Ack for tick $1"
}
# run_ticks FROM TO LOAD: blocks of 10 ticks; the switch feedback is read back before each block (so it
# lags the command by up to 10 ticks, well inside the BMS's 500 ms switch timeout).
run_ticks() {
    local n k
    for ((n = $1; n <= $2; n += 10)); do
        read_switches
        for ((k = n; k < n + 10 && k <= $2; k++)); do tick $k "$3"; done
        flush
        wait_ack $((k - 1))
    done
}
start_bms() { # start_bms NAME: the daemon, stderr into NAME.err; waits until it runs
    "$BMS" -i "$IF" --lockstep -v --state-file "$STATE" --set bms.a_capacity_Ah=1 --set bms.b_capacity_Ah=1 \
        --set bms.a_chg_crate=20 --set bms.b_chg_crate=20 --set bms.persist_interval_ms=500 2>"$tmp/$1.err" &
    BMS_PID=$!
    pids+=("$BMS_PID")
    wait_for "$tmp/$1.err" "running on" 10 || fail "ecbs-bms did not start ($1)"
}
start_swlog() {
    : >"$tmp/sw.log"
    candump -L "$IF,0B1:7FF" >"$tmp/sw.log" 2>/dev/null &
    SW_PID=$!
    pids+=("$SW_PID")
    sleep 0.2
}
decode() { # decode FROM_LINE: the bus log from line FROM_LINE on, as JSON lines
    tail -n +"$1" "$tmp/bus.log" >"$tmp/part.log"
    "$DEC" --json "$DBC" "$tmp/part.log" 2>"$tmp/decode.err" || fail "ecbs-decode failed"
}
# last_soc JSON PACK: the last reported SOC of pack A or B
last_soc() { jq -r "select(.name == \"BMS_PackStatus\" and .signals.Pack == $2) | .signals.Pack$3_Soc" <<<"$1" | tail -n 1; }
first_soc() { jq -r "select(.name == \"BMS_PackStatus\" and .signals.Pack == $2) | .signals.Pack$3_Soc" <<<"$1" | head -n 1; }
near() { awk -v a="$1" -v b="$2" -v e="$3" 'BEGIN { d = a - b; if (d < 0) d = -d; exit !(d <= e) }'; }

candump -L "$IF" >"$tmp/bus.log" 2>"$tmp/candump.err" &
pids+=($!)
start_swlog

# ---- run 1: no state file -> OCV; discharge; kill -9 --------------------------
start_bms run1
grep -q "no state file" "$tmp/run1.err" || fail "no warning about the missing state file: $(cat "$tmp/run1.err")"
echo "ok: missing state file reported: $(grep -m1 "no state file" "$tmp/run1.err")"
run_ticks 1 70 0
j=$(decode 1)
soc_a=$(last_soc "$j" 0 A) soc_b=$(last_soc "$j" 1 B)
near "$soc_a" 50 0.02 && near "$soc_b" 80 0.02 || fail "OCV initialisation gave A $soc_a %, B $soc_b % (want 50, 80)"
lim=$(jq -r 'select(.name == "BMS_Limits") | "\(.signals.DischargePack) \(.signals.ChargePack)"' <<<"$j" | tail -n 1)
[[ $lim == "B A" || $lim == "2 1" ]] || fail "roles after start-up: DischargePack/ChargePack '$lim', want B A"
echo "ok: OCV start: A $soc_a %, B $soc_b %; B discharging, A charging"
run_ticks 71 180 1
j=$(decode 1)
soc_kill=$(last_soc "$j" 1 B)
kill -9 "$BMS_PID"
{ wait "$BMS_PID"; } 2>/dev/null # (no "Killed" line from the shell)
[[ -s $STATE ]] || fail "no state file written in 250 ticks"
file_b=$(awk '$1 == "soc_b" { printf "%.6f", $2 * 100 }' "$STATE")
seq1=$(awk '$1 == "seq" { print $2 }' "$STATE")
# 110 ticks of 30 A out of a 1 Ah pack: 30 * 1.10 / 3600 = 0.917 % -> about 79.08 % (the last status may be
# a few ticks old)
near "$soc_kill" 79.08 0.05 || fail "SOC of B at the kill is $soc_kill %, expected about 79.08 %"
awk -v f="$file_b" -v k="$soc_kill" 'BEGIN { exit !(f >= k - 0.01 && f - k <= 0.43) }' ||
    fail "persisted SOC B $file_b % is not within one interval (0.42 %) above the SOC at the kill $soc_kill %"
echo "ok: kill -9 at tick 180: SOC B $soc_kill %, state file (seq $seq1) says $file_b %"

# ---- run 2: restart on the state file ---------------------------------------
kill "$SW_PID" 2>/dev/null
start_swlog # the contactors' own watchdog opened them while the BMS was gone
bus_from=$(($(wc -l <"$tmp/bus.log") + 1))
start_bms run2
grep -q "state restored from $STATE.journal" "$tmp/run2.err" ||
    fail "restart did not restore the state from the journal: $(cat "$tmp/run2.err")"
echo "ok: $(grep -m1 -o "state restored.*" "$tmp/run2.err")"
run_ticks 181 230 1
j=$(decode "$bus_from")
soc_rs=$(first_soc "$j" 1 B)
# the last status before the kill is up to 10 ticks old (B's half every 100 ms): 10 x 0.0083 % below it
awk -v r="$soc_rs" -v k="$soc_kill" 'BEGIN { exit !(r <= k + 0.01 && r >= k - 0.1) }' ||
    fail "after the restart B reports $soc_rs %, at the kill it was $soc_kill % (the state file had $file_b %)"
awk -v r="$soc_rs" 'BEGIN { exit !(r < 79.5) }' || fail "after the restart B is $soc_rs %: looks like OCV, not the count"
soc_end=$(last_soc "$j" 1 B)
awk -v a="$soc_rs" -v b="$soc_end" 'BEGIN { exit !(b < a - 0.15) }' || fail "SOC B did not keep counting down: $soc_rs -> $soc_end"
echo "ok: restart continued from $soc_rs % (kill at $soc_kill %) down to $soc_end %"
kill -TERM "$BMS_PID"
wait "$BMS_PID"
rc=$?
[[ $rc -eq 0 ]] || fail "ecbs-bms exited $rc on SIGTERM, expected 0"
file_b2=$(awk '$1 == "soc_b" { printf "%.6f", $2 * 100 }' "$STATE")
near "$file_b2" "$soc_end" 0.1 || fail "state written at stop says B $file_b2 %, last report $soc_end %"
echo "ok: SIGTERM -> exit 0, final state B $file_b2 % (last report $soc_end %)"
solar_ah=$(awk '$1 == "solar_Ah" { print $2 }' "$STATE")
regen_ah=$(awk '$1 == "regen_Ah" { print $2 }' "$STATE")
# solar: 10 A whenever A was on the charge bus during the loaded ticks: 71..151 (persisted before the kill)
# and about 191..230 after it: about 120 ticks -> 10 * 1.2 / 3600 = 0.0033 Ah; regen none (A carries
# exactly the solar current)
awk -v s="$solar_ah" -v r="$regen_ah" 'BEGIN { exit !(s >= 0.0028 && s <= 0.0045 && r <= 0.00001) }' ||
    fail "energy counters: solar $solar_ah Ah, regen $regen_ah Ah (want solar about 0.0033, regen 0)"
echo "ok: solar counted separately: $solar_ah Ah, regen $regen_ah Ah"

# ---- run 3: corrupt state file ----------------------------------------------
# Every copy corrupt (the file, the one before the last write "$STATE.prev", the journal): no good state.
[[ -f $STATE.prev ]] || fail "no previous copy $STATE.prev after two runs"
[[ -f $STATE.journal ]] || fail "no journal $STATE.journal after two runs"
sed -i 's/^soc_b 0\.\(.\)/soc_b 0.9/' "$STATE" "$STATE.prev" "$STATE.journal"
kill "$SW_PID" 2>/dev/null
start_swlog
bus_from=$(($(wc -l <"$tmp/bus.log") + 1))
start_bms run3
grep -q "state file unusable" "$tmp/run3.err" && grep -q "checksum" "$tmp/run3.err" && grep -q "$STATE" "$tmp/run3.err" ||
    fail "the corrupt state file was not reported with its name and the checksum: $(cat "$tmp/run3.err")"
grep -q "journal unusable: $STATE.journal slot" "$tmp/run3.err" ||
    fail "the corrupt journal was not reported: $(cat "$tmp/run3.err")"
echo "ok: $(grep -m1 -o "state file unusable.*" "$tmp/run3.err")"
echo "ok: $(grep -m1 -o "journal unusable.*" "$tmp/run3.err")"
run_ticks 231 300 0
j=$(decode "$bus_from")
soc_b3=$(last_soc "$j" 1 B)
near "$soc_b3" 80 0.02 || fail "after the corrupt state file B is $soc_b3 %, expected the OCV value 80 %"
hb=$(jq -r 'select(.name == "BMS_Heartbeat") | .signals.State' <<<"$j" | tail -n 1)
[[ $hb == RUNNING || $hb == 1 ]] || fail "heartbeat after the corrupt file: $hb"
echo "ok: survived: OCV again (B $soc_b3 %), heartbeat $hb"
kill -TERM "$BMS_PID"
wait "$BMS_PID" || fail "ecbs-bms run 3 did not exit 0"

# ---- run 4: real time, no plant: cyclic frames on the timer; a run that never knew its SOC writes nothing
bus_from=$(($(wc -l <"$tmp/bus.log") + 1))
"$BMS" -i "$IF" --state-file "$tmp/none.state" 2>"$tmp/run4.err" &
BMS_PID=$!
pids+=("$BMS_PID")
sleep 3 # past the 2 s start-up grace and the 100 ms sense debounce after it
kill -TERM "$BMS_PID"
wait "$BMS_PID" || fail "ecbs-bms run 4 (real time) did not exit 0"
j=$(decode "$bus_from")
nlim=$(jq -r 'select(.name == "BMS_Limits") | .t' <<<"$j" | wc -l)
span=$(jq -r 'select(.name == "BMS_Limits") | .t' <<<"$j" | awk 'NR == 1 { a = $1 } { b = $1 } END { printf "%.3f", b - a }')
rate=$(awk -v n="$nlim" -v s="$span" 'BEGIN { printf "%.0f", (s > 0 ? (n - 1) / s : 0) }')
# 10 ms cycle = 100 /s; a loaded UML guest's timer is late now and then, so a wide margin
((rate >= 60 && rate <= 110)) || fail "real time: BMS_Limits at $rate /s over $span s ($nlim frames), expected about 100"
lim=$(jq -r 'select(.name == "BMS_Limits") | "\(.signals.ChargeCurrentLimit) \(.signals.DischargeCurrentLimit) \(.signals.ChargePack) \(.signals.DischargePack)"' <<<"$j" | sort -u)
[[ $lim == "0 0 0 0" ]] || fail "real time without sensing: limits '$lim', expected all zero and no pack"
hb=$(jq -r 'select(.name == "BMS_Heartbeat") | "\(.signals.State)/\(.signals.FaultCode)"' <<<"$j" | uniq | tr '\n' ' ')
[[ $hb == "0/0 3/3 " ]] || fail "real time without sensing: heartbeats '$hb', expected INIT, then FAULT/BOTH_PACKS (3/3)"
[[ ! -e $tmp/none.state ]] || fail "a run that never knew its SOC wrote a state file"
echo "ok: real time: BMS_Limits at $rate /s, all zero, heartbeat INIT then FAULT/BOTH_PACKS (no sensing); no state file written"

j=$(decode 1)
bad=$(jq -r 'select(.name | startswith("BMS_")) | select(.rx != "OK" and .rx != null) | .name' <<<"$j" | wc -l)
total=$(jq -r 'select(.name | startswith("BMS_")) | .name' <<<"$j" | wc -l)
[[ $bad -eq 0 ]] || fail "$bad BMS frames failed the decoder's E2E check"
echo "ok: $total BMS frames, every protected one passes E2E"
echo "PASS: ecbs-bms: OCV start, kill -9 and restart within one persist interval, clean stop, corrupt state survived"
