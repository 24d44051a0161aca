#!/usr/bin/env bash
# delta6-virtual's command line: --help, bad usage (exit 2, a malformed --can
# URI included), ports that do not open (exit 1 with a one-line reason).
set -u
bin=$1 fail=0
expect() { # expect CODE ARGS...
  local want=$1; shift
  "$bin" "$@" </dev/null >/dev/null 2>"$tmp"
  local got=$?
  if [ "$got" -ne "$want" ]; then echo "FAIL: delta6-virtual $* exited $got, want $want"; fail=1; fi
  if [ "$want" -ne 0 ] && [ "$(wc -l <"$tmp")" -ne 1 ]; then echo "FAIL: $*: not one line of reason"; fail=1; fi
}
tmp=$(mktemp); trap 'rm -f "$tmp"' EXIT
"$bin" --help | grep -q 'usage: delta6-virtual' || { echo "FAIL: --help"; fail=1; }
expect 2 --bogus
expect 2
expect 2 --can udp: --rate 0
expect 2 --can udp: --rate 9999
expect 2 --can nonsense:x
expect 2 --can udp:239.1.2.3:99999
expect 2 --can socketcan:
expect 1 --can socketcan:d6nosuchif0
expect 1 --can udp: --counts udp:nohost
expect 1 --can udp: --counts file.txt
[ $fail -eq 0 ] && echo "ok: delta6-virtual command line"
exit $fail
