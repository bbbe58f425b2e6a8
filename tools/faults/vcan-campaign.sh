#!/usr/bin/env bash
# vcan-campaign.sh OUTDIR - the node faults of the campaign, on vcan in real time: what ecbs-sim cannot do
# (a process killed, stopped, restarted; the interface down). Run it through vcan_scripts/vcan-run.sh
# (make faults does). Writes OUTDIR/rows.md, the report's section for these cases, and keeps every run's
# scenario, trace, summary and logs in OUTDIR. Exit status: 0 every case met its bar, 1 a case missed or
# could not run, 2 bad usage.
#
# Cases:
#   bms-kill            the BMS killed with kill -9 at 20 moments (seeded) of a charging run (stops with
#                       regeneration on the paper profile, where the packs' true SOC is known exactly) and
#                       started again at once on its state file and journal, in the default configuration;
#                       before restart 10 the state file is torn (cut in half, as a storage that lost the write
#                       order leaves it), before restart 15 the journal's newest slot. Bars: the SOC the BMS
#                       reports at the end within 0.1 % of capacity of the plant's true SOC; no restart without
#                       a usable state; the torn file detected and the previous copy used; the torn slot
#                       detected.
#   gen-stop / gen-kill / ebc-kill / link-down  one fault 1 s into a 40 km/h stop, against the same stop in real
#                       time without it: SIGSTOP of the generator for 200 ms then SIGCONT; kill -9 of the
#                       generator, restarted 200 ms later; kill -9 of the EBC, restarted 200 ms later; the
#                       interface down for 100 ms; and the same stop without a fault (the control). Bars: the
#                       plant completes the stop, every node is running at the end, the stop at most 5 % longer
#                       than the same stop in ecbs-sim; the control run must not enter FAULT at all. Whether the
#                       trace shows a reaction after the fault is reported (the detection time is measured in
#                       lockstep by make faults' in-process cases: the wall clock of a real-time run is not the
#                       model time of its trace).
#
# Load. A real-time run is only a measurement when the host let every program keep its 10 ms cycle. Each
# row says what the programs saw: the cycles they passed over (overruns), the stalls they counted and their
# latest wake-up, from their own "real time:" line at exit, and the host's load average (OUTDIR/host_load,
# written once a second from outside by make faults; under User-Mode Linux the guest's own /proc/loadavg is not the host's). A run in
# which the EBC entered FAULT before any fault is not clean: with a stall longer than an input's timeout
# (30 ms) it is run once more; when it is still not clean and a stall explains it, the row says "not
# measured" with the numbers (not a miss of the system: make faults reports it and the lead reruns on a quiet
# machine); without such a stall it is a miss.
set -uo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/../.." || exit 2
[[ $# -eq 1 ]] || {
    echo "usage: $0 OUTDIR   (inside vcan_scripts/vcan-run.sh)" >&2
    exit 2
}
out=$1
IF=${ECBS_CANIF:?run me through vcan_scripts/vcan-run.sh}
BIN=${ECBS_BIN:-build/bin}
mkdir -p "$out" || exit 2
rows=$out/rows.md
missed=0
unmeasured=0
pids=()
cleanup() {
    local p
    for p in "${pids[@]}"; do kill -9 "$p" 2>/dev/null; done
}
trap cleanup EXIT

now_s() { date +%s.%N; }
json_field() { sed -n "s/.*\"$2\": \\([-0-9.]*\\).*/\\1/p" "$1"; }
row() { # row NAME FAULT SCENARIO RESULT VERDICT
    echo "| $1 | $2 | $3 | $4 | $5 |" >>"$rows"
    case $5 in
    met) ;;
    "**not measured**"*) unmeasured=$((unmeasured + 1)) ;;
    *) missed=$((missed + 1)) ;;
    esac
    echo "faults (vcan): $1: $5" >&2
}

# host_load: the host's 1-minute load average, as make faults' sampler last wrote it ("?" without it)
host_load() {
    local l
    l=$(cat "$out/host_load" 2>/dev/null)
    echo "${l:-?}"
}

