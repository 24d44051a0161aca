#!/usr/bin/env bash
# d6sim CLI: --help, list, errors name the key / option, a short run writes
# metrics.json, CSV and (when gnuplot is present) PNG.
set -u
d6sim=$1
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
fail() { echo "FAIL: $*"; exit 1; }

"$d6sim" --help | grep -q 'd6sim experiment NAME' || fail "--help"
for e in leader-bode follower-bode collision bilateral calibrate-leader; do
  "$d6sim" list | grep -q "^$e " || fail "list lacks $e"
done
msg=$("$d6sim" experiment collision --out "$out/x" --set leader.B.w=3 2>&1); rc=$?
[ $rc -eq 2 ] && grep -q "leader.B.w" <<<"$msg" || fail "unknown key: rc=$rc msg=$msg"
msg=$("$d6sim" experiment collision --out "$out/x" --set leader.B.z=abc 2>&1); rc=$?
[ $rc -eq 2 ] && grep -q "leader.B.z" <<<"$msg" || fail "bad value: rc=$rc msg=$msg"
msg=$("$d6sim" experiment collision --out "$out/x" --set leader.notch.enabled=2 2>&1); rc=$?
[ $rc -eq 2 ] && grep -q "leader.notch.enabled" <<<"$msg" || fail "bad bool: rc=$rc msg=$msg"
msg=$("$d6sim" experiment collision --out "$out/x" --net lunar 2>&1); rc=$?
[ $rc -eq 2 ] && grep -q "lunar" <<<"$msg" || fail "bad net: rc=$rc msg=$msg"
msg=$("$d6sim" experiment nothing --out "$out/x" 2>&1); rc=$?
[ $rc -eq 2 ] && grep -q "nothing" <<<"$msg" || fail "bad experiment: rc=$rc"
msg=$("$d6sim" experiment collision 2>&1); rc=$?
[ $rc -eq 2 ] && grep -q -- "--out" <<<"$msg" || fail "missing --out: rc=$rc"
msg=$("$d6sim" experiment collision --out "$out/x" --seed -3 2>&1); rc=$?
[ $rc -eq 2 ] || fail "bad seed accepted"
msg=$("$d6sim" experiment collision --out "$out/x" --set follower.arm.state_report=psychic 2>&1); rc=$?
[ $rc -eq 2 ] && grep -q "follower.arm.state_report" <<<"$msg" || fail "bad enum: rc=$rc msg=$msg"
msg=$("$d6sim" experiment collision --out "$out/x" --set follower.damping_on=friction 2>&1); rc=$?
[ $rc -eq 2 ] && grep -q "follower.damping_on" <<<"$msg" || fail "bad damping_on: rc=$rc msg=$msg"
msg=$("$d6sim" experiment collision --out "$out/x" --set server.legs=3 2>&1); rc=$?
[ $rc -eq 2 ] && grep -q "server.legs" <<<"$msg" || fail "bad legs: rc=$rc msg=$msg"
# Every shared parameter is checked whatever the experiment uses (collision has
# no leader, --net local does not read network.poor), named by its YAML key.
for kv in leader.B.z=-5 follower.K.x=-1 follower.kp.yaw=-1 leader.notch.lambda=2 plate.mu=-1 hand.k_npm=0 \
          network.poor.loss_pct=150 leader.arm.delay_s=-1 delta6.encoder_noise_counts=-1; do
  msg=$("$d6sim" experiment collision --out "$out/x" --set "$kv" 2>&1); rc=$?
  [ $rc -eq 2 ] && grep -qF "${kv%%=*}" <<<"$msg" || fail "$kv: rc=$rc msg=$msg"
done
msg=$("$d6sim" experiment collision --out "$out/x" --set teleop.watchdog_timeout_s=0 2>&1); rc=$?
[ $rc -eq 2 ] && grep -q "teleop.watchdog_timeout_s" <<<"$msg" || fail "bad watchdog timeout: rc=$rc msg=$msg"
msg=$("$d6sim" experiment collision --out "$out/x" --set delta6.sensing=analog 2>&1); rc=$?
[ $rc -eq 2 ] && grep -q "delta6.sensing" <<<"$msg" || fail "bad sensing: rc=$rc msg=$msg"
[ "$(wc -l <<<"$msg")" -eq 1 ] || fail "error reason is not one line: $msg"

# SIGINT / SIGTERM: the run stops at its next step, says so, exits 128+signal.
for sig in INT TERM; do
  "$d6sim" experiment leader-bode --out "$out/s$sig" --no-plots --set leader_bode.settle_s=1000 >"$out/s$sig.log" 2>&1 &
  pid=$!
  sleep 0.5
  kill -s "$sig" "$pid"
  wait "$pid"; rc=$?
  want=$((128 + $(kill -l "$sig")))
  [ $rc -eq $want ] && grep -q "stopped by SIG$sig" "$out/s$sig.log" || fail "SIG$sig: rc=$rc $(cat "$out/s$sig.log")"
  [ ! -e "$out/s$sig/metrics.json" ] || fail "SIG$sig: metrics.json written by an interrupted run"
done

"$d6sim" experiment collision --out "$out/c" --set collision.velocity=0.2 --set collision.hold_s=1 \
  > "$out/log" || fail "collision run: $(cat "$out/log")"
grep -q stiffness_recovered_npm "$out/log" || fail "summary"
[ -s "$out/c/metrics.json" ] && [ -s "$out/c/collision.csv" ] || fail "outputs missing"
grep -q '"collision.velocity=0.2"' "$out/c/metrics.json" || fail "overrides not recorded"
if command -v gnuplot >/dev/null; then
  [ -s "$out/c/collision.png" ] || fail "PNG missing"
  head -c 8 "$out/c/collision.png" | od -An -c | grep -q 'P   N   G' || fail "not a PNG"
fi
echo "d6sim CLI ok"
