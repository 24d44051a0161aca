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
# metrics.json is valid JSON (written by a JSON library) with the overrides.
py=${D6_PYTHON:-python3}
[ -x "$py" ] || py=python3
"$py" -c 'import json,sys; d=json.load(open(sys.argv[1])); assert "collision.velocity=0.2" in d["overrides"]' \
  "$out/c/metrics.json" || fail "metrics.json is not valid JSON"

# Unbounded runs and YAML defects: exit 2 naming the key / the file.
for kv in leader_bode.freqs_hz=[1e-300] collision.hold_s=1e30 leader_bode.cycles=-3 rates.f_physics_hz=200; do
  msg=$("$d6sim" experiment collision --out "$out/x" --set "$kv" 2>&1); rc=$?
  [ $rc -eq 2 ] && grep -qF "${kv%%=*}" <<<"$msg" || fail "$kv: rc=$rc msg=$msg"
done
msg=$("$d6sim" experiment collision --out "$out/x" --params "$out" 2>&1); rc=$?
[ $rc -eq 2 ] && grep -q "is a directory" <<<"$msg" || fail "--params DIR: rc=$rc msg=$msg"
{ cat "${D6_SOURCE_DIR:?}/sim/config/params.yaml"; printf 'collision:\n  hold_s: 1\n'; } >"$out/dup.yaml"
msg=$("$d6sim" experiment collision --out "$out/x" --params "$out/dup.yaml" 2>&1); rc=$?
[ $rc -eq 2 ] && grep -q "duplicate key 'collision'" <<<"$msg" || fail "duplicate key: rc=$rc msg=$msg"

# Output that cannot be written (a file size limit, as a full disk would):
# exit 1 naming the file, no metrics.json, no truncated CSV under its name.
( trap '' XFSZ; ulimit -f 8; exec "$d6sim" experiment collision --out "$out/full" --no-plots \
    --set collision.velocity=0.2 --set collision.hold_s=1 ) >"$out/full.log" 2>&1; rc=$?
[ $rc -eq 1 ] && grep -q "cannot write" "$out/full.log" || fail "write error: rc=$rc $(cat "$out/full.log")"
[ ! -e "$out/full/metrics.json" ] && [ ! -e "$out/full/collision.csv" ] || fail "write error left output files"

# An interrupted run removes an earlier run's metrics.json: none looks current.
cp -r "$out/c" "$out/again"
"$d6sim" experiment leader-bode --out "$out/again" --no-plots --set leader_bode.settle_s=1000 >"$out/again.log" 2>&1 &
pid=$!
sleep 0.5
kill -s INT "$pid"
wait "$pid"; rc=$?
[ $rc -eq 130 ] && [ ! -e "$out/again/metrics.json" ] || fail "interrupted rerun: rc=$rc, earlier metrics.json kept"

if command -v gnuplot >/dev/null; then
  # Plotting runs gnuplot without a shell: a quote in --out is a file name.
  evil="$out/it's \$(touch $out/pwned); \\`touch $out/pwned2\\`"
  "$d6sim" experiment collision --out "$evil" --set collision.velocity=0.2 --set collision.hold_s=1 \
    >"$out/evil.log" 2>&1 || fail "quoted --out: $(cat "$out/evil.log")"
  [ ! -e "$out/pwned" ] && [ ! -e "$out/pwned2" ] || fail "shell injection through --out"
  [ -s "$evil/collision.png" ] && [ -s "$evil/metrics.json" ] || fail "quoted --out: outputs missing"
  # SIGINT while gnuplot draws (a long trace): the run stops with 130, no metrics.json.
  "$d6sim" experiment collision --out "$out/plot" --set collision.velocity=0.2 --set collision.hold_s=200 \
    >"$out/plot.log" 2>&1 &
  pid=$!
  for _ in $(seq 1 600); do [ -e "$out/plot/collision.png.gp" ] && break; sleep 0.1; done
  kill -s INT "$pid"
  wait "$pid"; rc=$?
  [ $rc -eq 130 ] && grep -q "stopped by SIGINT" "$out/plot.log" || fail "SIGINT in gnuplot: rc=$rc $(cat "$out/plot.log")"
  [ ! -e "$out/plot/metrics.json" ] || fail "SIGINT in gnuplot: metrics.json written"
fi
echo "d6sim CLI ok"
