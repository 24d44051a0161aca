#!/usr/bin/env bash
# A short run of sim/launch/bilateral.yaml (every process of both sides, the
# real sensor path) with this test's own LCM URL, CAN buses and UDP ports:
# d6-launch exits 0, the log has both sides' sensor samples (over 100 Hz), arm
# states and commands (rates are not checked further: a loaded machine runs
# slower; the figures are `make bench`'s), the teleop streams, the worlds' truth, and
# metrics.json (d6-log, the post command) has the bilateral keys with
# E_sum >= 0. Skipped (77) when a process of another component is not built.
set -u
bin=$(readlink -f "$1") src=$(readlink -f "$2")
for b in d6sim delta6-virtual delta6d armd d6-leader d6-follower d6-log; do
  [ -x "$bin/$b" ] || { echo "skipped: $bin/$b is not built"; exit 77; }
done
ip route get 239.255.76.67 2>/dev/null | grep -q 'dev lo' || { echo "skipped: no multicast route on lo (scripts/setup adds it)"; exit 77; }
t=$(mktemp -d); trap 'rm -rf "$t"' EXIT
p=$(( 30000 + ($$ % 1500) * 20 ))
"$bin/d6-launch" "$src/sim/launch/bilateral.yaml" --out "$t/run" --duration 8 --net good \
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
  r=$(rate $c); awk -v r="${r:-0}" 'BEGIN { exit !(r > 100 && r < 1200) }' || no "$c at ${r:-no} Hz, want samples flowing (1 kHz on an idle machine)"
done
for c in L.ARM_STATE F.ARM_STATE L.ARM_COMMAND F.ARM_COMMAND TELEOP_SETPOINT TELEOP_FEEDBACK L.SIM_TRUTH F.SIM_TRUTH L.HEALTH F.HEALTH; do
  grep -q "^$c " "$t/ch" || no "no $c in the log"
done
[ -s "$t/run/metrics.json" ] || no "no metrics.json"
for k in E_sum_min_j E_sum_final_j contact_force_mean_n force_tracking_rmse_n; do
  grep -q "\"$k\"" "$t/run/metrics.json" || no "metrics.json lacks $k"
done
"${D6_PYTHON:-python3}" - "$t/run/metrics.json" <<'PY' || fail=1
import json, sys
m = json.load(open(sys.argv[1]))
print({k: m[k] for k in ("E_sum_min_j", "E_sum_final_j", "contact_force_mean_n", "force_tracking_rmse_n", "contact_samples")})
if not m["E_sum_min_j"] >= -1e-3:
    print("FAIL: E_sum went negative:", m["E_sum_min_j"]); sys.exit(1)
PY
for n in world-L world-F sensor-L sensor-F delta6d-L delta6d-F armd-L armd-F d6-leader d6-follower logger metrics; do
  [ -s "$t/run/logs/$n.log" ] || [ "$n" = sensor-L ] || [ "$n" = sensor-F ] || no "no log of $n"
done
[ $fail -eq 0 ] && echo "ok: bilateral launch"
exit $fail
