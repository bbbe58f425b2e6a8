#!/usr/bin/env bash
# check.sh BIN_DIR: the plot-check step of `make test` (on the host): ecbs-plot
# on the lockstep log of stop40 (ecbs-sim --candump) draws a PNG through
# gnuplot; its script carries the Message.Signal [unit] labels and the mode
# change; bad names and bad logs are refused with a message naming them.
set -uo pipefail
# shellcheck source=tools/bench/check-lib.sh
. "$(dirname "${BASH_SOURCE[0]}")/../bench/check-lib.sh"
check_setup plot-check "${1:-}"
log=$out/stop40.log
"$bin/ecbs-sim" -q -c tools/scenarios/stop40.ini --candump "$log" >/dev/null 2>&1 || die "ecbs-sim failed"
# shellcheck disable=SC2054 # a comma joins the signals of one panel
panels=(PLANT_WheelSpeed.FrontWheelSpeed EBC_BrakeCmd.RegenTorqueReq,GEN_Status.TorqueActual GEN_BusStatus.Power)
rm -f "$out/stop40.png"
if "$bin/ecbs-plot" -o "$out/stop40.png" "$log" "${panels[@]}"; then
    magic=$(head -c 8 "$out/stop40.png" | od -An -tx1 | tr -d ' \n')
    [[ $magic == 89504e470d0a1a0a ]] || die "$out/stop40.png is not a PNG ($magic)"
    echo "plot-check: $out/stop40.png, $(wc -c <"$out/stop40.png") bytes"
else
    die "ecbs-plot failed"
fi
"$bin/ecbs-plot" --script "$out/stop40.gp" "$log" "${panels[@]}" || die "--script failed"
for want in 'PLANT_WheelSpeed.\nFrontWheelSpeed [km/h]' "title 'GEN_Status.TorqueActual [Nm]'" \
    "EBC Mode MEDIUM_BRAKING" "set xlabel 'time [s]'"; do
    grep -qF "$want" "$out/stop40.gp" || die "the script lacks: $want"
done
# The mode change is marked where the log has it: the first EBC_BrakeCmd in MEDIUM_BRAKING, as
# ecbs-decode reads it; ecbs-plot's time axis starts at the log's first frame.
t=$("$bin/ecbs-decode" --csv dbc/ecbs.dbc "$log" | awk -F, 'NR == 2 { t0 = $1 }
    $4 == "EBC_BrakeCmd" && $5 == "Mode" && $8 == "MEDIUM_BRAKING" { print $1 - t0; exit }')
grep -q "set arrow from first $(printf '%.6f' "$t")," "$out/stop40.gp" || die "no event line at t = $t s"
msg=$("$bin/ecbs-plot" "$log" EBC_BrakeCmd.Nope 2>&1)
[[ $? -eq 2 && $msg == *EBC_BrakeCmd.Nope* ]] || die "an unknown signal: '$msg'"
printf '(1.0) vcan0 080#00\n(x\n' >"$out/bad.log"
msg=$("$bin/ecbs-plot" "$out/bad.log" EBC_BrakeCmd.Mode 2>&1)
[[ $? -eq 2 && $msg == *"bad.log:2:"* ]] || die "a malformed log: '$msg'"
check_end
