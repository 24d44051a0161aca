# Guest side of kernel_interop (busybox sh, root, vcan0 = CAN FD):
#  1. delta6-virtual streams on socketcan:vcan0 in real time, its counts
#     changing every few ms (a feeder loop), while `candump -L` records vcan0;
#  2. d6cat on socketcan:vcan0: commands with ACKs (zero, query, tare,
#     clear-tare, set-stream classic and FD), and decoded samples in both
#     layouts, kept for the host-side comparison with cantools;
#  3. cansend: a tare command, a too-short command, one with a reserved byte
#     set and one with an unknown opcode; candump shows the ACK / NACKs;
#  4. `ip link set vcan0 down` mid-stream and up again: d6cat reports it and
#     goes on by itself, and so does the sensor;
#  5. delta6d on socketcan:vcan0 beside them, LCM on the guest's loopback:
#     delta6d-probe sees its samples, gets a tare request answered and
#     follows its health through a second vcan0 outage (not OK, then OK).
# Files left in $D6_GUEST_OUT go back to the host (check_interop.py).
# Needs $D6_BIN_DIR/{delta6-virtual,d6cat,delta6d}, candump, cansend;
# $1: delta6d-probe (tests/kernel/delta6d_probe.cpp).
bin=$D6_BIN_DIR
probe=$1
out=$D6_GUEST_OUT
can=socketcan:vcan0
fails=0
fail() { echo "FAIL: $*"; fails=$((fails + 1)); }
has() { grep -q "$2" "$1" || fail "$1 lacks '$2'"; }
pids=""
stop_all() {
  for p in $pids; do kill "$p" 2>/dev/null; done
  for p in $pids; do wait "$p" 2>/dev/null; done
  pids=""
}
trap stop_all EXIT

candump -L vcan0 >"$out/candump.log" 2>/tmp/candump.err &
cd_pid=$!
pids="$pids $cd_pid"
# Counts near a neutral pose that ZERO stores below, moving every 5 ms, so
# that consecutive samples differ (the host matches them by value).
mkfifo /tmp/counts
(
  i=0
  while :; do
    echo "$((8000 + i % 61)) $((8100 + (i * 7) % 53)) $((8200 + (i * 3) % 47)) $((8300 + (i * 5) % 43)) $((8400 + (i * 11) % 59)) $((8500 + (i * 13) % 41))"
    i=$((i + 1))
    usleep 5000
  done
) >/tmp/counts &
feed_pid=$!
pids="$pids $feed_pid"
"$bin/delta6-virtual" --can $can --counts stdin --rate 100 --flash /tmp/flash.bin \
  </tmp/counts 2>"$out/delta6-virtual.err" &
vs_pid=$!
pids="$pids $vs_pid"

d6() { "$bin/d6cat" --can $can --timeout-ms 2000 "$@"; }

echo "== commands with ACKs =="
# ZERO is refused (NACK fault) until the sensor has read its first counts:
# a few tries while it starts.
tries=0
until d6 --zero --query >/tmp/cmd1.txt 2>&1; do
  tries=$((tries + 1))
  cat /tmp/cmd1.txt
  [ $tries -lt 10 ] || { fail "d6cat --zero --query"; break; }
  usleep 300000
done
cat /tmp/cmd1.txt
has /tmp/cmd1.txt "ack zero ok"
has /tmp/cmd1.txt "ack query ok"
has /tmp/cmd1.txt "protocol=2"
d6 --tare --clear-tare >/tmp/cmd2.txt 2>&1 || fail "d6cat --tare --clear-tare: exit $?"
cat /tmp/cmd2.txt
has /tmp/cmd2.txt "ack tare ok"
has /tmp/cmd2.txt "ack clear-tare ok"

echo "== classic stream: 100 samples =="
d6 --layout classic --rate 100 >/tmp/cmd3.txt 2>&1 || fail "d6cat --layout classic: exit $?"
has /tmp/cmd3.txt "ack set-stream rate=100 content=wrench+pose layout=classic ok"
d6 --count 100 >"$out/d6cat-classic.txt" 2>/tmp/classic.err || fail "d6cat --count 100: exit $?"
cat /tmp/classic.err
head -n 2 "$out/d6cat-classic.txt"
[ "$(grep -c ' F=\[' "$out/d6cat-classic.txt")" -eq 100 ] || fail "not 100 classic samples"
has /tmp/classic.err "lost 0 samples"

