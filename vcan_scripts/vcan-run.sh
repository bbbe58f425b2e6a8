#!/usr/bin/env bash
# vcan-run.sh [-i IFNAME] [--] CMD [ARGS...]
#
# Run CMD where the virtual CAN interface IFNAME (default vcan0) exists and is
# up, and return CMD's exit status. Natively when this kernel can make vcan
# (the interface already exists and is up, or we are root and modprobe vcan +
# ip link add work); otherwise inside a User-Mode Linux guest whose root is
# the host filesystem, so CMD sees the same files, working directory and
# programs. One line on stderr says which way it ran.
#
# CMD gets ECBS_CANIF=IFNAME, stdin from /dev/null, the caller's working
# directory and (under UML) PATH, HOME, locale, TMPDIR and every CI* / ECBS_*
# variable. Its stdout and stderr stream live to ours.
#
# Environment:
#   ECBS_VCAN_TIMEOUT  overall limit in seconds (default 1200); on expiry CMD
#                      (or the whole guest) is killed and we exit 124
#   ECBS_VCAN_MODE     auto (default), native or uml: force one way
#   ECBS_UML_MEM       guest memory (default 512M)
#   ECBS_UML_RMEM      guest net.core.rmem_default/rmem_max in bytes
#                      (default 16 MiB; see uml-init.sh for why)
#   ECBS_VCAN_VERBOSE  1: also print the guest's boot time
#   ECBS_UML_CPUS      host CPUs the guest runs on (taskset -c list, e.g. 0);
#                      empty (default): wherever the host puts it
#   ECBS_UML_FIFO      1..99: the guest's processes at host SCHED_FIFO with
#                      this priority (chrt -f); 0 (default): the host's default
#                      class. Priorities inside the guest order the guest's own
#                      processes only; to the host the whole guest is these
#                      processes (docs/VCAN.md, "The guest on a busy host")
#
# Exit status: CMD's; 2 for a usage error or an invalid interface name;
# 124 on timeout; 125 when no vcan could be provided (the message names what
# is missing) or the guest died before CMD finished.
set -uo pipefail

here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
# shellcheck source=vcan_scripts/vcan-lib.sh
. "$here/vcan-lib.sh"

prog=vcan-run
# die MESSAGE [STATUS]
die() {
    echo "$prog: $1" >&2
    exit "${2:-125}"
}

usage() {
    echo "usage: vcan-run.sh [-i IFNAME] [--] CMD [ARGS...]" >&2
    exit 2
}

ifname=vcan0
while [[ $# -gt 0 ]]; do
    case $1 in
    -i)
        [[ $# -ge 2 ]] || usage
        ifname=$2
        shift 2
        ;;
    -i*)
        ifname=${1#-i}
        shift
        ;;
    -h | --help) usage ;;
    --)
        shift
        break
        ;;
    -*) die "unknown option '$1'" 2 ;;
    *) break ;;
    esac
done
[[ $# -ge 1 ]] || usage
valid_ifname "$ifname" || die "$(ifname_error "$ifname")" 2

timeout_s=${ECBS_VCAN_TIMEOUT:-1200}
[[ $timeout_s =~ ^[0-9]+$ && $timeout_s -gt 0 ]] ||
    die "ECBS_VCAN_TIMEOUT='$timeout_s' is not a positive number of seconds" 2
mode=${ECBS_VCAN_MODE:-auto}
case $mode in
auto | native | uml) ;;
*) die "ECBS_VCAN_MODE='$mode' (use auto, native or uml)" 2 ;;
esac
uml_mem=${ECBS_UML_MEM:-512M}
[[ $uml_mem =~ ^[0-9]+[KkMmGg]?$ ]] || die "ECBS_UML_MEM='$uml_mem' (use e.g. 512M)" 2
uml_rmem=${ECBS_UML_RMEM:-16777216}
[[ $uml_rmem =~ ^[0-9]+$ && $uml_rmem -ge 4096 ]] || die "ECBS_UML_RMEM='$uml_rmem' (bytes, e.g. 16777216)" 2

uml_cpus=${ECBS_UML_CPUS:-}
[[ -z $uml_cpus || $uml_cpus =~ ^[0-9]+([,-][0-9]+)*$ ]] || die "ECBS_UML_CPUS='$uml_cpus' (a CPU list, e.g. 0 or 0-1)" 2
uml_fifo=${ECBS_UML_FIFO:-0}
[[ $uml_fifo =~ ^([0-9]|[1-9][0-9])$ ]] || die "ECBS_UML_FIFO='$uml_fifo' (0, or a priority 1..99)" 2

