#!/usr/bin/env bash
# d6sim world's command line: --help, --print-config, and usage/config errors
# (exit 2, one line naming the key) before anything starts.
set -u
bin=$1 fail=0
tmp=$(mktemp); trap 'rm -f "$tmp"' EXIT
no() { echo "FAIL: $*"; fail=1; }
expect2() { # expect2 PATTERN ARGS...
  local pat=$1; shift
  "$bin" world --no-realtime "$@" </dev/null >/dev/null 2>"$tmp"; local rc=$?
  [ $rc -eq 2 ] || no "world $*: exit $rc, want 2"
  grep -q -- "$pat" "$tmp" || no "world $*: message lacks '$pat': $(cat "$tmp")"
  [ "$(wc -l <"$tmp")" -le 2 ] || no "world $*: more than a short reason: $(cat "$tmp")"
}
"$bin" world --help | grep -q -- '--arm-port' || no "--help"
"$bin" world --print-config --side follower --arm-port 9 | grep -q 'side: follower' || no "--print-config"
expect2 'world.arm_port' --side leader
expect2 'side' --side middle --arm-port 9000
expect2 'world.nope' --side leader --arm-port 9000 --set world.nope=1
expect2 'hand.nope' --side leader --arm-port 9000 --set sim.hand.nope=1
expect2 'world.counts' --side leader --arm-port 9000 --counts tcp:1.2.3.4:5
expect2 'world.counts' --side leader --arm-port 9000 --counts udp:127.0.0.1:0
expect2 'rates.f_physics_hz' --side leader --arm-port 9000 --set sim.rates.f_physics_hz=-1
expect2 'arm-port' --side leader --arm-port 70000
[ $fail -eq 0 ] && echo "ok: d6sim world command line"
exit $fail
