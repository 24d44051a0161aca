#!/usr/bin/env bash
# d6-leader / d6-follower command lines: --help, --print-config (the paper's
# defaults), config errors naming the key (exit 2), a bad --config file, and
# an LCM URL that does not open (exit 1 with a one-line reason), and the DDS
# teleop leg's options (--teleop dds: no role XML, a node network model, a bad
# session or domain -> exit 2; an unreadable XML -> exit 1).
set -u
leader=$1
follower=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
expect_rc() {  # expect_rc RC KEY CMD...
  local want=$1 key=$2; shift 2
  local msg rc
  msg=$("$@" 2>&1); rc=$?
  [ "$rc" -eq "$want" ] || fail "$* -> rc $rc (want $want): $msg"
  [ -z "$key" ] || grep -qF -- "$key" <<<"$msg" || fail "$* -> message lacks '$key': $msg"
}
for b in "$leader" "$follower"; do
  n=$(basename "$b")
  "$b" --help | grep -q -- "--net" || fail "$n --help"
  "$b" --print-config | grep -q "rate_hz: 150" || fail "$n --print-config: loop.rate_hz"
  "$b" --print-config | grep -q "watchdog_timeout_s: 0.25" || fail "$n --print-config: watchdog"
  expect_rc 2 "no.such.key" "$b" --set no.such.key=1
  expect_rc 2 "loop.rate_hz" "$b" --set loop.rate_hz=abc
  expect_rc 2 "loop.rate_hz" "$b" --set loop.rate_hz=0
  expect_rc 2 "timeouts.sensor_s" "$b" --set timeouts.sensor_s=-1
  expect_rc 2 "teleop.net" "$b" --set teleop.net=lunar
  expect_rc 2 "lunar" "$b" --net lunar
  expect_rc 2 "" "$b" --bogus-option
  expect_rc 2 "" "$b" --config "$tmp/missing.yaml"
  printf 'loop:\n  rate_hz: 150\n  extra: 1\n' >"$tmp/bad.yaml"
  expect_rc 2 "loop.extra" "$b" --config "$tmp/bad.yaml"
  printf 'teleop:\n  net: poor\n' >"$tmp/ok.yaml"
  "$b" --config "$tmp/ok.yaml" --print-config | grep -q "net: poor" || fail "$n --config overlay"
  expect_rc 1 "event=failure" "$b" --no-realtime --lcm-url "udpm://999.1.1.1:1?ttl=0"
  # The teleop leg over DDS (--teleop dds): security on by default, the server's network model.
  expect_rc 2 "teleop.dds.xml" "$b" --teleop dds
  expect_rc 2 "teleop.net" "$b" --teleop dds --insecure --net poor
  expect_rc 2 "teleop.dds.session" "$b" --teleop dds --insecure --session a-b
  expect_rc 2 "teleop.transport" "$b" --set teleop.transport=pigeon
  expect_rc 2 "" "$b" --teleop pigeon
  expect_rc 2 "" "$b" --teleop dds --insecure --dds-domain 231
  expect_rc 1 "missing.xml" "$b" --no-realtime --teleop dds --dds-xml "$tmp/missing.xml"
  "$b" --teleop dds --insecure --print-config | grep -q "transport: dds" || fail "$n --teleop dds: teleop.transport"
done
expect_rc 2 "leader.B" "$leader" --set "leader.B=[1,2,3]"
expect_rc 2 "leader.B" "$leader" --set "leader.B=[60,60,-1,0.3,0.3,0.2]"
expect_rc 2 "delta6.variant" "$leader" --set delta6.variant=triple
expect_rc 2 "leader.notch.lambda" "$leader" --set leader.notch.lambda=2
expect_rc 2 "follower.K" "$follower" --set "follower.K=[300,300,-500,2.4,2.4,1.2]"
expect_rc 2 "follower.damping_on" "$follower" --set follower.damping_on=friction
expect_rc 2 "follower.max_step" "$follower" --set "follower.max_step=[0,1,1,1,1,1]"
echo "ok: d6-leader / d6-follower command lines"