command -v timeout >/dev/null 2>&1 || die "'timeout' not found: install coreutils"

# ---------------------------------------------------------------------------
# Clean-up: whatever we made goes away on every exit path.
jobdir=
created_if=
child=
umid=
# shellcheck disable=SC2317 # run from the traps
cleanup() {
    if [[ -n $child ]]; then
        kill -TERM "$child" 2>/dev/null
        wait "$child" 2>/dev/null
        reap_group "$child"
    fi
    [[ -n $jobdir ]] && reap_uml
    [[ -n $jobdir ]] && rm -rf "$jobdir"
    [[ -n $created_if ]] && ip link delete dev "$created_if" 2>/dev/null
}
trap cleanup EXIT
# A signal stops the child (timeout forwards it to CMD or UML), then we exit
# 128 + signal number, as a shell would.
trap 'cleanup; trap - EXIT; exit 130' INT
trap 'cleanup; trap - EXIT; exit 143' TERM
trap 'cleanup; trap - EXIT; exit 129' HUP

# reap_group PGID: end whatever is left in the process group timeout made
# for CMD (it is the group leader, so the group id is its pid). When timeout
# stops UML, a UML helper process can stay behind ptrace-stopped (state T,
# deaf to SIGTERM) holding our output fifos open; natively, CMD may have left
# background children. TERM (and CONT, for stopped ones), then KILL.
reap_group() {
    kill -0 -- "-$1" 2>/dev/null || return 0
    kill -TERM -- "-$1" 2>/dev/null
    kill -CONT -- "-$1" 2>/dev/null
    local _
    for _ in 1 2 3 4 5 6 7 8 9 10; do
        kill -0 -- "-$1" 2>/dev/null || return 0
        sleep 0.1
    done
    kill -KILL -- "-$1" 2>/dev/null
}

# reap_uml: UML makes itself a session leader, so its helper processes are
# out of timeout's group, and when it is stopped by a signal a helper can
# stay behind ptrace-stopped (state T, deaf to SIGTERM) holding our output
# fifos open. The launcher wrote the main process's pid, which is also the
# session id of every helper; kill the members of that session whose command
# line names this run's job directory.
reap_uml() {
    local pidfile=$jobdir/uml.pid sid m
    [[ -r $pidfile ]] || return 0
    sid=$(cat "$pidfile")
    [[ $sid =~ ^[0-9]+$ ]] || return 0
    for m in $(pgrep -s "$sid" 2>/dev/null); do
        if { tr '\0' ' ' <"/proc/$m/cmdline"; } 2>/dev/null | grep -qF "uml_dir=$jobdir/uml "; then
            kill -KILL "$m" 2>/dev/null
        fi
    done
}

# wait_relays PID...: wait for the output relays, at most 5 s after the
# guest is gone (a stray writer must not hang us), then stop them.
wait_relays() {
    local _ p alive
    for _ in $(seq 1 50); do
        alive=
        for p in "$@"; do
            kill -0 "$p" 2>/dev/null && alive=1
        done
        [[ -z $alive ]] && break
        sleep 0.1
    done
    kill "$@" 2>/dev/null
    wait "$@" 2>/dev/null
}

# run_bg CMD...: start CMD under timeout in the background and wait for it,
# so that our signal traps run while it is going. Sets $rc.
run_bg() {
    timeout -k 10 "$timeout_s" "$@" </dev/null &
    child=$!
    wait "$child"
    rc=$?
    reap_group "$child"
    child=
}

# ---------------------------------------------------------------------------
# Native: usable when the interface exists as a CAN link and is up, or when we
# can make it so.
native_reason=
native_setup() {
    if ! command -v ip >/dev/null 2>&1; then
        native_reason="'ip' not found (install iproute2)"
        return 1
    fi
    if ip link show dev "$ifname" >/dev/null 2>&1; then
        if ! is_can_link "$ifname"; then
            die "interface $ifname exists and is not a CAN interface" 2
        fi
        is_link_up "$ifname" && return 0
        if [[ $(id -u) -ne 0 ]]; then
            native_reason="$ifname is down and bringing it up needs root"
            return 1
        fi
        ip link set up dev "$ifname" 2>/dev/null && return 0
        native_reason="cannot bring up $ifname"
        return 1
    fi
    if [[ $(id -u) -ne 0 ]]; then
        if kernel_has_vcan; then
            native_reason="$ifname does not exist and creating it needs root (sudo vcan_scripts/vcan.sh up $ifname)"
        else
            native_reason="this kernel ($(uname -r)) has no vcan module"
        fi
        return 1
    fi
    modprobe vcan 2>/dev/null
    local err
    if ! err=$(ip link add dev "$ifname" type vcan 2>&1); then
        native_reason="this kernel cannot create vcan (ip link add $ifname type vcan: ${err//$'\n'/ })"
        return 1
    fi
    created_if=$ifname
    if ! ip link set up dev "$ifname" 2>/dev/null; then
        native_reason="created $ifname but cannot bring it up"
        return 1
    fi
    return 0
}

