#!/usr/bin/env bash
# delta6d's command line: --help (0), --print-config (0, the defaults), config
# errors naming the key (2), bad usage (2), and a short run on a private udp:
# CAN bus + LCM URL that stops cleanly on SIGTERM (0).
set -u
bin="$1"
fail=0
check() { # name expected_rc actual_rc
  if [ "$2" != "$3" ]; then echo "FAIL $1: exit $3, expected $2"; fail=1; else echo "ok   $1"; fi
}
expect_msg() { # name pattern text
  if ! grep -q -- "$2" <<<"$3"; then echo "FAIL $1: output lacks '$2': $3"; fail=1; fi
}
out=$("$bin" --help 2>&1); check help 0 $?; expect_msg help "--can" "$out"
out=$("$bin" --print-config 2>&1); check print-config 0 $?; expect_msg print-config "heartbeat_timeout_s" "$out"
out=$("$bin" --set can.node=3 --print-config 2>&1); check set 0 $?; expect_msg set "node: 3" "$out"
out=$("$bin" --set bogus.key=1 2>&1); check unknown-key 2 $?; expect_msg unknown-key "bogus.key: unknown key" "$out"
out=$("$bin" --node 16 2>&1); check node-range 2 $?; expect_msg node-range "can.node" "$out"
out=$("$bin" --set sensor.heartbeat_timeout_s=abc --print-config 2>&1); check bad-number 2 $?
expect_msg bad-number "sensor.heartbeat_timeout_s" "$out"
out=$("$bin" --can bogus:x --no-realtime --lcm-url "udpm://239.255.76.67:$((40000 + $$ % 9000))?ttl=0" 2>&1)
check bad-uri 2 $?; expect_msg bad-uri "can.uri" "$out"
out=$("$bin" --frobnicate 2>&1); check unknown-option 2 $?; expect_msg unknown-option "frobnicate" "$out"
tmp=$(mktemp -d)
printf 'can:\n  node: 99\n' > "$tmp/bad.yaml"
out=$("$bin" --config "$tmp/bad.yaml" 2>&1); check config-file-range 2 $?; expect_msg config-file-range "can.node" "$out"
printf 'can:\n  nodee: 1\n' > "$tmp/typo.yaml"
out=$("$bin" --config "$tmp/typo.yaml" 2>&1); check config-file-typo 2 $?; expect_msg config-file-typo "can.nodee" "$out"
# A SocketCAN interface that is not there: exit 1 with the reason where the
# kernel has no AF_CAN; else (AF_CAN, no such interface) it keeps retrying and
# says so, and stops on SIGTERM.
port=$((43000 + $$ % 9000))
"$bin" --can socketcan:d6nosuch0 --lcm-url "udpm://239.255.76.70:$port?ttl=0" --no-realtime >"$tmp/sc.log" 2>&1 &
pid=$!
sleep 1
if kill -0 $pid 2>/dev/null; then
  expect_msg socketcan-retry "state=down" "$(cat "$tmp/sc.log")"
  kill -TERM $pid
  wait $pid
  check socketcan-retry-sigterm 0 $?
else
  wait $pid
  check socketcan-no-af-can 1 $?
  expect_msg socketcan-no-af-can "event=exit reason=" "$(cat "$tmp/sc.log")"
fi
# A short run: starts, publishes nothing without a sensor, stops on SIGTERM.
port=$((41000 + $$ % 9000))
"$bin" --can "udp:239.255.77.$((1 + $$ % 250)):$port" --lcm-url "udpm://239.255.76.68:$port?ttl=0" --no-realtime \
  >"$tmp/run.log" 2>&1 &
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
expect_msg sigterm "event=start" "$(cat "$tmp/run.log")"
expect_msg sigterm "event=stop signal=15" "$(cat "$tmp/run.log")"
rm -rf "$tmp"
exit $fail
