#!/usr/bin/env bash
# The README's two-terminal recipe, on a private udp: bus: delta6-virtual fed
# with one still count line, d6cat reading it. Also what a new user tripped
# over: lines reach a pipe as they are printed (not at exit); status and
# fault bits by name; a refused --rate names the maximum and leaves the
# stream as it was; --save; --quiet says it printed nothing; --duration 1e300
# (was undefined behaviour) works. Every wait is bounded; the sensor is
# stopped by its PID.
set -u
vs=$1 cat=$2 fail=0
# Generous ACK timeouts: the suite also runs under ASan on a loaded machine.
to="--timeout-ms 3000"
bus="udp:239.255.7.$((10 + $$ % 200)):$((30000 + $$ % 20000))"
tmp=$(mktemp -d)
sensor_pid=
cleanup() {
  exec 3>&- 2>/dev/null  # end of input: the sensor exits
  if [ -n "$sensor_pid" ]; then
    for _ in 1 2 3 4 5 6 7 8 9 10; do kill -0 "$sensor_pid" 2>/dev/null || break; sleep 0.1; done
    kill "$sensor_pid" 2>/dev/null
    wait "$sensor_pid" 2>/dev/null
  fi
  rm -rf "$tmp"
}
trap cleanup EXIT
bad() { echo "FAIL: $*"; fail=1; }

# Terminal 1: the virtual sensor, real time, the neutral pose held (its
# input stays open until the end of this script).
mkfifo "$tmp/counts"
"$vs" --can "$bus" --flash "$tmp/flash.bin" --quiet < "$tmp/counts" &
sensor_pid=$!
exec 3>"$tmp/counts"
echo "0 0 0 0 0 0" >&3
sleep 0.3

# Terminal 2: d6cat. At 5 Hz three lines are far less than a pipe buffer:
# they reach `head -n 3` only because d6cat flushes each line, so head
# returns long before --duration (20 s) ends.
timeout 20 "$cat" --can "$bus" $to --rate 5 >/dev/null 2>&1 || bad "--rate 5 exited $?"
t0=$(date +%s%N)
timeout 30 bash -c "\"$cat\" --can \"$bus\" --duration 20 2>/dev/null | head -n 3 > \"$tmp/head.txt\""
ms=$(( ($(date +%s%N) - t0) / 1000000 ))
[ "$(wc -l < "$tmp/head.txt")" -eq 3 ] || bad "head -n 3 got $(wc -l < "$tmp/head.txt") lines"
[ "$ms" -lt 10000 ] || bad "d6cat | head -n 3 took $ms ms at 5 Hz: lines not flushed as printed"
# (at 5 Hz the sensor answers a command on its next tick, up to 200 ms later)
timeout 20 "$cat" --can "$bus" $to --rate 1000 >/dev/null 2>&1 || bad "--rate 1000 exited $?"
grep -q 'st=0x10\[NOT_ZEROED\]' "$tmp/head.txt" || bad "status bits not named: $(head -1 "$tmp/head.txt")"

out=$(timeout 20 "$cat" --can "$bus" $to --query 2>&1); rc=$?
echo "$out" | grep -qE 'faults=0x[0-9a-f]{4}\[([A-Z_]+,)*NOT_ZEROED(,[A-Z_]+)*\]' || bad "faults not named (exit $rc): $out"
echo "$out" | grep -qE 'ack query ok .* config_crc=0x[0-9a-f]{8}' || bad "query ACK CRC not in hex: $out"
echo "$out" | grep -qE 'info .* config_crc=0x[0-9a-f]{8}' || bad "INFO CRC not in hex: $out"

# A refused rate names the maximum for the content and layout; the stream stays.
out=$(timeout 20 "$cat" --can "$bus" $to --rate 3000 --content all 2>&1); rc=$?
[ $rc -eq 1 ] || bad "--rate 3000 --content all exited $rc"
echo "$out" | grep -q 'at most 984 Hz for wrench+pose+raw in the classic layout' || bad "refusal: $out"
out=$(timeout 20 "$cat" --can "$bus" $to --query 2>&1)
echo "$out" | grep -q 'content=wrench+pose layout=classic rate=1000 Hz' || bad "stream changed by a refused setting: $out"

# SAVE: the stream in effect becomes the boot values (the flash file changes).
before=$( { md5sum < "$tmp/flash.bin"; } 2>/dev/null || echo none)
out=$(timeout 20 "$cat" --can "$bus" $to --rate 500 --save 2>&1); rc=$?
[ $rc -eq 0 ] || bad "--rate 500 --save exited $rc: $out"
echo "$out" | grep -qE 'ack save ok .* config_crc=0x[0-9a-f]{8}' || bad "save: $out"
[ "$( { md5sum < "$tmp/flash.bin"; } 2>/dev/null)" != "$before" ] || bad "--save did not write the flash file"

# --quiet prints no sample and says so.
timeout 20 "$cat" --can "$bus" --quiet --count 5 >"$tmp/q.out" 2>"$tmp/q.err" || bad "--quiet exited $?"
[ ! -s "$tmp/q.out" ] || bad "--quiet printed samples"
grep -q '5 samples counted (not printed: --quiet)' "$tmp/q.err" || bad "--quiet summary: $(cat "$tmp/q.err")"

# An absurd duration is no end (was a float → int64 overflow).
timeout 20 "$cat" --can "$bus" --duration 1e300 --count 3 >"$tmp/d.out" 2>&1 || bad "--duration 1e300 exited $?"
[ "$(grep -c ' seq=' "$tmp/d.out")" -eq 3 ] || bad "--duration 1e300 --count 3: $(cat "$tmp/d.out")"
timeout 10 "$cat" --can "$bus" --duration nan >/dev/null 2>&1; [ $? -eq 2 ] || bad "--duration nan not refused"

[ $fail -eq 0 ] && echo "ok: two-terminal recipe, flushed lines, names, rate refusal, save, quiet, duration"
exit $fail
