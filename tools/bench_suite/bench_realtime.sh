#!/usr/bin/env bash
# bench_realtime.sh: the real-time part of `make bench` (docs/BENCH.md, "Real time").
#
# In one vcan run (vcan_scripts/vcan-run.sh: native or User-Mode Linux), with
# candump logging the whole bus:
#   - the minimal node: `ecbs-bustest echo`, answering `ecbs-bustest ping` at
#     100 Hz (one request every 10 ms, the suite's cycle) for the whole run;
#   - ecbs-ebc, ecbs-gen, ecbs-bms and ecbs-plant in real time on the urban
#     scenario (every program on the same config file).
# Then, from what the run left:
#   - wake-ups per second of every process (voluntary_ctxt_switches of
#     /proc/PID/status over the same window, mid-run), each over the minimal
#     node's; VmHWM (peak RSS);
#   - the daemons' own counters (their "real time:" and "stopped" log lines):
#     steps, overruns, receive and send batches, frames in and out per step,
#     loop system calls per step;
#   - from the candump log (bus time stamps, decoded with ecbs-decode and the
#     DBC): lever change (PLANT_RiderInput.Lever1 differs from the frame
#     before) -> first EBC_BrakeCmd after it, p50 / p99, against the minimal
#     node's request -> answer p50 / p99 in the same log;
#   - timing faults: trace rows with a fault after start-up, overruns, EBC
#     late sends, input timeouts (E2E timeouts the nodes count), plant ticks
#     missed; the recovered energy against ecbs-sim on the same scenario;
#   - ecbs-sim on the urban cycle with and without its trace.
# Every number is a count or a ratio against the same run; nothing is judged
# on time: the script fails only if a run fails. Writes build/bench/realtime.json.
#
# Environment (defaults in brackets):
#   ECBS_BIN                programs [build/bin]
#   ECBS_BENCH_OUT          output directory [build/bench]
#   ECBS_BENCH_RT_CONFIG    scenario [tools/scenarios/urban-physical.ini]
#   ECBS_BENCH_RT_SET       its --set, space-separated
#                           [events=4 v0_kmh=20 spacing_m=20 dwell_s=0.5]: about 27 s;
#                           events=90 gives the 10-minute run
#   ECBS_BENCH_RT_LOAD      none, or build: a `nice -n 19 make -j1` of this tree looping
#                           on the host during the vcan run, on the host's last CPU, the
#                           guest on its first (bench_lib.sh, guest_placement) [none]
#   ECBS_BENCH_RT_PRIORITY  0, or 1..99: the EBC and the minimal node's echo at SCHED_FIFO
#                           with this priority, GEN, BMS and the plant at N - 1 (chrt -f;
#                           without the mlockall of [daemon] realtime_priority, which would
#                           count in the VmHWM): the two answerers in the same class, each
#                           above its sender; under UML the guest at host SCHED_FIFO N [0]
#   ECBS_BENCH_RT_SECURITY  off, or secoc: the four programs with [bus] security = secoc
#                           (fresh keys and freshness files for the run; docs/SECURITY.md) [off]
#   ECBS_BENCH_SIM_RUNS     ecbs-sim repetitions for its speed [5]
#   ECBS_BENCH_SIM_CONFIG   scenario for the sim speed [tools/scenarios/urban.ini]
set -uo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
cd "$root" || exit 2

BIN=${ECBS_BIN:-build/bin}
OUT=${ECBS_BENCH_OUT:-build/bench}
RT_CONFIG=${ECBS_BENCH_RT_CONFIG:-tools/scenarios/urban-physical.ini}
RT_SET=${ECBS_BENCH_RT_SET-events=4 v0_kmh=20 spacing_m=20 dwell_s=0.5}
RT_LOAD=${ECBS_BENCH_RT_LOAD:-none}
RT_PRIORITY=${ECBS_BENCH_RT_PRIORITY:-0}
RT_SECURITY=${ECBS_BENCH_RT_SECURITY:-off}
SIM_RUNS=${ECBS_BENCH_SIM_RUNS:-5}
SIM_CONFIG=${ECBS_BENCH_SIM_CONFIG:-tools/scenarios/urban.ini}
PING_ID=0x600 # unused by the DBC; the echo answers on 0x601
STARTUP_S=1   # trace rows before this are start-up (every node's grace)

