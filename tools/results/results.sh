#!/usr/bin/env bash
# results.sh OUTDIR PAGE - runs the comparison behind docs/RESULTS.md and
# writes the page: every drive cycle x {single-motor baseline, paper ECBS,
# loss-aware ECBS} x {paper, physical profile}, the physical runs again on a
# wet road (locks), the +-30 % sensitivity of the machine parameters on the
# first SENS_EVENTS stops of urban-physical, and one lockstep run on vcan
# (through vcan_scripts/vcan-run.sh) of the sensitivity's loss-aware base run,
# compared byte for byte with the simulator's trace of the same run.
# Every number in the page comes from a run made here; the run summaries and
# the figures' data stay in OUTDIR, the figures (gnuplot PNG) go next to PAGE
# in results/. Exit status 0 only if every run completed and the lockstep
# trace equals the simulator's; the targets' verdicts are in the page.
#
# The runs are independent: tools/results/run_job.sh runs each, RESULTS_JOBS
# at a time (xargs -P), the lockstep run first (the longest) beside the
# simulator runs. No two runs are the same (checked below), and the simulator
# writes a trace only for the one the lockstep run is compared with.
#
# Environment: ECBS_BIN (build/bin), RESULTS_JOBS (nproc: runs at once).
set -uo pipefail
out=${1:?usage: results.sh OUTDIR PAGE}
page=${2:?usage: results.sh OUTDIR PAGE}
export ECBS_BIN=${ECBS_BIN:-build/bin}
BIN=$ECBS_BIN
JOBS=${RESULTS_JOBS:-$(nproc)}
[[ $JOBS =~ ^[1-9][0-9]*$ ]] || {
    echo "results: RESULTS_JOBS=$JOBS: a number of runs at once >= 1 expected" >&2
    exit 2
}
figdir=$(dirname "$page")/results
# the other programs' load when we start (the 1-minute load average): the page says it
load0=$(cut -d' ' -f1 /proc/loadavg)
rm -rf "$out/runs" "$out/times" || exit 2
mkdir -p "$out/runs" "$out/times" "$figdir" || exit 2
t_start=$(date +%s)

cycles="urban-physical highway-physical urban-mixed-physical wmtc1-physical wmtc2-physical wmtc3-physical ftp1-physical hardstop-physical"
allocs="baseline paper loss_aware"
# what each allocation is on the command line
alloc_sets() {
    case $1 in
    baseline) echo "--set ebc.single_motor_baseline=true" ;;
    paper) echo "--set ebc.allocation=paper" ;;
    loss_aware) echo "--set ebc.allocation=loss_aware" ;;
    esac
}
# The paper profile's machines are lossless apart from its constant
# efficiencies: the EBC is told so (it must know the plant's machines).
profile_sets() {
    case $1 in
    physical) echo "" ;;
    paper) echo "--set plant.profile=paper --set vehicle.gen_phase_R_ohm=0 --set vehicle.gen_loss_k1_W_s_per_rad=0 --set vehicle.gen_loss_k2_W_s2_per_rad2=0 --set vehicle.rear_phase_R_ohm=0 --set vehicle.rear_loss_k1_W_s_per_rad=0 --set vehicle.rear_loss_k2_W_s2_per_rad2=0" ;;
    esac
}

# The sensitivity: each machine parameter (and limit) at -30 % and +30 %, on
# the first SENS_EVENTS of urban-physical's 40 identical stops: the gain of
# one allocation over the other is a ratio per stop, so a tenth of the cycle
# carries it at a tenth of the cost (the page compares the base runs' gain
# with the whole cycle's).
sens_params="vehicle.kt_Nm_per_A vehicle.gen_phase_R_ohm vehicle.gen_loss_k1_W_s_per_rad vehicle.gen_loss_k2_W_s2_per_rad2 vehicle.rear_kt_Nm_per_A vehicle.rear_phase_R_ohm vehicle.rear_loss_k1_W_s_per_rad vehicle.rear_loss_k2_W_s2_per_rad2 generator.phase_current_max_A generator.power_max_W ebc.rear_regen_current_max_A"
SENS_CYCLE=urban-physical
SENS_EVENTS=4
sens_short="--set scenario.events=$SENS_EVENTS"
# The lockstep run: the sensitivity's loss-aware base run (both machines
# regenerating, traction, stops: every message of the protocol at work).
lock_name=sens.base.loss_aware

# value of PARAM (SECTION.NAME) in SCENARIO as the programs see it (the
# generator's and the EBC's keys are not the plant's)
param_value() {
    local v prog
    for prog in ecbs-plant ecbs-gen ecbs-ebc; do
        v=$("$BIN/$prog" --config "tools/scenarios/$2.ini" --dump-config 2>/dev/null |
            awk -v k="${1#*.}" -v s="[${1%%.*}]" '$1 == s && $2 == k { print $4; exit }')
        [[ -n $v ]] && {
            echo "$v"
            return
        }
    done
}

