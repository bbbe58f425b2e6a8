# shellcheck shell=bash
# tests/integration/lib.sh - shell helpers shared by the integration tests.
#
# Sourced, not run (run-all.sh runs only test_*.sh), once the test has set
# $root:  . "$root/tests/integration/lib.sh"
# Defines functions and builds the CRC table; starts nothing. The tests run in
# a User-Mode Linux guest that may have no /dev/fd: no process substitution.

# ---- temporary directory, background processes, failing ---------------------

# tmp_setup: make $tmp and an empty pids list; tmp_cleanup runs on exit
tmp_setup() {
    tmp=$(mktemp -d) || exit 2
    pids=()
    trap tmp_cleanup EXIT
}

# tmp_cleanup: kill the pids, run the test's cleanup_hook if it defines one,
# remove $tmp (or keep it and say where, with ECBS_KEEP_TMP set, to look after a failure)
tmp_cleanup() {
    local p
    for p in "${pids[@]}"; do kill "$p" 2>/dev/null; done
    if declare -F cleanup_hook >/dev/null; then cleanup_hook; fi
    if [[ -n ${ECBS_KEEP_TMP:-} ]]; then echo "kept $tmp"; else rm -rf "$tmp"; fi
}

# show_tails LINES GLOB...: the last LINES lines of each non-empty $tmp/GLOB, under its name
show_tails() {
    local n=$1 g f
    shift
    for g in "$@"; do
        for f in "$tmp"/$g; do
            [[ -s $f ]] && { echo "--- $(basename "$f")"; tail -n "$n" "$f"; }
        done
    done
}

# What die shows of $tmp: a test sets its own after sourcing this file.
FAIL_TAIL_LINES=5
FAIL_TAIL_FILES=('*.out' '*.err')

# die MSG: "FAIL: MSG", the tails of the FAIL_TAIL_FILES in $tmp, exit 1
die() {
    echo "FAIL: $*"
    show_tails "$FAIL_TAIL_LINES" "${FAIL_TAIL_FILES[@]}"
    exit 1
}

# fail MSG: the same as die. A test that counts failures and goes on redefines
# fail after sourcing this file; that is why the helpers here call die.
fail() { die "$@"; }

# need_built PROGRAM...: die unless each PROGRAM (a path) is executable
need_built() {
    local b
    for b in "$@"; do
        [[ -x $b ]] || die "$b is not built (make build/bin/${b##*/})"
    done
}

# need_tools COMMAND...: die unless each COMMAND is on PATH
need_tools() {
    local c hint
    for c in "$@"; do
        hint=
        [[ $c == can* ]] && hint=" (can-utils)"
        command -v "$c" >/dev/null || die "$c not found$hint"
    done
}

# ---- waiting -----------------------------------------------------------------

# wait_for FILE PATTERN SECONDS: 0 once FILE has a line matching PATTERN (grep), 1 after SECONDS
wait_for() {
    local i
    for ((i = 0; i < $3 * 10; i++)); do
        grep -q "$2" "$1" 2>/dev/null && return 0
        sleep 0.1
    done
    return 1
}

# can_receivers IF: how many receive-list entries the kernel has on IF (0 without /proc/net/can)
can_receivers() {
    cat /proc/net/can/rcvlist_* 2>/dev/null | grep -Ec "^ +$1 "
}

# wait_receiver IF BEFORE SECONDS: 0 once IF has more receive-list entries than BEFORE (a socket
# started in the background has bound and set its filters), 1 if not within SECONDS; without
# /proc/net/can a 0.5 s pause and 0
wait_receiver() {
    local i
    if [[ ! -r /proc/net/can/rcvlist_all ]]; then
        sleep 0.5
        return 0
    fi
    for ((i = 0; i < $3 * 20; i++)); do
        (($(can_receivers "$1") > $2)) && return 0
        sleep 0.05
    done
    return 1
}

# wait_gone PID SECONDS: 0 once PID has exited (it is not reaped), 1 if it still runs after SECONDS
wait_gone() {
    local i
    for ((i = 0; i < $2 * 10; i++)); do
        kill -0 "$1" 2>/dev/null || return 0
        sleep 0.1
    done
    ! kill -0 "$1" 2>/dev/null
}

