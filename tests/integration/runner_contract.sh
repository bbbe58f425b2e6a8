#!/usr/bin/env bash
# The contract of vcan_scripts/vcan-run.sh, checked from the host (not inside
# a vcan run). Each case boots the runner once (natively, or a UML guest of a
# few seconds).
# Cases:
#   1. status: `bash -c 'exit 3'` -> 3, with stdout streamed byte-exact (no
#      \r), stderr separate, the caller's directory kept, ECBS_* passed in,
#      ECBS_CANIF = the -i name, exactly one "vcan-run: native|user-mode-linux"
#      line on stderr before CMD's own
#   2. `false` -> 1
#   3. a command that does not exist -> 127
#   4. invalid interface name, ECBS_UML_CPUS or ECBS_UML_FIFO -> exit 2 and one stderr line naming it
#   5. ECBS_VCAN_TIMEOUT=3 on `sleep 600` -> 124, a "timed out" line and no
#      process of that run left behind (a stopped UML helper once was)
#   6. afterwards: no temp files left in TMPDIR, no ~/.uml created
#   7. tests/integration/run-all.sh on stand-in tests: PASS and FAIL lines,
#      ECBS_CANIF passed on, a hung test (with a background child) stopped at
#      its limit, a missing test counted as failed, the summary line, exit
#      non-zero on any failure or when nothing passed, 2 without ECBS_CANIF
set -uo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
run=$root/vcan_scripts/vcan-run.sh

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
mkdir -p "$work/tmp" "$work/home" "$work/cwd dir"
export TMPDIR=$work/tmp HOME=$work/home

failures=0
check() { # check DESCRIPTION CONDITION-STATUS
    if [[ $2 -eq 0 ]]; then
        echo "ok   $1"
    else
        echo "FAIL $1"
        failures=$((failures + 1))
    fi
}

# 1
(cd "$work/cwd dir" && ECBS_CONTRACT_PROBE='a b$c' "$run" -i vcan7 -- bash -c \
    'printf "line1\nline2\n"; echo "to stderr" >&2; echo "cwd=$PWD"; echo "probe=$ECBS_CONTRACT_PROBE"; echo "if=$ECBS_CANIF"; exit 3' \
    </dev/null >"$work/out" 2>"$work/err")
rc=$?
check "exit 3 comes back as 3 (got $rc)" $((rc != 3))
printf 'line1\nline2\ncwd=%s\nprobe=a b$c\nif=vcan7\n' "$work/cwd dir" >"$work/want"
cmp -s "$work/out" "$work/want"
s=$?
check "stdout byte-exact, cwd, ECBS_* and ECBS_CANIF passed" $s
[[ $s -eq 0 ]] || { echo "  stdout:"; cat -A "$work/out"; }
[[ $(sed -n 1p "$work/err") =~ ^vcan-run:\ (native|user-mode-linux\ [0-9]+\.[0-9]+)\ \(vcan7\)$ &&
    $(sed -n '2,$p' "$work/err") == "to stderr" ]]
s=$?
check "stderr: one mode line, then CMD's stderr" $s
[[ $s -eq 0 ]] || { echo "  stderr:"; cat -A "$work/err"; }

# 2
"$run" false </dev/null >/dev/null 2>&1
rc=$?
check "false comes back as 1 (got $rc)" $((rc != 1))

# 3
"$run" -- /nonexistent/ecbs-no-such-command </dev/null >/dev/null 2>&1
rc=$?
check "a missing command comes back as 127 (got $rc)" $((rc != 127))

