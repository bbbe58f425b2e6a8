#!/usr/bin/env bash
# run_job.sh OUTDIR KIND NAME SCENARIO [SETS...] - one run behind
# docs/RESULTS.md; results.sh starts them through xargs, nproc at a time.
# SCENARIO is a file of tools/scenarios/ without .ini, SETS are --set
# SECTION.NAME=VALUE pairs. KIND is one of
#   sim        ecbs-sim: the summary OUTDIR/runs/NAME.json (no trace: the
#              page needs only the summary)
#   sim-trace  the same, and the per-tick trace OUTDIR/NAME.sim.csv (the
#              lockstep run's reference)
#   lockstep   the real daemons in lockstep on vcan (tools/demo/run-scenario.sh
#              through vcan_scripts/vcan-run.sh): OUTDIR/NAME.lockstep-vcan.csv
#              and .json, its messages in OUTDIR/lockstep.log
# Each run also writes OUTDIR/times/NAME.KIND: "WALL_s CPU_s STATUS", its wall
# time, the user + system time of its processes (the runner's and UML's
# included) and its exit status. Exit status: the run's; a failed run says so on stderr.
# Environment: ECBS_BIN (build/bin).
set -uo pipefail
[[ $# -ge 4 ]] || {
    echo "usage: run_job.sh OUTDIR sim|sim-trace|lockstep NAME SCENARIO [--set SECTION.NAME=VALUE]..." >&2
    exit 2
}
out=$1 kind=$2 name=$3 scen=$4
shift 4
BIN=${ECBS_BIN:-build/bin}
cfg=tools/scenarios/$scen.ini
mkdir -p "$out/runs" "$out/times" || exit 2

case $kind in
sim) cmd=("$BIN/ecbs-sim" -q -c "$cfg" "$@" -n "$name" -j "$out/runs/$name.json") log=$out/runs/$name.log ;;
sim-trace)
    cmd=("$BIN/ecbs-sim" -q -c "$cfg" "$@" -n "$name" -j "$out/runs/$name.json" -t "$out/$name.sim.csv")
    log=$out/runs/$name.log
    ;;
lockstep)
    cmd=(vcan_scripts/vcan-run.sh -- tools/demo/run-scenario.sh "$@" --name "$name" "$scen" "$out")
    log=$out/lockstep.log
    ;;
*)
    echo "run_job.sh: unknown kind '$kind' (sim, sim-trace or lockstep)" >&2
    exit 2
    ;;
esac

# bash's time keyword: wall, then user and system time of the command and of every child it waited for
TIMEFORMAT='%R %U %S'
{ time "${cmd[@]}" >"$log" 2>&1; } 2>"$out/times/$name.$kind.raw"
rc=$?
awk -v rc="$rc" '{ printf "%s %.2f %d\n", $1, $2 + $3, rc }' "$out/times/$name.$kind.raw" >"$out/times/$name.$kind" &&
    rm -f "$out/times/$name.$kind.raw"
if ((rc != 0)); then
    echo "results: $kind $name failed (exit $rc): $(grep -v 'no --state-file' "$log" | tail -n 3 | tr '\n' ' ')" >&2
    exit 1
fi
exit 0