# candump_done PID FILE LINES: wait until the candump -L log FILE of candump PID has LINES frames
# and stops growing (candump reads behind the bus under load; 30 s at most), then stop that
# candump; 1 if FILE never had LINES frames
candump_done() {
    local size=-1 i
    for ((i = 0; i < 150; i++)); do
        [[ $(wc -l <"$2") -ge $3 && $(stat -c %s "$2") -eq $size ]] && break
        size=$(stat -c %s "$2")
        sleep 0.2
    done
    kill -INT "$1" 2>/dev/null
    wait "$1" 2>/dev/null
    [[ $(wc -l <"$2") -ge $3 ]]
}

# ---- the suite in real time (test_realtime_loop.sh, check_startup_order.sh) -------

# rt_setup PROGRAM...: the preamble of a test that runs the four programs in real time on stop20:
# IF (the runner's interface), BIN, cfg; the four programs and each PROGRAM (a path) built;
# $tmp; their logs (*.log) shown on failure
rt_setup() {
    IF=${ECBS_CANIF:?run me through vcan_scripts/vcan-run.sh}
    BIN=${ECBS_BIN:-build/bin}
    cfg=tools/scenarios/stop20.ini
    need_built "$BIN/ecbs-ebc" "$BIN/ecbs-gen" "$BIN/ecbs-bms" "$BIN/ecbs-plant" "$@"
    tmp_setup
    FAIL_TAIL_FILES=('*.log')
}

# rt_start NAME DIR: start ecbs-NAME (ebc, gen, bms or plant) in real time on $cfg in the
# background, its log DIR/NAME.log (the BMS's state DIR/bms.state, the plant's trace DIR/rt.csv and
# summary DIR/rt.json); the daemon's pid goes to pids, the plant's to plant_pid
rt_start() {
    case $1 in
    ebc | gen) "$BIN/ecbs-$1" --config "$cfg" -i "$IF" >"$2/$1.log" 2>&1 & ;;
    bms) "$BIN/ecbs-bms" --config "$cfg" -i "$IF" --state-file "$2/bms.state" >"$2/bms.log" 2>&1 & ;;
    plant)
        "$BIN/ecbs-plant" --config "$cfg" -i "$IF" -q -t "$2/rt.csv" -j "$2/rt.json" -m realtime-vcan \
            >"$2/plant.log" 2>&1 &
        plant_pid=$!
        return 0
        ;;
    *) die "rt_start: '$1' is none of ebc, gen, bms, plant" ;;
    esac
    pids+=($!)
}

# rt_finish WHAT: wait for the plant started by rt_start, then stop the daemons in pids
# (SIGTERM) and wait for them; die, naming WHAT (the run), if one of them exits with an error
rt_finish() {
    local p
    wait "$plant_pid" || die "$1: ecbs-plant in real time exited with status $?"
    for p in "${pids[@]}"; do kill -TERM "$p"; done
    for p in "${pids[@]}"; do wait "$p" || die "$1: a daemon exited with status $? after SIGTERM"; done
    pids=()
}

# ---- E2E frames (docs/E2E.md) --------------------------------------------------
# CRC-8/SAE-J1850: poly 0x1D, init 0xFF, xorout 0xFF, MSB first, no reflection.

# crc8_table: CRC_TABLE[b] = the byte b shifted through the polynomial 8 times
# (bash arithmetic is slow under UML: one lookup per byte instead of 8 steps)
CRC_TABLE=()
crc8_table() {
    local b r i
    for ((b = 0; b < 256; b++)); do
        r=$b
        for ((i = 0; i < 8; i++)); do
            if ((r & 0x80)); then r=$((((r << 1) ^ 0x1D) & 0xFF)); else r=$(((r << 1) & 0xFF)); fi
        done
        CRC_TABLE[b]=$r
    done
}
crc8_table

# crc8_bytes BYTE... -> CRC: the CRC-8/SAE-J1850 of the bytes given
CRC=0
crc8_bytes() {
    local r=0xFF b
    for b in "$@"; do r=${CRC_TABLE[$((r ^ b))]}; done
    CRC=$((r ^ 0xFF))
}

# crc8 DATAID BYTE... -> CRC over data ID low, data ID high, then the bytes
crc8() { crc8_bytes $(($1 & 0xFF)) $((($1 >> 8) & 0xFF)) "${@:2}"; }