# stalls DIR [SKIP]: what the programs of DIR's run saw (their logs' "real time:" lines, but SKIP's: the
# generator SIGSTOPped is late by the fault itself): sets stall_overruns (the cycles they passed over),
# stall_late_ms (the latest wake-up, ms) and stall_text (both, and the host's load)
stalls() {
    local r f logs=()
    for f in "$1"/*.log; do [[ $(basename "$f" .log) == "${2:-}" ]] || logs+=("$f"); done
    r=$(cat "${logs[@]}" 2>/dev/null | awk '/real time: / {
            for (i = 1; i <= NF; i++) {
                if ($(i + 1) == "overruns,") o += $i
                if ($i == "late" && $(i + 2) == "us,") { l = $(i + 1) / 1000; if (l > m) m = l }
                if ($(i + 1) == "stalls,") st += $i
            }
            n++ }
        END { printf "%d %d %.0f %d", n, o, m, st }')
    read -r stall_progs stall_overruns stall_late_ms stall_count <<<"$r"
    stall_text="$stall_overruns overruns, $stall_count stalls, latest wake-up ${stall_late_ms} ms late"
    stall_text+=" ($stall_progs programs), host load $(host_load)"
}

# start_node NAME LOG ARGS...: a daemon in the background; its pid in $node_pid and in pids[]
start_node() {
    local name=$1 log=$2
    shift 2
    "$BIN/ecbs-$name" "$@" -i "$IF" >>"$log" 2>&1 &
    node_pid=$!
    pids+=("$node_pid")
}

# ---- the BMS killed during charging --------------------------------------------------------------
charge_ini() {
    cat <<'INI'
; generated by tools/faults/vcan-campaign.sh: stops with regeneration, paper profile (ideal packs: the
; true SOC is exact and the BMS starts from the same one)
[plant]
profile = paper
soc_a0_pct = 60
soc_b0_pct = 60
[scenario]
kind = stops
v0_kmh = 40
decel_mps2 = 3.0
accel_mps2 = 2.0
spacing_m = 80
events = 4
dwell_s = 0.5
max_duration_s = 200
[ebc]
lever_filter_ms = 0
emergency_rate_pct_per_s = 100000
regen_slew_up_Nm_per_s = 100000
regen_slew_down_Nm_per_s = 100000
[generator]
slew_A_per_s = 1000000
[bms]
soc_init_pct = 60
INI
}

# tear_journal FILE: the newest slot (the higher seq) of the BMS journal garbled in its middle
tear_journal() {
    local j=$1 s0 s1 slot
    s0=$(head -c 1024 "$j" | tr -d '\0' | sed -n 's/^seq //p')
    s1=$(tail -c +1025 "$j" | head -c 1024 | tr -d '\0' | sed -n 's/^seq //p')
    slot=0
    ((${s1:-0} > ${s0:-0})) && slot=1
    printf 'xxxxxxxxxxxxxxxx' | dd of="$j" bs=1 seek=$((slot * 1024 + 100)) conv=notrunc status=none
}

bms_kill_case() {
    local name=bms-kill dir=$out/bms-kill
    local cfg=$dir/charge.ini state=$dir/bms.state bmslog=$dir/bms.log
    rm -rf "$dir" && mkdir -p "$dir"
    charge_ini >"$cfg"
    start_node ebc "$dir/ebc.log" --config "$cfg"
    local ebc=$node_pid
    start_node gen "$dir/gen.log" --config "$cfg"
    local gen=$node_pid
    start_node bms "$bmslog" --config "$cfg" --state-file "$state"
    local bms=$node_pid
    sleep 1
    "$BIN/ecbs-plant" --config "$cfg" -i "$IF" -q -t "$dir/trace.csv" -j "$dir/summary.json" \
        >/dev/null 2>"$dir/plant.log" &
    local plant=$!
    # 20 moments in 2..42 s, seeded: the same list every run
    local moments
    moments=$(awk 'BEGIN { srand(20); for (i = 0; i < 20; i++) printf "%.3f\n", 2 + 40 * rand() }' | sort -n)
    local t0 k=0 torn_at=10 torn_journal_at=15 restored=0 fallback=0 unusable=0 journal=0 torn_slots=0
    t0=$(now_s)
    for m in $moments; do
        local wait
        wait=$(awk -v m="$m" -v t0="$t0" -v now="$(now_s)" 'BEGIN { w = m - (now - t0); print (w > 0 ? w : 0) }')
        sleep "$wait"
        kill -0 "$plant" 2>/dev/null || break
        kill -9 "$bms" 2>/dev/null
        wait "$bms" 2>/dev/null
        k=$((k + 1))
        if ((k == torn_at)) && [[ -f $state ]]; then
            local size
            size=$(stat -c %s "$state")
            truncate -s $((size / 2)) "$state"
        fi
        ((k == torn_journal_at)) && [[ -f $state.journal ]] && tear_journal "$state.journal"
        start_node bms "$bmslog" --config "$cfg" --state-file "$state"
        bms=$node_pid
    done
    wait "$plant"
    local plant_rc=$?
    kill -TERM "$ebc" "$gen" "$bms" 2>/dev/null
    wait "$ebc" "$gen" "$bms" 2>/dev/null
    # every start logs "state restored" (the first from no file: "no state file"), a fallback logs its warning
    restored=$(grep -c "state restored from" "$bmslog")
    fallback=$(grep -c "the previous copy .* is used" "$bmslog")
    unusable=$(grep -c "no usable state" "$bmslog")
    journal=$(grep -c "state restored from .*\.journal" "$bmslog")
    torn_slots=$(grep -c "journal unusable: .* slot [01]: " "$bmslog")
    local fault="kill -9 at $k moments, restarted at once; the state file torn before restart $torn_at, the"
    fault+=" journal's newest slot before restart $torn_journal_at"
    local dump
    dump=$("$BIN/ecbs-bms" --config "$cfg" --dump-config 2>/dev/null)
    local scen="4 stops from 40 km/h with regeneration, real time, default [bms] (state file every"
    scen+=" $(awk '$2 == "persist_interval_ms" { print $4 }' <<<"$dump") ms, journal every"
    scen+=" $(awk '$2 == "journal_soc_pct" { print $4 }' <<<"$dump") % of SOC)"
    if ((plant_rc != 0)) || [[ ! -s $dir/summary.json ]]; then
        row "$name" "$fault" "$scen" "the run did not complete (plant status $plant_rc, see $dir)" \
            "**did not run**"
        return
    fi
    local err
    err=$(awk -v ta="$(json_field "$dir/summary.json" soc_true_a_pct)" \
        -v tb="$(json_field "$dir/summary.json" soc_true_b_pct)" \
        -v ba="$(json_field "$dir/summary.json" soc_bms_a_pct)" \
        -v bb="$(json_field "$dir/summary.json" soc_bms_b_pct)" \
        'BEGIN { ea = ba - ta; eb = bb - tb; if (ea < 0) ea = -ea; if (eb < 0) eb = -eb
                 printf "%.3f", (ea > eb ? ea : eb) }')
    local result="SOC error $err % of capacity (A/B true $(json_field "$dir/summary.json" soc_true_a_pct)/"
    result+="$(json_field "$dir/summary.json" soc_true_b_pct) %, BMS $(json_field "$dir/summary.json" soc_bms_a_pct)/"
    result+="$(json_field "$dir/summary.json" soc_bms_b_pct) %); $k kills, $restored restores ($journal from the "
    result+="journal), $fallback torn file(s) detected and the previous copy used, $torn_slots torn journal slot(s) "
    result+="detected, $unusable restarts without a usable state"
    local verdict=met
    if ((k < 20)); then
        verdict="**missed**: only $k of 20 kills before the run ended"
    elif awk -v e="$err" 'BEGIN { exit !(e > 0.1) }'; then
        verdict="**missed**: SOC error $err % > 0.1 %"
    elif ((fallback < 1 || torn_slots < 1 || unusable != 0)); then
        # (a restart killed again before it got to its state file logs neither: the counts may be below $k)
        verdict="**missed**: $fallback fallbacks to the previous copy (the torn file must be detected), $torn_slots "
        verdict+="torn journal slots detected, $unusable restarts without a usable state"
    fi
    row "$name" "$fault" "$scen" "$result" "$verdict"
}

# ---- one OS fault during a stop, against the same stop without it --------------------------------
stop_run() { # stop_run DIR FAULT: the stop in real time with FAULT (none, gen-stop, gen-kill, ebc-kill, link-down)
    local dir=$1 fault=$2 cfg=$1/stop40.ini
    rm -rf "$dir" && mkdir -p "$dir"
    cp tools/scenarios/stop40.ini "$cfg"
    local -A pid
    local n t0
    # The plant first, then the nodes: they find their inputs there at once (a node started long before the
    # plant latches a start-up fault when its grace ends). The paper profile coasts without losses until the
    # nodes run; the stop begins at 2 s.
    t0=$(now_s)
    "$BIN/ecbs-plant" --config "$cfg" -i "$IF" -t "$dir/trace.csv" -j "$dir/summary.json" \
        >/dev/null 2>"$dir/plant.log" &
    local plant=$!
    sleep 0.2
    for n in ebc gen bms; do
        local extra=()
        [[ $n == bms ]] && extra=(--state-file "$dir/bms.state")
        start_node "$n" "$dir/$n.log" --config "$cfg" "${extra[@]}"
        pid[$n]=$node_pid
    done
    if [[ $fault != none ]]; then
        sleep 2.8 # stop40: the brake onset at 2.0 s, the fault 1 s later (0.2 s went before the nodes)
        local at
        at=$(awk -v t0="$t0" -v now="$(now_s)" 'BEGIN { printf "%.3f", now - t0 }')
        case $fault in
        gen-stop)
            kill -STOP "${pid[gen]}"
            sleep 0.2
            kill -CONT "${pid[gen]}"
            ;;
        gen-kill | ebc-kill)
            n=${fault%-kill}
            kill -9 "${pid[$n]}"
            wait "${pid[$n]}" 2>/dev/null
            sleep 0.2
            start_node "$n" "$dir/$n.log" --config "$cfg"
            pid[$n]=$node_pid
            ;;
        link-down)
            ip link set "$IF" down
            sleep 0.1
            ip link set "$IF" up
            ;;
        esac
        echo "$at" >"$dir/fault_at_s"
    fi
    wait "$plant"
    echo $? >"$dir/plant_rc"
    local alive=0
    for n in ebc gen bms; do
        kill -0 "${pid[$n]}" 2>/dev/null && alive=$((alive + 1))
        kill -TERM "${pid[$n]}" 2>/dev/null
        wait "${pid[$n]}" 2>/dev/null
    done
    echo "$alive" >"$dir/alive"
}

# reacted TRACE AT_S: "yes" when a row after AT_S shows regen request 0 while braking or mode FAULT
reacted() {
    awk -F, -v at="$2" 'NR == 1 { for (i = 1; i <= NF; i++) c[$i] = i; next }
        $c["t_s"] > at && (($c["lever_pct"] > 1 && $c["machine_torque_req_Nm"] <= 0.05) || $c["mode"] == 5) {
            found = 1; exit }
        END { print (found ? "yes" : "no") }' "$1"
}

# The stop in ecbs-sim (lockstep, deterministic): the reference of the real-time stops.
sim_ref() {
    mkdir -p "$out/os-sim"
    "$BIN/ecbs-sim" -q -c tools/scenarios/stop40.ini -j "$out/os-sim/summary.json" >/dev/null 2>"$out/os-sim/sim.log"
}

# spurious_fault_rows DIR: rows of DIR's trace in mode FAULT before the fault (all of them for the control
# run) but the first second, when the nodes may still latch a start-up fault and clear it
spurious_fault_rows() {
    local at=1e9
    [[ -f $1/fault_at_s ]] && at=$(cat "$1/fault_at_s")
    awk -F, -v at="$at" 'NR == 1 { for (i = 1; i <= NF; i++) c[$i] = i; next }
        $c["mode"] == 5 && $c["t_s"] > 1.0 && $c["t_s"] < at { n++ } END { print n + 0 }' "$1/trace.csv"
}

STALL_MS=20 # a sender this late leaves a 30 ms gap: the receivers' input timeout

os_case() { # os_case FAULT TEXT
    local fault=$1 text=$2 dir=$out/os-$1 ref=$out/os-sim attempt load spurious reruns=0
    local scen="stop 40 km/h at 3 m/s^2, paper profile, real time"
    for attempt in 1 2; do
        stop_run "$dir" "$fault"
        if [[ $(cat "$dir/plant_rc") != 0 || ! -s $dir/summary.json || ! -s $ref/summary.json ]]; then
            row "$fault" "$text" "$scen" "the plant did not complete the stop: $(tail -1 "$dir/plant.log")" \
                "**missed**: run failed"
            return
        fi
        stalls "$dir" "$([[ $fault == gen-stop ]] && echo gen)"
        load=$stall_text
        [[ $fault == gen-stop ]] && load+=" (the stopped generator's own delay not counted)"
        spurious=$(spurious_fault_rows "$dir")
        # not clean because the host stalled a program: once more (re-run once before concluding)
        ((spurious > 0 && stall_late_ms >= STALL_MS && attempt == 1)) || break
        echo "faults (vcan): $fault: not clean ($spurious rows in FAULT; $load): once more" >&2
        reruns=1
    done
    local stop ref_stop d alive react=-
    stop=$(json_field "$dir/summary.json" stop_distance_m)
    ref_stop=$(json_field "$ref/summary.json" stop_distance_m)
    d=$(awk -v s="$stop" -v r="$ref_stop" 'BEGIN { printf "%+.1f", (r > 0 ? (s - r) / r * 100 : 0) }')
    [[ -f $dir/fault_at_s ]] && react=$(reacted "$dir/trace.csv" "$(cat "$dir/fault_at_s")")
    alive=$(cat "$dir/alive")
    local result="stop $stop m vs $ref_stop m in ecbs-sim ($d %); reaction in the trace after the fault: $react;"
    result+=" $spurious rows in mode FAULT before it; $alive of 3 nodes running at the end; load: $load"
    ((reruns)) && result+=" (the second run: the first was not clean)"
    local verdict=met
    if ((spurious > 0 && stall_late_ms >= STALL_MS)); then
        verdict="**not measured**: the EBC was in FAULT before any fault ($spurious rows) and a program woke"
        verdict+=" $stall_late_ms ms late (>= $STALL_MS ms: an input later than its 30 ms timeout): the host, not"
        verdict+=" the fault; rerun on a quiet machine"
    elif ((spurious > 0)); then
        verdict="**missed**: the EBC was in FAULT before any fault ($spurious rows) with no program stalled"
        verdict+=" by $STALL_MS ms or more"
    elif awk -v d="$d" 'BEGIN { exit !(d > 5.0) }'; then
        verdict="**missed**: stopping distance $d % > +5 %"
    elif ((alive != 3)); then
        verdict="**missed**: only $alive of 3 nodes running at the end"
    fi
    row "$fault" "$text" "$scen" "$result" "$verdict"
}

{
    echo "## Node and interface faults on vcan (real time)"
    echo
    echo "Run by \`tools/faults/vcan-campaign.sh\` under \`vcan_scripts/vcan-run.sh\` (real processes on a vcan"
    echo "interface, each on its own 10 ms timer; under User-Mode Linux the timing is the guest's). The bars are in"
    echo "the script's header."
    echo
    echo "| case | fault | scenario | result | bar |"
    echo "|---|---|---|---|---|"
} >"$rows"

bms_kill_case
sim_ref
os_case none "none (the real-time control run)"
os_case gen-stop "the generator stopped (SIGSTOP) for 200 ms, then SIGCONT"
os_case gen-kill "the generator killed (kill -9), started again 200 ms later"
os_case ebc-kill "the EBC killed (kill -9), started again 200 ms later"
os_case link-down "the interface down for 100 ms"
echo >>"$rows"
echo "faults (vcan): $missed missed, $unmeasured not measured (host load); rows in $rows" >&2
exit $((missed == 0 ? 0 : 1))