prog=bench-realtime
# shellcheck source=tools/bench_suite/bench_lib.sh
. "$root/tools/bench_suite/bench_lib.sh"

set_args_from "$RT_SET"

# ---------------------------------------------------------------------------
# The vcan part (run by vcan-run.sh with ECBS_CANIF set): leaves in DIR the
# candump log, the trace and summary, every program's log and DIR/procs.txt
# (NAME PID START_SWITCHES END_SWITCHES WINDOW_S VMHWM_kB).
status_field() { sed -n "s/^$2:[[:space:]]*\([0-9]*\).*/\1/p" "/proc/$1/status" 2>/dev/null; }

tmp=
vcan_part() {
    local dir=$1 duration n_pings t_a t_b name rc size last
    IF=$ECBS_CANIF
    duration=${ECBS_BENCH_RT_DURATION_S:?}
    if [[ -d /dev/shm && -w /dev/shm ]]; then
        tmp=$(mktemp -d /dev/shm/ecbs-rt.XXXXXX) || fail "mktemp in /dev/shm"
    else
        tmp=$(mktemp -d "${TMPDIR:-/tmp}/ecbs-rt.XXXXXX") || fail "mktemp"
    fi
    trap 'stop_all; [[ -n $tmp ]] && rm -rf "$tmp"' EXIT
    mkdir -p "$dir/logs" || fail "cannot make $dir/logs"
    local sec=()
    if [[ $RT_SECURITY == secoc ]]; then
        mkdir -p "$tmp/keys" "$tmp/fv" || fail "cannot make the key directory"
        "$BIN/ecbs-keygen" --id 1 "$tmp/keys/"{EBC,GEN,BMS,PLANT}.key 2>/dev/null || fail "ecbs-keygen"
        sec=(--set bus.security=secoc --set bus.key_id=1 --set "bus.key_dir=$tmp/keys" --set "bus.freshness_dir=$tmp/fv")
    fi

    # The answerers (the EBC, the minimal node's echo) at SCHED_FIFO N, the other three programs at
    # N - 1: a lever frame's sender (the plant) is then preempted by the EBC it wakes, as the ping
    # is by the echo; at equal priority the EBC waited for the plant's whole step (docs/BENCH.md,
    # "The lever path").
    local prio=() prio_other=()
    if ((RT_PRIORITY > 0)); then
        command -v chrt >/dev/null || fail "ECBS_BENCH_RT_PRIORITY=$RT_PRIORITY: no chrt (util-linux)"
        prio=(chrt -f "$RT_PRIORITY")
        prio_other=(chrt -f $((RT_PRIORITY > 1 ? RT_PRIORITY - 1 : 1)))
    fi
    candump -L "$IF" >"$tmp/bus.log" 2>"$dir/logs/candump.err" &
    bg_pid[candump]=$!
    "${prio[@]}" "$BIN/ecbs-bustest" echo -i "$IF" -n 0 --id "$PING_ID" --timeout-ms 60000 -q >"$dir/logs/echo.log" 2>&1 &
    bg_pid[echo]=$!
    "${prio[@]}" "$BIN/ecbs-ebc" --config "$RT_CONFIG" "${sec[@]}" -i "$IF" >"$dir/logs/ebc.log" 2>&1 &
    bg_pid[ebc]=$!
    "${prio_other[@]}" "$BIN/ecbs-gen" --config "$RT_CONFIG" "${sec[@]}" -i "$IF" >"$dir/logs/gen.log" 2>&1 &
    bg_pid[gen]=$!
    "${prio_other[@]}" "$BIN/ecbs-bms" --config "$RT_CONFIG" "${sec[@]}" -i "$IF" --state-file "$tmp/bms.state" >"$dir/logs/bms.log" 2>&1 &
    bg_pid[bms]=$!
    sleep 1
    n_pings=$(awk -v d="$duration" 'BEGIN { printf "%d", d * 100 }')
    "$BIN/ecbs-bustest" ping -i "$IF" -n "$n_pings" --id "$PING_ID" --gap-us 10000 --timeout-ms 60000 \
        >"$dir/logs/ping.log" 2>&1 &
    bg_pid[ping]=$!
    "${prio_other[@]}" "$BIN/ecbs-plant" --config "$RT_CONFIG" "${set_args[@]}" "${sec[@]}" -i "$IF" -v \
        -t "$tmp/realtime.csv" -j "$tmp/realtime.json" -m realtime-vcan >"$dir/logs/plant.log" 2>&1 &
    bg_pid[plant]=$!

    # The window: from 2 s after the plant's start over half the run (the
    # plant ends when its scenario does, a little before the wall clock says).
    local window_s
    window_s=$(awk -v d="$duration" 'BEGIN { w = d / 2; if (w < 2) w = 2; printf "%d", w }')
    sleep 2
    declare -A sw_a=()
    for name in echo ebc gen bms plant; do
        sw_a[$name]=$(status_field "${bg_pid[$name]}" voluntary_ctxt_switches)
    done
    t_a=$(now_s)
    sleep "$window_s"
    t_b=$(now_s)
    : >"$dir/procs.txt"
    for name in echo ebc gen bms plant; do
        [[ -r /proc/${bg_pid[$name]}/status ]] || say "warning: $name (pid ${bg_pid[$name]}) gone before the window's end"
    done
    mkdir -p "$dir/smaps" || fail "cannot make $dir/smaps"
    for name in echo ebc gen bms plant; do
        echo "$name ${bg_pid[$name]} ${sw_a[$name]:-0} $(status_field "${bg_pid[$name]}" voluntary_ctxt_switches) \
$(sub "$t_b" "$t_a") $(status_field "${bg_pid[$name]}" VmHWM)" >>"$dir/procs.txt"
        cp "/proc/${bg_pid[$name]}/smaps" "$dir/smaps/$name.txt" 2>/dev/null
    done

    wait "${bg_pid[plant]}"
    rc=$?
    unset "bg_pid[plant]"
    for name in ping echo ebc gen bms; do stop_one "$name"; done
    # candump reads behind the bus under load: stop it once its log stops growing
    last=-1
    for _ in $(seq 1 50); do
        size=$(stat -c %s "$tmp/bus.log")
        [[ $size -eq $last ]] && break
        last=$size
        sleep 0.2
    done
    stop_one candump
    cp "$tmp/bus.log" "$tmp/realtime.csv" "$tmp/realtime.json" "$dir/" 2>/dev/null
    [[ $rc -eq 0 ]] || fail "ecbs-plant in real time exited with status $rc (logs in $dir/logs)"
    return 0
}

