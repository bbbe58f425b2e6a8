#!/usr/bin/env bash
# run-scenario.sh [--realtime] [--set SECTION.NAME=VALUE]... [--name NAME] SCENARIO OUTDIR:
# one scenario end to end on the
# CAN interface $ECBS_CANIF with the real daemons: ecbs-ebc, ecbs-gen and
# ecbs-bms, then ecbs-plant. In lockstep (the default) the plant is the time
# master; with --realtime every program runs on its own 10 ms timer.
#
# SCENARIO is a file in tools/scenarios/ (without .ini). Writes
# OUTDIR/SCENARIO.MODE.csv (the trace), OUTDIR/SCENARIO.MODE.json (the
# summary) and OUTDIR/SCENARIO.MODE.log (every program's messages), with MODE
# lockstep-vcan or realtime-vcan. Each --set goes to the programs that read
# its section (vehicle: all; ebc, generator, bms: that node; plant, scenario:
# the plant), as ecbs-sim --set does in one process; --name replaces
# SCENARIO in the file names and the summary (for a variant of a scenario).
# Exit status: the plant's (0 run complete),
# or 1 if a node did not start or did not stop cleanly; 2 for bad usage.
#
# Used by tools/demo/demo.sh and tests/integration/test_suite_*.sh; run it
# through vcan_scripts/vcan-run.sh.
set -uo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
cd "$root" || exit 2

usage() {
    echo "usage: $0 [--realtime] [--set SECTION.NAME=VALUE]... [--name NAME] SCENARIO OUTDIR   (inside vcan_scripts/vcan-run.sh)" >&2
    exit 2
}
mode=lockstep-vcan lock=--lockstep
name=
declare -A sets=([ebc]="" [gen]="" [bms]="" [plant]="")
# add_set SECTION.NAME=VALUE: remember it for the programs that read SECTION
add_set() {
    local sec=${1%%.*} p
    [[ $1 == *.*=* ]] || {
        echo "$0: --set $1: want SECTION.NAME=VALUE" >&2
        exit 2
    }
    case $sec in
    vehicle | bus) p="ebc gen bms plant" ;;
    ebc) p=ebc ;;
    generator) p=gen ;;
    bms) p=bms ;;
    plant | scenario) p=plant ;;
    *)
        echo "$0: --set $1: no program reads section [$sec]" >&2
        exit 2
        ;;
    esac
    for sec in $p; do sets[$sec]+=" --set $1"; done
}
while [[ $# -gt 0 ]]; do
    case $1 in
    --realtime) mode=realtime-vcan lock= ;;
    --set)
        [[ $# -ge 2 ]] || usage
        add_set "$2"
        shift
        ;;
    --name)
        [[ $# -ge 2 ]] || usage
        name=$2
        shift
        ;;
    -*) usage ;;
    *) break ;;
    esac
    shift
done
[[ $# -eq 2 ]] || usage
scenario=$1 out=$2
name=${name:-$scenario}
cfg=tools/scenarios/$scenario.ini
IF=${ECBS_CANIF:-}
BIN=${ECBS_BIN:-build/bin}
[[ -n $IF ]] || {
    echo "$0: ECBS_CANIF is not set: run me through vcan_scripts/vcan-run.sh" >&2
    exit 2
}
[[ -r $cfg ]] || {
    echo "$0: no scenario '$scenario' ($cfg not found)" >&2
    exit 2
}
mkdir -p "$out" || exit 2
base=$out/$name.$mode
log=$base.log
: >"$log"
rm -f "$base.csv" "$base.json" "$base.bms.state" "$base.bms.state.prev" # a run starts from no saved SOC

pids=()
names=()
stop_all() {
    local i rc status=0
    for i in "${!pids[@]}"; do
        kill -TERM "${pids[$i]}" 2>/dev/null
    done
    for i in "${!pids[@]}"; do
        wait "${pids[$i]}"
        rc=$?
        if [[ $rc -ne 0 ]]; then
            echo "$0: ${names[$i]} exited with status $rc (see $log)" >&2
            status=1
        fi
    done
    pids=()
    return $status
}
trap 'stop_all >/dev/null 2>&1; collect' EXIT

# Each program logs to its own file (no process substitution: /dev/fd may be
# missing in the UML guest); collect() merges them into $log, prefixed.
start() { # start NAME CMD...
    local name=$1
    shift
    "$@" >"$base.$name.log" 2>&1 &
    pids+=($!)
    names+=("$name")
}
collect() {
    local n
    for n in ebc gen bms plant; do
        [[ -e $base.$n.log ]] || continue
        sed "s/^/$n: /" "$base.$n.log" >>"$log"
        rm -f "$base.$n.log"
    done
}

# Receivers on $IF registered in the kernel's CAN lists (a program has bound
# its socket and set its filters); without /proc/net/can, a fixed pause.
receivers() {
    local n=0 f
    for f in /proc/net/can/rcvlist_sff /proc/net/can/rcvlist_all; do
        [[ -r $f ]] && n=$((n + $(grep -Ec "^ +$IF +" "$f")))
    done
    echo "$n"
}
before=$(receivers)

# (values in --set have no blanks: the word splitting of ${sets[...]} is intended)
# shellcheck disable=SC2086
start ebc "$BIN/ecbs-ebc" $lock --config "$cfg" ${sets[ebc]} -i "$IF" -q
# shellcheck disable=SC2086
start gen "$BIN/ecbs-gen" $lock --config "$cfg" ${sets[gen]} -i "$IF" -q
# shellcheck disable=SC2086
start bms "$BIN/ecbs-bms" $lock --config "$cfg" ${sets[bms]} -i "$IF" --state-file "$base.bms.state" -q

# Each node has several filters; wait until all three have set theirs (5 s at most).
if [[ -r /proc/net/can/rcvlist_sff ]]; then
    for _ in $(seq 1 100); do
        (($(receivers) >= before + 3 * 3)) && break
        sleep 0.05
    done
    sleep 0.1
else
    sleep 1
fi
for i in "${!pids[@]}"; do
    kill -0 "${pids[$i]}" 2>/dev/null || {
        echo "$0: ${names[$i]} did not start:" >&2
        cat "$base.${names[$i]}.log" >&2
        collect
        exit 1
    }
done

# shellcheck disable=SC2086
"$BIN/ecbs-plant" $lock --config "$cfg" ${sets[plant]} -i "$IF" -t "$base.csv" -j "$base.json" -m "$mode" -n "$name" -q \
    >"$base.plant.log" 2>&1
plant_rc=$?
stop_all
nodes_rc=$?
trap - EXIT
collect
if [[ $plant_rc -ne 0 ]]; then
    echo "$0: $scenario ($mode): ecbs-plant failed with status $plant_rc:" >&2
    grep '^plant: ' "$log" | tail -n 5 >&2
    exit "$plant_rc"
fi
exit "$nodes_rc"
