#!/usr/bin/env bash
# sim_same.sh - do two ecbs-sim builds give the same results? Runs both on every
# scenario of tools/scenarios/ (or the ones named) and compares, byte for byte
# with cmp, each run's trace, summary, stdout and bus log. For changes that must
# not change a result (speed work): exit 0 only if every file is identical.
# stderr is compared without its timing line ("... s wall: ...x real time").
# With SIM_SAME_CANDUMP=1 the bus logs too (about 1 GB for all scenarios).
#
#   tools/sim/sim_same.sh BEFORE_BIN AFTER_BIN [SCENARIO...]
#
# The files go to $SIM_SAME_DIR (default build/sim-same/).
set -u
usage() {
    echo "Usage: $0 BEFORE_ECBS_SIM AFTER_ECBS_SIM [SCENARIO...]"
    echo "  SCENARIO: a name of tools/scenarios/ without .ini (default: all of them)"
    echo "Exit status: 0 all identical, 1 a file differs, 2 bad usage."
}
if [[ ${1:-} == -h || ${1:-} == --help ]]; then
    usage
    exit 0
fi
[[ $# -ge 2 ]] || { usage >&2; exit 2; }
before=$1 after=$2
shift 2
for b in "$before" "$after"; do
    [[ -x $b ]] || { echo "$0: $b: not an executable" >&2; exit 2; }
done
dir=${SIM_SAME_DIR:-build/sim-same}
mkdir -p "$dir" || exit 2
if [[ $# -eq 0 ]]; then
    set -- $(cd tools/scenarios && ls *.ini | sed 's/\.ini$//')
fi
fail=0 n=0
for s in "$@"; do
    ini=tools/scenarios/$s.ini
    [[ -f $ini ]] || { echo "$0: $ini: no such scenario" >&2; exit 2; }
    for side in before after; do
        bin=$before
        [[ $side == after ]] && bin=$after
        bus=()
        [[ ${SIM_SAME_CANDUMP:-0} == 1 ]] && bus=(--candump "$dir/$s.$side.log")
        "$bin" -c "$ini" -t "$dir/$s.$side.csv" -j "$dir/$s.$side.json" "${bus[@]}" \
            >"$dir/$s.$side.out" 2>"$dir/$s.$side.err.raw"
        echo "exit $?" >>"$dir/$s.$side.out"
        grep -v ' s wall: .*x real time' "$dir/$s.$side.err.raw" >"$dir/$s.$side.err"
    done
    files=(csv json out err)
    [[ ${SIM_SAME_CANDUMP:-0} == 1 ]] && files+=(log)
    for f in "${files[@]}"; do
        if ! cmp -s "$dir/$s.before.$f" "$dir/$s.after.$f"; then
            echo "sim_same: $s: the .$f files differ ($dir/$s.before.$f, $dir/$s.after.$f)"
            fail=1
        fi
    done
    [[ -s $dir/$s.before.csv ]] || { echo "sim_same: $s: empty trace"; fail=1; }
    n=$((n + 1))
done
if [[ $fail -ne 0 ]]; then
    echo "sim_same: DIFFERENT"
    exit 1
fi
echo "sim_same: $n scenarios: ${files[*]} identical"