dispatch "$@"

# ---------------------------------------------------------------------------
# The host part.
for p in ecbs-sim ecbs-plant ecbs-ebc ecbs-gen ecbs-bms ecbs-bustest ecbs-decode; do
    [[ -x $BIN/$p ]] || fail "$BIN/$p not built (run: make all)"
done
command -v candump >/dev/null || fail "candump not installed (can-utils: vcan_scripts/setup.sh)"
extra_load_check "$RT_LOAD"
[[ $RT_PRIORITY =~ ^([0-9]|[1-9][0-9])$ ]] || fail "ECBS_BENCH_RT_PRIORITY='$RT_PRIORITY': 0 (off) or 1..99"
[[ $RT_SECURITY == off || $RT_SECURITY == secoc ]] || fail "ECBS_BENCH_RT_SECURITY='$RT_SECURITY': off or secoc"
[[ $SIM_RUNS =~ ^[1-9][0-9]*$ ]] || fail "ECBS_BENCH_SIM_RUNS='$SIM_RUNS' is not a positive count"
mkdir -p "$OUT" || fail "cannot make $OUT"
work=$OUT/realtime
rm -rf "$work"
mkdir -p "$work" || fail "cannot make $work"
load_start=$(cut -d' ' -f1-3 /proc/loadavg)

# The sim on the real-time scenario: the energy to compare with, and the run's length.
"$BIN/ecbs-sim" --config "$RT_CONFIG" "${set_args[@]}" -q -t "$work/sim.csv" -j "$work/sim.json" \
    >"$work/sim.log" 2>&1 || fail "ecbs-sim on $RT_CONFIG exited with status $? (log: $work/sim.log)"
