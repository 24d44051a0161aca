#!/usr/bin/env bash
# The harness itself (run-in-guest): the guest script's exit status, its
# arguments and environment (quoting), a file coming back with --out, a host
# --check that fails the test, and a guest that never finishes stopped at
# --timeout with a failure. Skips (77) where run-in-guest skips.
set -uo pipefail
here=$(cd "$(dirname "$0")" && pwd)
run=$here/run-in-guest
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fails=0
fail() { echo "FAIL: $*"; fails=$((fails + 1)); }

cat >"$work/g1.sh" <<'G'
echo "args=[$1][$2] n=$#"
echo "env=[$D6_HARNESS_TEST]"
[ -d /sys/class/net/vcan0 ] && [ "$(cat /sys/class/net/vcan0/mtu)" = 72 ] && echo vcan0-fd
[ "$(cat /sys/class/net/vcan1/mtu)" = 16 ] && echo vcan1-classic
printf 'line one\nline "two" $x\n' >"$D6_GUEST_OUT/back.txt"
exit 3
G
D6_HARNESS_TEST="it's \$HOME \"q\"" "$run" --timeout 200 --out "$work/out" -- "$work/g1.sh" "a b" "c'd" >"$work/o1" 2>&1
rc=$?
cat "$work/o1"
[ $rc -eq 77 ] && { echo "skipped: $(grep -m1 SKIP "$work/o1")"; exit 77; }
[ $rc -eq 3 ] || fail "exit status $rc, expected the guest's 3"
grep -qxF "args=[a b][c'd] n=2" "$work/o1" || fail "arguments"
grep -qxF "env=[it's \$HOME \"q\"]" "$work/o1" || fail "environment"
grep -qx vcan0-fd "$work/o1" || fail "vcan0 is not CAN FD"
grep -qx vcan1-classic "$work/o1" || fail "vcan1 is not classic"
printf 'line one\nline "two" $x\n' | cmp -s - "$work/out/back.txt" || fail "--out file differs"

printf 'exit 0\n' >"$work/g2.sh"
"$run" --timeout 200 --check 'exit 5' -- "$work/g2.sh" >"$work/o2" 2>&1
rc=$?
[ $rc -eq 5 ] || { cat "$work/o2"; fail "--check status $rc, expected 5"; }

printf 'echo hanging; while :; do sleep 1; done\n' >"$work/g3.sh"
t0=$(date +%s)
"$run" --timeout 40 -- "$work/g3.sh" >"$work/o3" 2>&1
rc=$?
dt=$(( $(date +%s) - t0 ))
cat "$work/o3"
[ $rc -eq 1 ] || fail "a hanging guest gave $rc, expected 1"
grep -q "did not finish within 40 s" "$work/o3" || fail "no timeout message"
[ $dt -lt 60 ] || fail "the timeout took $dt s"
echo "harness: $fails failure(s)"
[ $fails -eq 0 ]
