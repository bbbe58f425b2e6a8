# shellcheck shell=bash
# bench_lib.sh - helpers of the benchmark scripts of tools/bench_suite/, sourced
# after the script has set $prog (the name its messages start with).

say() { echo "$prog: $*" >&2; }
# fail MSG: the message and exit 1 (a run failed)
fail() {
    echo "$prog: FAILED: $*" >&2
    exit 1
}

now_s() { date +%s.%N; }
# sub A B: A - B, 3 decimals (ms). div A B: A / B (0 when B is 0).
sub() { awk -v a="$1" -v b="$2" 'BEGIN { printf "%.3f", a - b }'; }
div() { awk -v a="$1" -v b="$2" 'BEGIN { if (b == 0) print 0; else printf "%.6g", a / b }'; }

# json_num FILE KEY: a number field of a one-line summary JSON.
json_num() {
    sed -n "s/.*\"$2\": *\(-\?[0-9.eE+-]*\).*/\1/p" "$1" | head -n1
}

# set_args_from "NAME=VALUE ...": the array set_args of --set options, one per word. (No process
# substitution: the UML guest has no /dev/fd.)
set_args_from() {
    local s
    set_args=()
    for s in $1; do
        set_args+=(--set "$s")
    done
}

# The background programs of a vcan part, by name: NAME -> PID. stop_one NAME: SIGTERM and wait for
# it; stop_all: every one still listed (the scripts' EXIT trap).
declare -A bg_pid=()
stop_one() {
    kill -TERM "${bg_pid[$1]}" 2>/dev/null
    wait "${bg_pid[$1]}" 2>/dev/null
    unset "bg_pid[$1]"
}
stop_all() {
    local n
    for n in "${!bg_pid[@]}"; do stop_one "$n"; done
}

# dispatch "$@": the command line every bench script takes. `--vcan DIR` (what vcan-run.sh runs inside
# the guest) runs the script's vcan_part DIR and exits with its status; no argument returns to the host
# part; anything else is a usage error (exit 2).
dispatch() {
    if [[ ${1:-} == --vcan ]]; then
        [[ $# -eq 2 && -n ${ECBS_CANIF:-} ]] || fail "--vcan DIR is run by vcan-run.sh (ECBS_CANIF unset)"
        vcan_part "$2"
        exit $?
    fi
    [[ $# -eq 0 ]] || {
        echo "usage: tools/bench_suite/${0##*/}   (settings: see the header)" >&2
        exit 2
    }
}

# The extra load of the targets' condition (ECBS_BENCH_RT_LOAD=build): a `nice -n 19 make -j1` of
# this tree, into its own build directory, looping on the host while a vcan run measures. On a host
# with two or more CPUs it runs on the last one and the guest (ECBS_UML_CPUS) on the first: the
# build "on the other core". Unpinned, the host put the build's compilers on the CPU of the guest's
# processes often enough to stop the whole guest for 25 to 85 ms (docs/VCAN.md, "The guest on a
# busy host").
# extra_load_check VALUE: fail unless none or build. extra_load_start VALUE DIR: start it (build) in DIR, or
# nothing (none). extra_load_stop: stop it, wait for it, remove its directory.
extra_load_check() {
    [[ $1 == none || $1 == build ]] || fail "ECBS_BENCH_RT_LOAD='$1': none or build"
}
extra_load_pid=''
extra_load_dir=''
extra_load_cpus() { # the CPU list the load runs on: the last CPU, or nothing on a 1-CPU host
    local n
    n=$(nproc 2>/dev/null || echo 1)
    ((n >= 2)) && command -v taskset >/dev/null && echo $((n - 1))
}
extra_load_start() {
    [[ $1 == build ]] || return 0
    extra_load_dir=$2
    local pin=() cpus
    cpus=$(extra_load_cpus)
    [[ -n $cpus ]] && pin=(taskset -c "$cpus")
    say "load: nice -n 19 make -j1 of this tree, looping${cpus:+ on CPU $cpus}"
    (
        while :; do
            "${pin[@]}" nice -n 19 make -s -j1 BUILD="$extra_load_dir" all >/dev/null 2>&1
            rm -rf "$extra_load_dir"
        done
    ) &
    extra_load_pid=$!
}
# guest_placement LOAD PRIORITY: the ECBS_UML_* settings (vcan-run.sh) of a measured run: with the
# build load on a host of two or more CPUs the guest on CPU 0; with PRIORITY > 0 (the daemons'
# SCHED_FIFO inside the guest) the guest's processes at host SCHED_FIFO PRIORITY too, since a
# priority inside the guest orders the guest's own processes only. Prints VAR=VALUE words for env.
guest_placement() {
    local cpus
    cpus=$( [[ $1 == build ]] && extra_load_cpus)
    echo "ECBS_UML_CPUS=${cpus:+0} ECBS_UML_FIFO=$2"
}
extra_load_stop() {
    [[ -n $extra_load_pid ]] || return 0
    kill -- -"$extra_load_pid" 2>/dev/null || kill "$extra_load_pid" 2>/dev/null
    pkill -P "$extra_load_pid" 2>/dev/null
    wait "$extra_load_pid" 2>/dev/null
    rm -rf "$extra_load_dir"
    extra_load_pid=
}