duration=$(json_num "$work/sim.json" duration_s)
sim_energy=$(json_num "$work/sim.json" energy_Wh)
[[ -n $duration && -n $sim_energy ]] || fail "no duration_s / energy_Wh in $work/sim.json"

# The sim's speed with and without its trace: simulated s per CPU s of the process (user + system,
# bash's `time`: on a shared host the wall clock also counts the time it waited for a CPU), the
# median and the best of SIM_RUNS runs, and the median per wall s.
sim_speed() { # sim_speed TRACE(yes|no): "MEDIAN_CPU BEST_CPU MEDIAN_WALL" x real time
    local i t0 t1 cpu sim_s cpu_x=() wall_x=() args=(--config "$SIM_CONFIG" -q -j "$work/speed.json")
    [[ $1 == yes ]] && args+=(-t "$work/speed.csv")
    for i in $(seq 1 "$SIM_RUNS"); do
        t0=$(now_s)
        cpu=$( { TIMEFORMAT='%3U %3S'; time "$BIN/ecbs-sim" "${args[@]}" >/dev/null 2>&1 || echo fail; } 2>&1)
        t1=$(now_s)
        [[ $cpu != *fail* ]] || fail "ecbs-sim $SIM_CONFIG failed"
        sim_s=$(json_num "$work/speed.json" duration_s)
        cpu_x+=("$(awk -v s="$sim_s" -v u="${cpu% *}" -v k="${cpu#* }" 'BEGIN { c = u + k; if (c < 0.001) c = 0.001; printf "%.2f", s / c }')")
        wall_x+=("$(div "$sim_s" "$(sub "$t1" "$t0")")")
    done
    local med='{ v[NR] = $1 } END { print v[int((NR + 1) / 2)] }'
    echo "$(printf '%s\n' "${cpu_x[@]}" | sort -g | awk "$med")" \
        "$(printf '%s\n' "${cpu_x[@]}" | sort -g | tail -n1)" \
        "$(printf '%s\n' "${wall_x[@]}" | sort -g | awk "$med")"
}
read -r sim_x_trace sim_best_trace sim_wall_trace < <(sim_speed yes)
read -r sim_x_notrace sim_best_notrace sim_wall_notrace < <(sim_speed no)

extra_load_start "$RT_LOAD" "$work/load-build"
say "on vcan: real time $(basename "$RT_CONFIG") ${RT_SET:+(--set $RT_SET)}, $duration s, candump open, minimal node at 100 Hz"
ECBS_BENCH_RT_PRIORITY=$RT_PRIORITY ECBS_BENCH_RT_SECURITY=$RT_SECURITY ECBS_BENCH_RT_DURATION_S=$duration ECBS_VCAN_TIMEOUT=$(awk -v d="$duration" 'BEGIN { printf "%d", d * 2 + 300 }') \
    env $(guest_placement "$RT_LOAD" "$RT_PRIORITY") \
    vcan_scripts/vcan-run.sh -- tools/bench_suite/bench_realtime.sh --vcan "$work" 2> >(tee "$work/vcan-run.err" >&2)
rc=$?
extra_load_stop
sleep 0.1
[[ $rc -eq 0 && -r $work/procs.txt && -r $work/bus.log ]] || fail "the vcan run exited with status $rc"
vcan_way=$(sed -n 's/^vcan-run: \(native\|user-mode-linux [^ ]*\) .*/\1/p' "$work/vcan-run.err" | head -n1)
load_end=$(cut -d' ' -f1-3 /proc/loadavg)

# --- wake-ups and RSS
# rate NAME: wake-ups per second; hwm NAME: VmHWM kB
rate() { awk -v n="$1" '$1 == n { printf "%.1f", ($4 - $3) / $5 }' "$work/procs.txt"; }
hwm() { awk -v n="$1" '$1 == n { print $6 }' "$work/procs.txt"; }
base_rate=$(rate echo)
# rss_by_mapping NAME: its resident kB at the window's end, summed per mapping from its smaps, as
# "libc N libm N program N ld.so N heap N stack N anonymous N other N" (docs/BENCH.md "Memory")
rss_by_mapping() {
    awk '/^[0-9a-f]+-[0-9a-f]+ / {
            f = $6; n = split(f, p, "/"); b = p[n]; k = "other"
            if (f == "") k = "anonymous"; else if (f == "[heap]") k = "heap"; else if (f ~ /^\[stack/) k = "stack"
            else if (b ~ /^libc\.so/) k = "libc"; else if (b ~ /^libm\.so/) k = "libm"
            else if (b ~ /^ld-linux/) k = "ld.so"; else if (b ~ /^ecbs-/) k = "program"
            next }
        /^Rss:/ { kB[k] += $2 }
        END { printf "libc %d libm %d program %d ld.so %d heap %d stack %d anonymous %d other %d\n", kB["libc"],
                kB["libm"], kB["program"], kB["ld.so"], kB["heap"], kB["stack"], kB["anonymous"], kB["other"] }' \
        "$work/smaps/$1.txt" 2>/dev/null
}

# --- the daemons' own counters: "real time: W wake-ups, S steps (...), O overruns, ..., R receive batches, T send batches, M timer moves"
rt_field() { sed -n "s/.*real time:.*[ (]\([0-9]*\) $2.*/\1/p" "$work/logs/$1.log" | tail -n1; }
stop_field() { sed -n "s/.*stopped.*[ :]\([0-9]*\) $2.*/\1/p" "$work/logs/$1.log" | tail -n1; }
txok_field() { sed -n 's/.*tx ok \([0-9]*\).*/\1/p' "$work/logs/$1.log" | tail -n1; }

# stalls NAME, longest_stall NAME: its wake-ups more than 2 ms late and the longest (the last "N us" of the
# line); null from a daemon that does not count them
stalls() { local v; v=$(rt_field "$1" stalls); echo "${v:-null}"; }
longest_stall() { if [[ $(stalls "$1") == null ]]; then echo null; else rt_field "$1" us; fi; }

# --- latencies from the bus log
"$BIN/ecbs-decode" --csv --no-e2e dbc/ecbs.dbc "$work/bus.log" >"$work/bus.csv" 2>"$work/decode.err"
[[ -s $work/bus.csv ]] || fail "ecbs-decode gave nothing from $work/bus.log ($(head -n2 "$work/decode.err"))"
# percentiles of the numbers on stdin: "N p50 p99"
pct() { sort -g | awk '{ v[NR] = $1 } END { if (NR == 0) { print "0 0 0"; exit }
    i50 = int(NR * 0.50 + 0.5); i99 = int(NR * 0.99 + 0.5); if (i50 < 1) i50 = 1; if (i99 < 1) i99 = 1
    printf "%d %.0f %.0f\n", NR, v[i50], v[i99] }'; }
# lever change -> first EBC_BrakeCmd after it (µs)
read -r lever_n lever_p50 lever_p99 < <(awk -F, '
    $4 == "PLANT_RiderInput" && $5 == "Lever1" {
        if (have && $6 != last && !waiting) { waiting = 1; t_change = $1 }
        last = $6; have = 1 }
    $4 == "EBC_BrakeCmd" && waiting && !seen[$1]++ { printf "%.0f\n", ($1 - t_change) * 1e6; waiting = 0 }
' "$work/bus.csv" | pct)
# the minimal node: request (0x600) -> answer (0x601), from the same log
read -r ping_n ping_p50 ping_p99 < <(awk '
    { id = $3; sub(/#.*/, "", id); t = substr($1, 2, length($1) - 2) }
    id == "600" { t_req = t; open = 1 }
    id == "601" && open { printf "%.0f\n", (t - t_req) * 1e6; open = 0 }
' "$work/bus.log" | pct)

# --- timing faults
rows=$(($(wc -l <"$work/realtime.csv") - 1))
fault_rows=$(awk -F, -v s="$STARTUP_S" 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == "faults") c = i; next }
    $1 >= s && $c != 0 { n++ } END { print n + 0 }' "$work/realtime.csv")
rt_energy=$(json_num "$work/realtime.json" energy_Wh)
energy_dev=$(awk -v a="$rt_energy" -v b="$sim_energy" 'BEGIN { if (b == 0) print 0; else printf "%.1f", 100 * (a - b) / b }')
overruns=0
for n in ebc gen bms; do overruns=$((overruns + $(rt_field $n overruns))); done
ebc_late=$(sed -n 's/.*EBC_BrakeCmd: \([0-9]*\) sent.* \([0-9]*\) late.*/\2/p' "$work/logs/ebc.log" | tail -n1)
ebc_sent=$(sed -n 's/.*EBC_BrakeCmd: \([0-9]*\) sent.*/\1/p' "$work/logs/ebc.log" | tail -n1)
gen_timeouts=$(sed -n 's/.*\(EBC_BrakeCmd\|PLANT_GenSense\|BMS_Limits\): ok.* timeouts \([0-9]*\).*/\2/p' \
    "$work/logs/gen.log" | awk '{ s += $1 } END { print s + 0 }')
ebc_faults=$(sed -n 's/.*EBC: .* \([0-9]*\) faults.*/\1/p' "$work/logs/ebc.log" | tail -n1)
bms_faults=$(sed -n 's/.*stopping: .* \([0-9]*\) fault events.*/\1/p' "$work/logs/bms.log" | tail -n1)
plant_missed=$(sed -n 's/.*timer ticks [0-9]*, missed \([0-9]*\).*/\1/p' "$work/logs/plant.log" | tail -n1)

# --- the table and the JSON
row() { printf '  %-10s %10s %8s %9s %9s %9s %9s %9s\n' "$@"; }
{
    printf '{\n  "host": "%s", "nproc": %s, "loadavg_start": "%s", "loadavg_end": "%s", "vcan": "%s",\n' \
        "$(uname -n)" "$(nproc)" "$load_start" "$load_end" "${vcan_way:-unknown}"
    printf '  "scenario": "%s", "set": "%s", "simulated_s": %s, "load": "%s", "security": "%s", "candump": true, "fifo_priority": %s,\n' \
        "$RT_CONFIG" "$RT_SET" "$duration" "$RT_LOAD" "$RT_SECURITY" "$RT_PRIORITY"
    printf '  "processes": {\n'
    sep=
    for n in echo ebc gen bms plant; do
        st=$(rt_field "$n" steps)
        printf '%s    "%s": {"wakeups_per_s": %s, "vs_minimal": %s, "vmhwm_kB": %s' "$sep" "$n" "$(rate $n)" \
            "$(div "$(rate $n)" "$base_rate")" "$(hwm $n)"
        [[ -r $work/smaps/$n.txt ]] && rss_by_mapping "$n" | awk '{ printf ", \"rss_kB_by_mapping\": {"
            for (i = 1; i < NF; i += 2) printf "%s\"%s\": %s", (i > 1 ? ", " : ""), $i, $(i + 1); printf "}" }'
        if [[ -n $st && $st -gt 0 ]]; then
            printf ', "steps": %s, "overruns": %s, "stalls": %s, "longest_stall_us": %s, "syscalls_per_step": %s, "rx_batches_per_step": %s, "tx_batches_per_step": %s, "frames_out_per_step": %s, "frames_in_per_step": %s' \
                "$st" "$(rt_field "$n" overruns)" "$(stalls "$n")" "$(longest_stall "$n")" \
                "$(div "$(rt_field "$n" 'loop system calls')" "$st")" \
                "$(div "$(rt_field "$n" 'receive batches')" "$st")" \
                "$(div "$(rt_field "$n" 'send batches')" "$st")" "$(div "$(txok_field "$n")" "$st")" \
                "$(div "$(stop_field "$n" 'frames in')" "$st")"
        fi
        printf '}'
        sep=$',\n'
    done
    printf '\n  },\n'
    printf '  "lever_to_brake_cmd_us": {"changes": %s, "p50": %s, "p99": %s},\n' "$lever_n" "$lever_p50" "$lever_p99"
    printf '  "minimal_request_to_answer_us": {"count": %s, "p50": %s, "p99": %s},\n' "$ping_n" "$ping_p50" "$ping_p99"
    printf '  "latency_ratio": {"p50": %s, "p99": %s},\n' "$(div "$lever_p50" "$ping_p50")" "$(div "$lever_p99" "$ping_p99")"
    printf '  "faults": {"trace_rows": %s, "rows_with_fault_after_start_up": %s, "overruns": %s, "ebc_brake_cmd_sent": %s, "ebc_brake_cmd_late": %s,\n' \
        "$rows" "$fault_rows" "$overruns" "${ebc_sent:-0}" "${ebc_late:-0}"
    printf '             "gen_input_timeouts": %s, "ebc_faults": %s, "bms_fault_events": %s, "plant_ticks_missed": %s},\n' \
        "$gen_timeouts" "${ebc_faults:-0}" "${bms_faults:-0}" "${plant_missed:-0}"
    printf '  "energy_Wh": {"realtime": %s, "sim": %s, "deviation_pct": %s},\n' "${rt_energy:-0}" "$sim_energy" "$energy_dev"
    printf '  "sim_x_realtime": {"scenario": "%s", "runs": %s, "with_trace": %s, "without_trace": %s, "best_with_trace": %s, "best_without_trace": %s, "wall_with_trace": %s, "wall_without_trace": %s}\n}\n' \
        "$SIM_CONFIG" "$SIM_RUNS" "$sim_x_trace" "$sim_x_notrace" "$sim_best_trace" "$sim_best_notrace" "$sim_wall_trace" "$sim_wall_notrace"
} >"$OUT/realtime.json" || fail "cannot write $OUT/realtime.json"

echo
echo "real-time benchmark ($(nproc) cores, load $load_start at start, $load_end at end; vcan: ${vcan_way:-unknown}; extra load: $RT_LOAD; security: $RT_SECURITY; EBC and minimal node at FIFO priority: $RT_PRIORITY, GEN, BMS and plant one below (0 = off); candump open)"
echo "  $(basename "$RT_CONFIG") ${RT_SET}: $duration s simulated"
row process wakeups/s "vs min" "VmHWM kB" steps overruns "calls/st" "frm out/st"
for n in echo ebc gen bms plant; do
    st=$(rt_field "$n" steps)
    if [[ -n $st && $st -gt 0 ]]; then
        row "$n" "$(rate $n)" "$(div "$(rate $n)" "$base_rate")" "$(hwm $n)" "$st" "$(rt_field "$n" overruns)" \
            "$(div "$(rt_field "$n" 'loop system calls')" "$st")" "$(div "$(txok_field "$n")" "$st")"
    else
        row "$n" "$(rate $n)" "$(div "$(rate $n)" "$base_rate")" "$(hwm $n)" - - - -
    fi
done
echo "  resident kB per mapping at the window's end (smaps):"
for n in echo ebc gen bms plant; do
    [[ -r $work/smaps/$n.txt ]] && printf '    %-6s %s\n' "$n" "$(rss_by_mapping "$n")"
done
echo "  lever change -> first EBC_BrakeCmd: p50 $lever_p50 us, p99 $lever_p99 us over $lever_n changes"
echo "  minimal node request -> answer:     p50 $ping_p50 us, p99 $ping_p99 us over $ping_n requests"
echo "  ratio p50 $(div "$lever_p50" "$ping_p50"), p99 $(div "$lever_p99" "$ping_p99")"
echo "  faults: $fault_rows of $rows rows after ${STARTUP_S} s; overruns $overruns; EBC_BrakeCmd late ${ebc_late:-?} of ${ebc_sent:-?};" \
    "GEN input timeouts $gen_timeouts; EBC faults ${ebc_faults:-?}; BMS fault events ${bms_faults:-?}; plant ticks missed ${plant_missed:-?}"
stalls_line=
for n in ebc gen bms plant; do stalls_line+=" $n $(stalls "$n") (longest $(longest_stall "$n") us)"; done
echo "  stalls (wake-ups > 2 ms after their deadline):$stalls_line"
echo "  energy: real time ${rt_energy:-?} Wh, ecbs-sim $sim_energy Wh ($energy_dev %)"
echo "  ecbs-sim $(basename "$SIM_CONFIG") x real time per CPU s, median (best) of $SIM_RUNS: ${sim_x_trace} (${sim_best_trace}) with its trace, ${sim_x_notrace} (${sim_best_notrace}) without; per wall s ${sim_wall_trace} / ${sim_wall_notrace}"
echo "  $OUT/realtime.json"
exit 0