# 4
"$run" -i 'bad/if name' true </dev/null >"$work/out" 2>"$work/err"
rc=$?
check "invalid interface name: exit 2 (got $rc)" $((rc != 2))
[[ $(wc -l <"$work/err") -eq 1 && $(cat "$work/err") == *"'bad/if name'"* && ! -s $work/out ]]
check "invalid interface name: one stderr line naming it ($(cat "$work/err"))" $?
"$run" -i 0123456789abcdef true </dev/null >/dev/null 2>"$work/err"
rc=$?
[[ $rc -eq 2 && $(wc -l <"$work/err") -eq 1 && $(cat "$work/err") == *0123456789abcdef* ]]
check "16-character interface name refused (got $rc: $(cat "$work/err"))" $?
for bad in ECBS_UML_CPUS=first ECBS_UML_FIFO=100; do
    env "$bad" "$run" true </dev/null >/dev/null 2>"$work/err"
    rc=$?
    [[ $rc -eq 2 && $(wc -l <"$work/err") -eq 1 && $(cat "$work/err") == *"${bad%%=*}='${bad#*=}'"* ]]
    check "$bad refused: exit 2, one line naming it (got $rc: $(cat "$work/err"))" $?
done

# 5
ECBS_VCAN_TIMEOUT=3 "$run" sleep 600 </dev/null >/dev/null 2>"$work/err"
rc=$?
[[ $rc -eq 124 && $(cat "$work/err") == *"timed out after 3 s"* ]]
check "timeout: 124 and says so (got $rc)" $?
left=$(pgrep -f "$work/tmp/ecbs-vcan-run" | tr '\n' ' ')
check "timeout: no process of that run left (${left:-none})" $((${#left} != 0))
[[ -z $left ]] || kill -KILL $left 2>/dev/null

# 6
[[ -z $(ls -A "$work/tmp") ]]
check "no temp files left in TMPDIR ($(ls -A "$work/tmp" | tr '\n' ' '))" $?
[[ ! -e $work/home/.uml ]]
check "no ~/.uml left" $?

# 7: run-all.sh itself (no vcan needed: it only passes ECBS_CANIF on)
ra=$root/tests/integration/run-all.sh
mkdir -p "$work/t"
printf 'exit 0\n' >"$work/t/test_ok.sh"
printf '[ "$ECBS_CANIF" = vcanX ] || exit 9\nexit 0\n' >"$work/t/test_sees_if.sh"
printf 'exit 5\n' >"$work/t/test_bad.sh"
printf 'sleep 600 &\nsleep 600\n' >"$work/t/test_hang.sh"
ECBS_CANIF=vcanX ECBS_TEST_TIMEOUT=2 "$ra" "$work/t/test_ok.sh" "$work/t/test_sees_if.sh" "$work/t/test_bad.sh" \
    "$work/t/test_hang.sh" "$work/t/test_missing.sh" </dev/null >"$work/out" 2>&1
rc=$?
grep -E '^(PASS|FAIL|integration:)' "$work/out" | sed -E 's/ \([0-9]+\.[0-9] s\)$//; s/, [0-9]+\.[0-9] s\)$/)/' >"$work/got"
printf '%s\n' "PASS test_ok" "PASS test_sees_if" "FAIL test_bad (exit 5)" "FAIL test_hang (timed out after 2 s)" \
    "FAIL test_missing (no such test: $work/t/test_missing.sh)" "integration: 2 passed, 3 failed" >"$work/want"
cmp -s "$work/got" "$work/want" && [[ $rc -ne 0 ]]
s=$?
check "run-all.sh: PASS/FAIL lines, timeout, missing test, summary, non-zero exit (got $rc)" $s
[[ $s -eq 0 ]] || diff "$work/want" "$work/got"
ECBS_CANIF=vcanX "$ra" "$work/t/test_ok.sh" </dev/null >/dev/null 2>&1
rc=$?
check "run-all.sh: all passing -> 0 (got $rc)" $((rc != 0))
ECBS_CANIF=vcanX "$ra" "$work/t/test_missing.sh" </dev/null >"$work/out" 2>&1
rc=$?
[[ $rc -ne 0 && $(tail -n1 "$work/out") == "integration: 0 passed, 1 failed" ]]
check "run-all.sh: nothing ran -> non-zero (got $rc)" $?
(unset ECBS_CANIF && "$ra" "$work/t/test_ok.sh" </dev/null >/dev/null 2>"$work/err")
rc=$?
[[ $rc -eq 2 && $(cat "$work/err") == *ECBS_CANIF* ]]
check "run-all.sh: no ECBS_CANIF -> 2 and says so (got $rc)" $?

echo "runner-contract: $failures failed"
[[ $failures -eq 0 ]]