echo "== FD stream: 100 samples =="
d6 --layout fd --rate 200 >/tmp/cmd4.txt 2>&1 || fail "d6cat --layout fd: exit $?"
cat /tmp/cmd4.txt
has /tmp/cmd4.txt "layout=fd ok"
d6 --count 100 >"$out/d6cat-fd.txt" 2>/tmp/fd.err || fail "d6cat --count 100 (FD): exit $?"
cat /tmp/fd.err
head -n 2 "$out/d6cat-fd.txt"
[ "$(grep -c ' F=\[' "$out/d6cat-fd.txt")" -eq 100 ] || fail "not 100 FD samples"
has /tmp/fd.err "lost 0 samples"
d6 --layout classic --rate 100 >/dev/null 2>&1 || fail "back to classic"

echo "== cansend: tare, too short, reserved byte, unknown opcode =="
# Each: one ACK frame (id 0x020, node 0) expected within 3 s, echoing
# opcode and token; byte 2 is the result (0 ok, 2 length, 3 argument, 1 opcode).
ack_for() {  # ack_for FRAME EXPECTED_ACK_PREFIX
  candump -L -n 1 -T 3000 vcan0,020:7FF >/tmp/ack.txt 2>&1 &
  a=$!
  usleep 200000
  cansend vcan0 "$1" || fail "cansend $1"
  wait $a
  echo "cansend $1 -> $(cat /tmp/ack.txt)"
  grep -q "vcan0 $2" /tmp/ack.txt || fail "$1: expected an ACK $2..."
}
ack_for 010#01AA000000000000 020#01AA00
d6 --count 3 >/tmp/tared.txt 2>/dev/null
# D6_CAN_ST_TARED is 0x08: the low hex digit of st= is 8..f.
[ "$(grep -cE 'st=0x.[89a-f](\[[A-Z_,]*TARED[A-Z_,]*\])? ' /tmp/tared.txt)" -eq 3 ] || fail "samples after the cansend tare are not flagged tared"
ack_for 010#01BB 020#01BB02
ack_for 010#01CC0000000000FF 020#01CC03
ack_for 010#EEDD000000000000 020#EEDD01
ack_for 010#02EE000000000000 020#02EE00   # clear-tare again
kill "$cd_pid"
wait "$cd_pid" 2>/dev/null

echo "== vcan0 down mid-stream, then up =="
d6 --duration 7 >"$out/d6cat-linkdown.txt" 2>"$out/d6cat-linkdown.err" &
l_pid=$!
sleep 2
ip link set vcan0 down || fail "ip link set vcan0 down"
echo "vcan0 down at ~2 s"
sleep 2
ip link set vcan0 up || fail "ip link set vcan0 up"
echo "vcan0 up at ~4 s"
wait $l_pid || fail "d6cat through the link outage: exit $?"
cat "$out/d6cat-linkdown.err"
has "$out/d6cat-linkdown.err" "vcan0 is down"
has "$out/d6cat-linkdown.err" "receiving again after"
# Samples before the outage, none during it (the longest gap between two
# samples spans most of the 2 s), and again after it.
awk '/ seq=/ { t = $1 + 0; if (n && t - last > gap) { gap = t - last; at = n } last = t; n++ }
     END { printf "samples %d: longest gap %.3f s after sample %d\n", n, gap, at;
           exit !(gap > 1.5 && gap < 3.5 && at > 20 && n - at > 20) }' \
  "$out/d6cat-linkdown.txt" || fail "samples do not stop during the outage and resume after it"
kill -0 "$vs_pid" 2>/dev/null || fail "delta6-virtual did not survive the outage"

