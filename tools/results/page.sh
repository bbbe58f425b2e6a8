#!/usr/bin/env bash
# page.sh OUTDIR FIGDIR PAGE CYCLES SENS_PARAMS SENS_CYCLE SENS_EVENTS LOCK_NAME LOCK_OK LOCK_MSG TIMING
# (called by results.sh): OUTDIR/runs.txt (one line per run: NAME key=value
# ...) -> the figures' data, the gnuplot PNGs in FIGDIR and the page PAGE.
# Derived numbers, each defined in the page where it appears:
#   recovered share   energy_Wh / brake_kinetic_Wh
#   range gain (km)   energy_Wh / consumption_Wh_per_km (eq. 10 with the
#                     consumption measured on that run)
#   range improvement 100 * energy_Wh / (drive_energy_Wh - energy_Wh), %
set -uo pipefail
[[ $# -eq 11 ]] || {
    echo "usage: page.sh OUTDIR FIGDIR PAGE CYCLES SENS_PARAMS SENS_CYCLE SENS_EVENTS LOCK_NAME LOCK_OK LOCK_MSG TIMING" >&2
    exit 2
}
out=$1 figdir=$2 page=$3 cycles=$4 sens=$5 sens_cycle=$6 sens_events=$7 lock_name=$8 lock_ok=$9
lock_msg=${10} timing=${11}
figrel=results

# ---- figure data ----------------------------------------------------------
awk -v cycles="$cycles" -v sens="$sens" -v sc="$sens_cycle" -v out="$out" '
{ n = $1; for (i = 2; i <= NF; i++) { split($i, kv, "="); V[n, kv[1]] = kv[2] } }
END {
    nc = split(cycles, C, " ")
    f = out "/energy.csv"
    print "cycle,baseline_Wh,paper_Wh,loss_aware_Wh,bound_Wh" > f
    for (i = 1; i <= nc; i++) {
        c = C[i]; lbl = c; sub(/-physical$/, "", lbl)
        printf "%s,%.3f,%.3f,%.3f,%.3f\n", lbl, V[c ".baseline.physical.dry", "energy_Wh"], V[c ".paper.physical.dry", "energy_Wh"], \
            V[c ".loss_aware.physical.dry", "energy_Wh"], V[c ".loss_aware.physical.dry", "lossless_bound_Wh"] > f
    }
    f = out "/sensitivity.csv"
    print "param,minus_gain_pct,plus_gain_pct" > f
    ns = split(sens, S, " ")
    base = 100 * (V["sens.base.loss_aware", "energy_Wh"] / V["sens.base.paper", "energy_Wh"] - 1)
    for (i = 1; i <= ns; i++) {
        k = S[i]; lbl = k; sub(/^[a-z]+\./, "", lbl)
        gm = 100 * (V["sens." k ".0.7.loss_aware", "energy_Wh"] / V["sens." k ".0.7.paper", "energy_Wh"] - 1)
        gp = 100 * (V["sens." k ".1.3.loss_aware", "energy_Wh"] / V["sens." k ".1.3.paper", "energy_Wh"] - 1)
        printf "%s,%.2f,%.2f\n", lbl, gm, gp > f
    }
    printf "%.2f\n", base > (out "/sensitivity_base.txt")
}' "$out/runs.txt" || exit 1

gnuplot -e "data='$out/energy.csv'; out='$figdir/energy.png'" tools/results/energy.gp || exit 1
gnuplot -e "data='$out/sensitivity.csv'; out='$figdir/sensitivity.png'; base=$(cat "$out/sensitivity_base.txt"); runs='$sens_cycle, its first $sens_events stops'" \
    tools/results/sensitivity.gp || exit 1

# ---- the page ---------------------------------------------------------------
awk -v cycles="$cycles" -v sens="$sens" -v sc="$sens_cycle" -v sev="$sens_events" -v figrel="$figrel" \
    -v lock_name="$lock_name" -v lock_ok="$lock_ok" -v lock_msg="$lock_msg" -v timing="$timing" \
    -f tools/results/page.awk "$out/runs.txt" >"$page.tmp" && mv "$page.tmp" "$page"
