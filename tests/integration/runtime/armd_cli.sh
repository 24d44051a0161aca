#!/usr/bin/env bash
# armd's command line: --help (0, lists the drivers), --print-config (0),
# config errors naming the key (2), bad usage (2), a world that never answers
# (runs, reports MODE_FAULT in its log, stops cleanly on SIGTERM: 0).
set -u
bin="$1"
fail=0
check() { # name expected_rc actual_rc
  if [ "$2" != "$3" ]; then echo "FAIL $1: exit $3, expected $2"; fail=1; else echo "ok   $1"; fi
}
expect_msg() { # name pattern text
  if ! grep -q -- "$2" <<<"$3"; then echo "FAIL $1: output lacks '$2': $3"; fail=1; fi
}
out=$("$bin" --help 2>&1); check help 0 $?; expect_msg help "--driver" "$out"; expect_msg help "--sim-port" "$out"
out=$("$bin" --print-config 2>&1); check print-config 0 $?; expect_msg print-config "max_step_m" "$out"
expect_msg print-config "link_timeout_ms" "$out"
out=$("$bin" --sim-port 7123 --print-config 2>&1); check sim-port 0 $?; expect_msg sim-port "port: 7123" "$out"
out=$("$bin" --driver lite9 2>&1); check unknown-driver 2 $?; expect_msg unknown-driver "driver.name" "$out"
out=$("$bin" --sim-port 70000 2>&1); check port-range 2 $?; expect_msg port-range "driver.sim.port" "$out"
out=$("$bin" --set driver.sim.host=10.0.0.1 2>&1); check not-loopback 2 $?; expect_msg not-loopback "driver.sim.host" "$out"
out=$("$bin" --set loop.rate_hz=0 2>&1); check rate-range 2 $?; expect_msg rate-range "loop.rate_hz" "$out"
out=$("$bin" --set guard.step_action=maybe 2>&1); check bad-choice 2 $?; expect_msg bad-choice "guard.step_action" "$out"
out=$("$bin" --set "guard.workspace_box_m=[0, 0, 0, -1, 1, 1]" 2>&1); check bad-box 2 $?
expect_msg bad-box "guard.workspace_box_m" "$out"
out=$("$bin" --set guard.nope=1 2>&1); check unknown-key 2 $?; expect_msg unknown-key "guard.nope" "$out"
out=$("$bin" --frobnicate 2>&1); check unknown-option 2 $?; expect_msg unknown-option "frobnicate" "$out"
tmp=$(mktemp -d)
printf 'guard:\n  max_step_m: 5\n' > "$tmp/bad.yaml"
out=$("$bin" --config "$tmp/bad.yaml" 2>&1); check config-file-range 2 $?; expect_msg config-file-range "guard.max_step_m" "$out"
# A run against a port nobody answers on: fault reported, SIGTERM -> 0.
port=$((42000 + $$ % 9000))
"$bin" --sim-port $port --lcm-url "udpm://239.255.76.69:$port?ttl=0" --no-realtime >"$tmp/run.log" 2>&1 &
pid=$!
sleep 1
kill -TERM $pid
rc=124
for _ in $(seq 1 60); do
  if ! kill -0 $pid 2>/dev/null; then wait $pid; rc=$?; break; fi
  sleep 0.05
done
[ $rc = 124 ] && kill -KILL $pid 2>/dev/null
check sigterm 0 $rc
log=$(cat "$tmp/run.log")
expect_msg sigterm "event=start driver=sim" "$log"
expect_msg sigterm "mode=fault" "$log"
expect_msg sigterm "no reply yet from the sim world" "$log"
expect_msg sigterm "event=stop signal=15" "$log"
rm -rf "$tmp"
exit $fail
