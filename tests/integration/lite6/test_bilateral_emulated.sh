#!/usr/bin/env bash
# `d6-launch sim/launch/bilateral.yaml --arms emulated`, short: the leader's
# armd runs the Lite6 driver against lite6-emu, whose arm is world-L's (the
# controller protocol in the middle of the bilateral simulation). With this
# test's own LCM URL, CAN buses, UDP and Lite6 ports: d6-launch exits 0, the
# leader's armd ran the lite6 driver and its link came up, the emulator
# accepted servo targets with no controller error, the arm states and
# commands of both sides are in the log, metrics.json (d6-log) has E_sum >= 0.
# Also: --dry-run of both modes picks the right armd-L, and the real-host
# launch files (host/launch) expand. Skipped (77) when a process is not built.
set -u
bin=$(readlink -f "$1") src=$(readlink -f "$2")
for b in d6sim delta6-virtual delta6d armd d6-leader d6-follower d6-log lite6-emu d6-launch; do
  [ -x "$bin/$b" ] || { echo "skipped: $bin/$b is not built"; exit 77; }
done
ip route get 239.255.76.67 2>/dev/null | grep -q 'dev lo' || { echo "skipped: no multicast route on lo (scripts/setup adds it)"; exit 77; }
t=$(mktemp -d); trap 'rm -rf "$t"' EXIT
fail=0
no() { echo "FAIL: $*"; fail=1; }
p=$(( 33000 + ($$ % 1500) * 20 ))
vars=(--lcm-url "udpm://239.255.76.68:$p?ttl=0"
  --var can_l="udp:239.255.6.9:$((p + 11))" --var can_f="udp:239.255.6.10:$((p + 12))"
  --var counts_l=$((p + 13)) --var counts_f=$((p + 14)) --var arm_l=$((p + 15)) --var arm_f=$((p + 16))
  --var lite6_cmd=$((p + 17)) --var lite6_report=$((p + 18)) --var params="$src/sim/config/params.yaml")

# The two modes expand to different leader arms; the real-host files expand.
"$bin/d6-launch" "$src/sim/launch/bilateral.yaml" --dry-run "${vars[@]}" >"$t/dry-sim" || no "dry-run (sim) failed"
"$bin/d6-launch" "$src/sim/launch/bilateral.yaml" --dry-run --arms emulated "${vars[@]}" >"$t/dry-emu" || no "dry-run (emulated) failed"
grep -q '^armd-L:.* --driver sim ' "$t/dry-sim" || no "sim mode: armd-L is not the sim driver"
grep -q '^lite6-emu-L:' "$t/dry-sim" && no "sim mode runs lite6-emu"
grep -q "^armd-L:.* --driver lite6 --host 127.0.0.1 .*cmd_port=$((p + 17))" "$t/dry-emu" || no "emulated mode: armd-L is not the lite6 driver"
grep -q "^lite6-emu-L:.* --world-arm $((p + 15)) " "$t/dry-emu" || no "emulated mode: no lite6-emu on world-L's arm"
grep -q '^armd-F:.* --driver sim ' "$t/dry-emu" || no "emulated mode: the follower changed"
"$bin/d6-launch" "$src/host/launch/lite6-leader.yaml" --dry-run >"$t/dry-l6" || no "host/launch/lite6-leader.yaml does not expand"
grep -q '^armd:.* --driver lite6 --host 192.168.1.185 ' "$t/dry-l6" || no "lite6-leader: armd line: $(grep ^armd: "$t/dry-l6")"
"$bin/d6-launch" "$src/host/launch/fr3-follower.yaml" --dry-run --var arm_host=10.0.0.5 >"$t/dry-fr3" || no "host/launch/fr3-follower.yaml does not expand"
grep -q '^armd:.* --driver fr3 --host 10.0.0.5 ' "$t/dry-fr3" || no "fr3-follower: armd line: $(grep ^armd: "$t/dry-fr3")"

"$bin/d6-launch" "$src/sim/launch/bilateral.yaml" --arms emulated --out "$t/run" --duration "${D6_EMULATED_S:-10}" \
  --net good "${vars[@]}" >"$t/out" 2>"$t/err"
rc=$?
[ $rc -eq 0 ] || { no "d6-launch exited $rc"; tail -20 "$t/err"; tail -40 "$t/out"; }
grep -q 'driver=lite6' "$t/run/logs/armd-L.log" || no "armd-L did not run the lite6 driver"
grep -q 'event=link state=up driver=lite6' "$t/run/logs/armd-L.log" || no "the Lite6 link never came up: $(tail -5 "$t/run/logs/armd-L.log")"
s="$t/run/stats/lite6-emu-L.txt"
[ -s "$s" ] && cat "$s" || no "no lite6-emu summary"
acc=$(awk '$1 == "servo_accepted" { print $2 }' "$s" 2>/dev/null)
err=$(awk '$1 == "error" { print $2 }' "$s" 2>/dev/null)
# 250 Hz once the driver is up; an ASan build on a loaded machine starts late and runs slower.
awk -v a="${acc:-0}" 'BEGIN { exit !(a > 50) }' || no "lite6-emu accepted ${acc:-no} servo targets (want > 50 in the run)"
[ "${err:-x}" = 0 ] || no "lite6-emu ended with controller error ${err:-?}"
"$bin/d6-log" channels "$t/run/run.lcmlog" >"$t/ch" 2>&1 || no "d6-log channels failed: $(cat "$t/ch")"
for c in L.ARM_STATE F.ARM_STATE L.ARM_COMMAND F.ARM_COMMAND TELEOP_SETPOINT TELEOP_FEEDBACK; do
  grep -q "^$c " "$t/ch" || no "no $c in the log"
done
"${D6_PYTHON:-python3}" - "$t/run/metrics.json" <<'PY' || fail=1
import json, sys
m = json.load(open(sys.argv[1]))
print({k: m.get(k) for k in ("E_sum_min_j", "E_sum_final_j", "contact_force_mean_n", "force_tracking_rmse_n", "contact_samples")})
if not m["E_sum_min_j"] >= -1e-3:
    print("FAIL: E_sum went negative:", m["E_sum_min_j"]); sys.exit(1)
PY
[ $fail -eq 0 ] && echo "ok: bilateral launch --arms emulated"
exit $fail