run_native() {
    echo "$prog: native ($ifname)" >&2
    ECBS_CANIF=$ifname run_bg "$@"
    [[ $rc -eq 124 ]] && echo "$prog: timed out after ${timeout_s} s: $1" >&2
    exit "$rc"
}

# ---------------------------------------------------------------------------
# User-Mode Linux.
uml_bin=/usr/bin/linux.uml
uml_reason=
uml_check() {
    if [[ ! -x $uml_bin ]]; then
        if [[ $(dpkg --print-architecture 2>/dev/null || uname -m) != amd64 && $(uname -m) != x86_64 ]]; then
            uml_reason="$uml_bin not found (user-mode-linux is packaged for amd64 only; on $(uname -m) use a kernel with vcan)"
        else
            uml_reason="$uml_bin not found (install user-mode-linux)"
        fi
        return 1
    fi
    uml_ver=$("$uml_bin" --version 2>/dev/null | head -n1)
    if [[ ! $uml_ver =~ ^[0-9]+\.[0-9]+ ]]; then
        uml_reason="$uml_bin --version gave '$uml_ver', not a kernel version"
        return 1
    fi
    uml_short=${BASH_REMATCH[0]}
    moddir=/usr/lib/uml/modules/$uml_ver/kernel
    local m
    for m in net/can/can.ko net/can/can-raw.ko net/can/can-bcm.ko net/can/can-gw.ko \
        drivers/net/can/dev/can-dev.ko drivers/net/can/vcan.ko; do
        if [[ ! -r $moddir/$m ]]; then
            uml_reason="$moddir/$m not found (user-mode-linux without the CAN modules?)"
            return 1
        fi
    done
    local t
    for t in insmod:kmod ip:iproute2 stty:coreutils cc:gcc; do
        if ! command -v "${t%%:*}" >/dev/null 2>&1; then
            uml_reason="'${t%%:*}' not found (install ${t#*:})"
            return 1
        fi
    done
    return 0
}

# The kernel command line splits on spaces, so the job directory's path must
# be plain; fall back to /tmp if TMPDIR is not.
make_jobdir() {
    local base=${TMPDIR:-/tmp}
    [[ $base =~ ^/[A-Za-z0-9/._-]*$ && -d $base && -w $base ]] || base=/tmp
    jobdir=$(mktemp -d "$base/ecbs-vcan-run.XXXXXX") || die "cannot make a temp directory in $base"
}

# The guest runs run.sh with an empty environment: it restores what CMD needs.
write_run_script() {
    local v
    {
        echo '# generated by vcan-run.sh'
        for v in PATH HOME USER LOGNAME SHELL LANG LANGUAGE TZ TMPDIR TERM $(compgen -e | grep -E '^(LC_[A-Z]+|CI|CI_[A-Za-z0-9_]+|ECBS_[A-Za-z0-9_]+)$'); do
            [[ -n ${!v+set} ]] && printf 'export %s=%q\n' "$v" "${!v}"
        done
        printf 'export ECBS_CANIF=%q\n' "$ifname"
        printf 'export GLIBC_TUNABLES=%q\n' "$uml_glibc_tunables"
        printf 'cd %q || exit 125\n' "$PWD"
        echo 'unset OLDPWD'
        printf 'exec'
        printf ' %q' "$@"
        printf '\n'
    } >"$jobdir/run.sh"
    printf 'IFNAME=%q\nMODDIR=%q\nRMEM=%q\n' "$ifname" "$moddir" "$uml_rmem" >"$jobdir/job.conf"
    cp "$here/uml-init.sh" "$jobdir/init.sh" && chmod +x "$jobdir/init.sh"
}

# UML 6.1 cannot restore its guests' FPU state on hosts with a larger XSAVE
# area than its own buffer (AVX-512 CPUs): the guest's init dies with "ptrace
# set fp regs failed, errno = 14". uml-xstate.c, preloaded into the UML
# process, steers it to the FXSAVE path that works everywhere (see its
# comment). It is built per job: a few tens of milliseconds.
# The FXSAVE path keeps a guest process's SSE and AVX registers but not its
# AVX-512 ones (bash dies in an EVEX string function at its first fork), so
# the guest's glibc is told not to use AVX-512. The programs we build are
# plain x86-64 and use none. init gets it from the kernel command line,
# run.sh exports it again (it starts with an empty environment).
uml_glibc_tunables=glibc.cpu.hwcaps=-AVX512F,-AVX512VL,-AVX512BW,-AVX512DQ,-AVX512CD,-AVX512_VBMI,-AVX512_VBMI2,-AVX512_BITALG,-AVX512_VPOPCNTDQ,-AVX512_IFMA,-AVX512_VNNI,-AVX512_FP16,-AVX512_BF16

