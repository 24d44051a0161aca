#!/usr/bin/env bash
# A short run of sim/launch/bilateral-dds.yaml (every process of both sides, the
# real sensor path, the teleop leg over DDS through the secured d6-server) with
# this test's own LCM URL, CAN buses, UDP ports and DDS domain:
# d6-launch exits 0, the log has both sides' sensor samples (over 100 Hz), arm
# states and commands (rates are not checked further: a loaded machine runs
# slower; the figures are `make bench`'s), the worlds' truth, no teleop channel on
# LCM (the nodes' leg is DDS), the server's session log with both teleop streams
# relayed, the nodes paired, and
# metrics.json (d6-log, the post command) has the bilateral keys with
# E_sum >= 0 (normal build). Skipped (77) when a process of another component is not built.
set -u
bin=$(readlink -f "$1") src=$(readlink -f "$2") domain=$3 build=${4:-normal}
# In the sanitizer build the 1 kHz sensor path runs far slower (69-84 Hz measured on the
# loaded 2-core machine), so the nodes hold on stale inputs most of the time: there the
# run is a memory-safety run of every process (each must exit 0 on SIGINT, the PKI made,
# the session paired, metrics written) without the rate, freshness and passivity checks
# (E_sum >= 0 holds for the loops at their rates; with the nodes holding on stale inputs
# it went to -0.09 J in one loaded run). The secured handshake there takes 3-5 s of the
# run before the session is active (once in CI it took all but the last moments of an
# 8 s run, and no feedback was relayed), so the run is twice as long.
timing=1 duration=8
[ "$build" = sanitize ] && timing=0 duration=16
for b in d6sim delta6-virtual delta6d armd d6-leader d6-follower d6-log d6-server; do
  [ -x "$bin/$b" ] || { echo "skipped: $bin/$b is not built"; exit 77; }
done
command -v openssl >/dev/null || { echo "skipped: openssl (scripts/pki) not installed"; exit 77; }
ip route get 239.255.76.67 2>/dev/null | grep -q 'dev lo' || { echo "skipped: no multicast route on lo (scripts/setup adds it)"; exit 77; }
t=$(mktemp -d); trap 'rm -rf "$t"' EXIT
p=$(( 30000 + ($$ % 1500) * 20 ))
"$bin/d6-launch" "$src/sim/launch/bilateral-dds.yaml" --out "$t/run" --duration $duration --net good --var domain="$domain" \
  --lcm-url "udpm://239.255.76.67:$p?ttl=0" \
  --var can_l="udp:239.255.6.7:$((p + 11))" --var can_f="udp:239.255.6.8:$((p + 12))" \
  --var counts_l=$((p + 13)) --var counts_f=$((p + 14)) --var arm_l=$((p + 15)) --var arm_f=$((p + 16)) \
  --var params="$src/sim/config/params.yaml" >"$t/out" 2>"$t/err"
rc=$?
fail=0
no() { echo "FAIL: $*"; fail=1; }
[ $rc -eq 0 ] || { no "d6-launch exited $rc"; tail -20 "$t/err"; tail -40 "$t/out"; }
"$bin/d6-log" channels "$t/run/run.lcmlog" >"$t/ch" 2>&1 || no "d6-log channels failed: $(cat "$t/ch")"
cat "$t/ch"
rate() { awk -v c="$1" '$1 == c { print $4 }' "$t/ch"; }
for c in L.DELTA6_SAMPLE F.DELTA6_SAMPLE; do
  [ $timing = 1 ] || break
  r=$(rate $c); awk -v r="${r:-0}" 'BEGIN { exit !(r > 100 && r < 1200) }' || no "$c at ${r:-no} Hz, want samples flowing (1 kHz on an idle machine)"
done
for c in L.ARM_STATE F.ARM_STATE L.ARM_COMMAND F.ARM_COMMAND L.SIM_TRUTH F.SIM_TRUTH L.HEALTH F.HEALTH; do
  grep -q "^$c " "$t/ch" || no "no $c in the log"
done
grep -q "^TELEOP_" "$t/ch" && no "teleop channels on LCM: the nodes' leg should be DDS"
"$bin/d6-log" channels "$t/run/sessions/s1.lcmlog" >"$t/sch" 2>&1 || no "the server's session log: $(cat "$t/sch")"
min=50; [ $timing = 1 ] || min=0
for c in TELEOP_SETPOINT TELEOP_FEEDBACK SERVER_RELAY; do
  awk -v c="$c" -v m=$min '$1 == c && $3 > m { f = 1 } END { exit !f }' "$t/sch" || no "the server's session log has no (or few) $c"
done
grep -q "paired=true" "$t/run/logs/d6-leader.log" || no "the leader never saw its session paired"
grep -q "paired=true" "$t/run/logs/d6-follower.log" || no "the follower never saw its session paired"
if [ $timing = 1 ]; then
  grep -q "event=teleop state=fresh" "$t/run/logs/d6-follower.log" || no "no setpoints reached the follower"
  grep -q "event=teleop state=fresh" "$t/run/logs/d6-leader.log" || no "no feedback reached the leader"
fi
[ -s "$t/run/pki/server/cyclone.xml" ] || no "the pre: step made no PKI"
[ -s "$t/run/metrics.json" ] || no "no metrics.json"
for k in E_sum_min_j E_sum_final_j contact_force_mean_n force_tracking_rmse_n; do
  grep -q "\"$k\"" "$t/run/metrics.json" || no "metrics.json lacks $k"
done
"${D6_PYTHON:-python3}" - "$t/run/metrics.json" $timing <<'PY' || fail=1
import json, sys
m = json.load(open(sys.argv[1]))
print({k: m[k] for k in ("E_sum_min_j", "E_sum_final_j", "contact_force_mean_n", "force_tracking_rmse_n", "contact_samples")})
if sys.argv[2] == "1" and not m["E_sum_min_j"] >= -1e-3:
    print("FAIL: E_sum went negative:", m["E_sum_min_j"]); sys.exit(1)
PY
for n in pki server world-L world-F sensor-L sensor-F delta6d-L delta6d-F armd-L armd-F d6-leader d6-follower logger metrics; do
  [ -s "$t/run/logs/$n.log" ] || [ "$n" = sensor-L ] || [ "$n" = sensor-F ] || no "no log of $n"
done
if [ $fail -ne 0 ]; then
  for n in server d6-follower d6-leader; do echo "--- tail of $n.log"; tail -15 "$t/run/logs/$n.log" 2>/dev/null; done
  cat "$t/sch" 2>/dev/null
fi
[ $fail -eq 0 ] && echo "ok: bilateral launch through d6-server"
exit $fail