# crc8_selfcheck: die unless the CRC of "123456789" is the catalogue check value 0x4B
crc8_selfcheck() {
    crc8_bytes 0x31 0x32 0x33 0x34 0x35 0x36 0x37 0x38 0x39
    ((CRC == 0x4B)) || die "encoder self-check: CRC of '123456789' is $CRC, expected 0x4B"
}

# e2e_frame ID DATAID LEN VALUE -> FRAME="III#HH..": VALUE holds bits 8.. of the
# frame (Intel order, byte 1 upward); byte 0 becomes the CRC over bytes 1..LEN-1.
FRAME=
e2e_frame() {
    local id=$1 did=$2 len=$3 v=$4 i hex bytes=()
    for ((i = 1; i < len; i++)); do bytes+=($(((v >> (8 * i)) & 0xFF))); done
    crc8 "$did" "${bytes[@]}"
    printf -v FRAME '%03X#%02X' "$id" "$CRC"
    for i in "${bytes[@]}"; do
        printf -v hex '%02X' "$i"
        FRAME+=$hex
    done
}

# plain_frame ID LEN VALUE -> FRAME="III#HH..": LEN bytes of VALUE, Intel order, no E2E
plain_frame() {
    local i hex
    printf -v FRAME '%03X#' "$1"
    for ((i = 0; i < $2; i++)); do
        printf -v hex '%02X' $((($3 >> (8 * i)) & 0xFF))
        FRAME+=$hex
    done
}

# next COUNTER_VAR: advance an E2E alive counter, 0..14 then 0
next() {
    local -n c=$1
    c=$(((c + 1) % 15))
}

# ---- the security profile's tests (test_secoc, test_secoc_attack) -------------
# After IF and BIN are set. cd_pid is the candump these helpers start (empty when none
# runs): the test's cleanup_hook stops it.

# secoc_setup KEY_ID: tmp_setup; a key of id KEY_ID for every node in $tmp/keys (ecbs-keygen),
# the freshness folders $tmp/fv (the runs on the bus) and $tmp/fv-sim (ecbs-sim's); SECOC_KEYS:
# the --set options that turn the profile on with those keys (each run names its freshness folder)
secoc_setup() {
    cd_pid=
    tmp_setup
    mkdir -p "$tmp/keys" "$tmp/fv" "$tmp/fv-sim" || die "cannot make the key and freshness folders in $tmp"
    "$BIN/ecbs-keygen" --id "$1" "$tmp/keys/"{EBC,GEN,BMS,PLANT}.key 2>/dev/null || die "ecbs-keygen"
    SECOC_KEYS=(--set bus.security=secoc --set "bus.key_id=$1" --set "bus.key_dir=$tmp/keys")
}

# secoc_sim SCENARIO ARG...: the secured ecbs-sim on tools/scenarios/SCENARIO.ini with ARGs, its
# freshness in $tmp/fv-sim: the trace into $tmp/sim.csv, every frame of its bus into $tmp/sim.log
secoc_sim() {
    local s=$1
    shift
    "$BIN/ecbs-sim" -q -c "tools/scenarios/$s.ini" "$@" "${SECOC_KEYS[@]}" --set "bus.freshness_dir=$tmp/fv-sim" \
        -t "$tmp/sim.csv" --candump "$tmp/sim.log" >/dev/null 2>"$tmp/sim.err" ||
        die "secured ecbs-sim $s: $(cat "$tmp/sim.err")"
}

# secoc_candump RUN IF[,FILTER...]: candump -L of the bus into $tmp/dumpRUN.log in the background
# (cd_pid), bound before the run starts: under UML candump can take longer than a fixed pause to
# come up, and a run started before it loses its first frames
secoc_candump() {
    local before
    before=$(can_receivers "$IF")
    candump -L -r 4194304 "$2" >"$tmp/dump$1.log" 2>/dev/null &
    cd_pid=$!
    wait_receiver "$IF" "$before" 10 || die "run $1: candump did not bind on $IF within 10 s"
}

# secoc_candump_done RUN LINES: candump_done on the candump of run RUN (cd_pid, then empty)
secoc_candump_done() {
    local rc=0
    candump_done "$cd_pid" "$tmp/dump$1.log" "$2" || rc=1
    cd_pid=
    return $rc
}
