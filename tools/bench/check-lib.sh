# shellcheck shell=bash
# tools/bench/check-lib.sh - what the bench tools' check steps of `make test`
# (tools/monitor, tools/plot and tools/replay check.sh) share. Sourced, not run.
#
# check_setup NAME [BIN_DIR]: bin=BIN_DIR (default build/bin), out=$BUILD/NAME
# (BUILD default build; made, exit 2 if it cannot be), fail=0. From then on
# die MSG prints "NAME: FAIL: MSG" and sets fail=1: the check goes on, so that
# one run names every failure. check_end prints "NAME: ok" if nothing failed
# and exits with $fail.
# shellcheck disable=SC2034 # bin and out are the sourcing script's
check_setup() {
    check_name=$1
    bin=${2:-build/bin}
    out=${BUILD:-build}/$1
    mkdir -p "$out" || exit 2
    fail=0
}

die() {
    echo "$check_name: FAIL: $*"
    fail=1
}

check_end() {
    [[ $fail -eq 0 ]] && echo "$check_name: ok"
    exit "$fail"
}