# ---- the job list: KIND NAME SCENARIO SETS... ------------------------------
jobs_file=$out/jobs.txt
job() { echo "$*" >>"$jobs_file"; } # one line, single blanks (xargs -L 1 reads it)
: >"$jobs_file"
# (the settings have no blanks: the word splitting of $(alloc_sets ...) and friends is intended)
# shellcheck disable=SC2046,SC2086
{
    job lockstep "$lock_name" "$SENS_CYCLE" $sens_short $(alloc_sets loss_aware)
    for c in $cycles; do
        for a in $allocs; do
            for p in physical paper; do
                job sim "$c.$a.$p.dry" "$c" $(alloc_sets "$a") $(profile_sets "$p")
            done
            job sim "$c.$a.physical.wet" "$c" $(alloc_sets "$a") --set plant.surface=wet
        done
    done
    job sim sens.base.paper "$SENS_CYCLE" $sens_short $(alloc_sets paper)
    job sim-trace "$lock_name" "$SENS_CYCLE" $sens_short $(alloc_sets loss_aware)
    for k in $sens_params; do
        v=$(param_value "$k" "$SENS_CYCLE")
        [[ -n $v ]] || {
            echo "results: cannot read $k of $SENS_CYCLE" >&2
            exit 1
        }
        for f in 0.7 1.3; do
            nv=$(awk -v v="$v" -v f="$f" 'BEGIN { printf "%.6g", v * f }')
            for a in paper loss_aware; do
                job sim "sens.$k.$f.$a" "$SENS_CYCLE" $sens_short $(alloc_sets "$a") --set "$k=$nv"
            done
        done
    done
}
# No simulator run twice: the same scenario and settings under two names is a mistake in the list above.
dup=$(awk '$1 != "lockstep" { k = $3; for (i = 4; i <= NF; i++) k = k " " $i; if (k in seen) print seen[k] " = " $2; seen[k] = $2 }' "$jobs_file")
[[ -z $dup ]] || {
    echo "results: the same run twice in the job list: $dup" >&2
    exit 1
}
njobs=$(grep -vc '^lockstep ' "$jobs_file")
echo "results: $njobs simulator runs and one lockstep run on vcan, $JOBS at a time"

xargs -P "$JOBS" -L 1 tools/results/run_job.sh "$out" <"$jobs_file"
t_runs=$(date +%s)
# every run's exit status (run_job.sh has said why a run failed); a simulator failure ends it here
status_of() { [[ -s $out/times/$2.$1 ]] && awk '{ print $3 }' "$out/times/$2.$1" || echo "none"; }
sim_fails=0
while read -r kind name _; do
    [[ $kind == lockstep || $(status_of "$kind" "$name") == 0 ]] || sim_fails=$((sim_fails + 1))
done <"$jobs_file"
((sim_fails == 0)) || {
    echo "results: $sim_fails simulator runs failed" >&2
    exit 1
}

# ---- the lockstep run against the simulator's trace ------------------------
lock_csv=$out/$lock_name.lockstep-vcan.csv sim_csv=$out/$lock_name.sim.csv
lock_ok=no
if [[ $(status_of lockstep "$lock_name") != 0 ]]; then
    lock_msg="the lockstep run failed: $(tail -n 3 "$out/lockstep.log" | tr '\n' ' ')"
elif cmp -s "$lock_csv" "$sim_csv"; then
    lock_ok=yes
    lock_msg="byte-identical ($(wc -l <"$sim_csv") lines)"
else
    lock_msg="DIFFERENT: $(cmp "$lock_csv" "$sim_csv" 2>&1 | head -n1)"
fi
echo "results: lockstep $lock_name on vcan vs ecbs-sim: $lock_msg"

# ---- tables ---------------------------------------------------------------
# one line per run: name key=value ... (the summary's numbers)
for j in "$out"/runs/*.json; do
    n=$(basename "$j" .json)
    printf '%s %s\n' "$n" "$(sed 's/[{}"]//g; s/: /=/g; s/, / /g' "$j")"
done >"$out/runs.txt"

# where the time went: wall and CPU seconds per group of runs (OUTDIR/times/NAME.KIND: WALL CPU STATUS)
timing=$(awk -v jobs="$JOBS" -v load0="$load0" -v wall="$((t_runs - t_start))" '
    FNR == 1 { f = FILENAME; sub(/.*\//, "", f); g = f ~ /\.lockstep$/ ? "lock" : (f ~ /^sens\./ ? "sens" : "grid") }
    { n[g]++; w[g] += $1; c[g] += $2; ct += $2 }
    END {
        printf "%d grid runs (%.0f CPU s), %d sensitivity runs (%.0f CPU s), the lockstep run (%.0f s wall, %.0f CPU s); ", \
            n["grid"], c["grid"], n["sens"], c["sens"], w["lock"], c["lock"]
        printf "%d at a time: %d s wall, %.0f CPU s, load average %s at the start\n", jobs, wall, ct, load0
    }' "$out"/times/*) || exit 1
echo "results: $timing"

tools/results/page.sh "$out" "$figdir" "$page" "$cycles" "$sens_params" "$SENS_CYCLE" "$SENS_EVENTS" \
    "$lock_name" "$lock_ok" "$lock_msg" "$timing" || exit 1
t_end=$(date +%s)
echo "results: wrote $page and $figdir/*.png in $((t_end - t_start)) s (the page and figures $((t_end - t_runs)) s)"
[[ $lock_ok == yes ]]