build_xstate_shim() {
    local err
    if ! err=$(cc -std=c11 -O2 -shared -fPIC -o "$jobdir/uml-xstate.so" "$here/uml-xstate.c" -ldl 2>&1); then
        die "cannot build $here/uml-xstate.c for the UML guest: ${err//$'\n'/ }"
    fi
}

run_uml() {
    make_jobdir
    write_run_script "$@"
    build_xstate_shim
    mkfifo "$jobdir/out" "$jobdir/err" || die "cannot make fifos in $jobdir"
    # Relay through fifos instead of handing UML our own stdout/stderr: UML
    # makes its channel fds non-blocking, which would leak O_NONBLOCK to the
    # caller's terminal or pipe.
    cat <"$jobdir/out" &
    local cat_out=$!
    cat <"$jobdir/err" >&2 &
    local cat_err=$!
    echo "$prog: user-mode-linux $uml_short ($ifname)" >&2
    local t0
    t0=$(date +%s.%N)
    umid=ecbs-$$-$RANDOM
    # Where and at what host priority the guest runs (ECBS_UML_CPUS, ECBS_UML_FIFO):
    # taskset and chrt exec UML in turn, so the recorded pid stays UML's.
    local uml_place=()
    if [[ -n $uml_cpus ]]; then
        command -v taskset >/dev/null 2>&1 || die "ECBS_UML_CPUS: 'taskset' not found (util-linux)"
        uml_place+=(taskset -c "$uml_cpus")
    fi
    if ((uml_fifo > 0)); then
        command -v chrt >/dev/null 2>&1 || die "ECBS_UML_FIFO: 'chrt' not found (util-linux)"
        uml_place+=(chrt -f "$uml_fifo")
    fi
    # con0 (the kernel console and UML's own chatter) goes to a log we show
    # only if the guest fails; con1/con2 are the guest's stdout/stderr.
    # The launcher records UML's pid (exec keeps it) for reap_uml.
    # shellcheck disable=SC2016 # $0/$$ expand in the launcher, not here
    run_bg bash -c 'echo $$ >"$0/uml.pid" && LD_PRELOAD="$0/uml-xstate.so" exec "$@"' "$jobdir" \
        "${uml_place[@]}" "$uml_bin" "mem=$uml_mem" rootfstype=hostfs rootflags=/ rw \
        "init=$jobdir/init.sh" quiet "uml_dir=$jobdir/uml" "umid=$umid" \
        "GLIBC_TUNABLES=$uml_glibc_tunables" \
        con=null con0=null,fd:1 con1=null,fd:3 con2=null,fd:4 \
        "ECBS_JOB=$jobdir" \
        3>"$jobdir/out" 4>"$jobdir/err" >"$jobdir/console.log" 2>&1
    reap_uml
    wait_relays "$cat_out" "$cat_err"
    if [[ ${ECBS_VCAN_VERBOSE:-0} == 1 && -r $jobdir/ready ]]; then
        echo "$prog: guest up in $(awk -v a="$t0" -v b="$(cat "$jobdir/ready")" 'BEGIN { printf "%.2f", b - a }') s" >&2
    fi
    if [[ $rc -eq 124 ]]; then
        echo "$prog: timed out after ${timeout_s} s (user-mode-linux killed): $1" >&2
        exit 124
    fi
    if [[ ! -r $jobdir/status ]]; then
        echo "$prog: user-mode-linux stopped (status $rc) before the command finished; last console lines:" >&2
        tail -n 15 "$jobdir/console.log" >&2
        exit 125
    fi
    rc=$(cat "$jobdir/status")
    exit "$rc"
}

# ---------------------------------------------------------------------------
case $mode in
native)
    native_setup || die "ECBS_VCAN_MODE=native but $native_reason"
    run_native "$@"
    ;;
uml)
    uml_check || die "ECBS_VCAN_MODE=uml but $uml_reason"
    run_uml "$@"
    ;;
esac
if native_setup; then
    run_native "$@"
fi
if uml_check; then
    run_uml "$@"
fi
die "no vcan interface $ifname: natively, $native_reason; under User-Mode Linux, $uml_reason"