echo "== delta6d on socketcan:vcan0, LCM on the guest's loopback =="
# The same sensor through the runtime's daemon: delta6d-probe (LCM) sees the
# samples, sends a tare request and gets its reply, and follows delta6d's
# HEALTH while vcan0 goes down for 2 s and comes back. LCM's udpm provider
# sends to a multicast group: the guest's loopback needs the route that
# scripts/setup adds on the host.
ip route add 239.0.0.0/8 dev lo src 127.0.0.1 2>/dev/null
ip route show 239.0.0.0/8 | grep -q 'dev lo' || fail "no multicast route on lo"
lcm_url="udpm://239.255.76.67:7667?ttl=0"
# 20 Hz (80 frames/s): an ASan delta6d in the emulated guest does not keep up
# with 400 frames/s (the kernel drops what overflows its socket: real loss).
d6 --layout classic --rate 20 >/tmp/cmd5.txt 2>&1 || fail "d6cat --rate 20: exit $?"
has /tmp/cmd5.txt "ack set-stream rate=20 "
"$bin/delta6d" --can $can --lcm-url "$lcm_url" --no-realtime >"$out/delta6d.log" 2>&1 &
dd_pid=$!
pids="$pids $dd_pid"
: >"$out/delta6d-probe.txt"
"$probe" --lcm-url "$lcm_url" --seconds 240 --tare-at 0.5 >"$out/delta6d-probe.txt" 2>&1 &
pr_pid=$!
pids="$pids $pr_pid"
# The steps follow the probe's output, not the clock: under TCG (and more so
# with ASan) delta6d and the probe take seconds to start. Each wait is bounded.
probe_says() {  # probe_says SECONDS AWK-CONDITION: until the probe's output meets it
  n=0
  until awk "$2"' { found = 1 } END { exit !found }' "$out/delta6d-probe.txt"; do
    n=$((n + 1))
    [ $n -le $(($1 * 10)) ] || return 1
    usleep 100000
  done
}
probe_says 90 '/^reply id=[0-9]+ ok=1 /' || fail "delta6d: no ok reply to the tare request in 90 s"
probe_says 30 '/^health .* state=1 received=[1-9]/' || fail "delta6d: no OK health with samples in 30 s"
sleep 1
h0=$(grep -c '^health ' "$out/delta6d-probe.txt")
ip link set vcan0 down || fail "ip link set vcan0 down"
echo "vcan0 down"
sleep 2
ip link set vcan0 up || fail "ip link set vcan0 up"
echo "vcan0 up"
# Reported and recovered by itself: since the outage began, a health that is
# not OK (FAULT "port down", or DEGRADED "no samples"), then OK again.
probe_says 60 '/^health / && ++h > '"$h0"' { if ($3 != "state=1") f = 1; else if (f) ok = 1 } ok' ||
  fail "delta6d: health not down and OK again within 60 s of the outage"
sleep 3
kill "$pr_pid"
wait "$pr_pid" || fail "delta6d-probe: exit $?"
kill "$dd_pid"
wait "$dd_pid" || fail "delta6d: exit $? on SIGTERM"
cat "$out/delta6d-probe.txt"
grep -E 'event=(start|port|stream|heartbeat|samples|request|stop)' "$out/delta6d.log"
# The tare is answered and the samples after it are flagged tared.
grep -qE '^reply id=[0-9]+ ok=1 error_code=0 ' "$out/delta6d-probe.txt" || fail "delta6d: no ok reply to the tare request"
has "$out/delta6d.log" "event=port state=failed uri=$can reason=\"socketcan: vcan0 is down (ENETDOWN)\""
has "$out/delta6d.log" "event=stop"
# Every sample after the reply flagged tared; samples before, none during the
# outage, and again after it, by themselves; health OK at the end (1 OK,
# 2 DEGRADED, 3 FAULT). Counts are loose (20 Hz, and TCG stalls).
awk '/^summary / {
       for (i = 2; i <= NF; i++) { split($i, kv, "="); v[kv[1]] = kv[2] }
       n = split(v["states"], st, ",")
       ok = v["samples"] > 50 && v["seq_backwards"] == 0 && v["after_reply"] > 20 &&
            v["tared_after_reply"] == v["after_reply"] &&
            v["longest_gap_s"] > 1.5 && v["longest_gap_s"] < 8 &&
            v["samples_after_gap"] > 20 && v["valid"] + 3 >= v["samples"] && st[n] == 1
       found = 1 }
     END { exit !(found && ok) }' "$out/delta6d-probe.txt" ||
  fail "delta6d: samples, tare, outage or recovery not as expected (summary above)"
# The outage is not sequence loss: the last health says lost=0.
tail_health=$(grep '^health ' "$out/delta6d-probe.txt" | tail -n 1)
echo "$tail_health" | grep -q ' state=1 .* lost=0 ' || fail "delta6d: last health not OK with lost=0: $tail_health"

stop_all
echo "interop (guest side): $fails failure(s)"
[ $fails -eq 0 ]
