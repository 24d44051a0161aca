#!/usr/bin/env bash
# Whole-stack faults in a simulated bilateral run (sim/launch/bilateral.yaml,
# every process of both sides, this test's own LCM URL, CAN buses and ports).
# d6-launch runs everything but the process under test (--skip); the test runs
# that one itself from d6-launch's own expanded command (--dry-run), kills it
# with SIGKILL mid-run and (kill_delta6d) starts it again. The recorded log
# is then checked by faults_check.py:
#   kill_delta6d  the follower's delta6d, killed while the follower presses
#                 the plate: the follower's arm command holds exactly from one
#                 control period after its sensor timeout, its feedback
#                 stops and the leader's watchdog zeroes its reference; after
#                 the restart the run resumes (samples, commands, feedback)
#                 with no command step above armd's step limit and no target
#                 refused (speed clamps while catching up are reported).
#   kill_world    the follower's world: armd-F reports MODE_FAULT and FAULT
#                 health and stays there, the follower node stops moving its
#                 command, the leader side runs on.
# Usage: test_bilateral_faults.sh BIN_DIR SRC_DIR CASE [normal|sanitize]
# In the sanitizer build it is skipped: its checks are bound to the control
# period and the sensor timeout (20 ms), and under ASan the 1 kHz sensor path
# runs far slower; test_bilateral_launch runs every process under the
# sanitizers.
# D6_KEEP=1 keeps the run's directory. Skipped (77) when a process of another component is not built or the
# loopback multicast route is missing.
set -u
bin=$(readlink -f "$1") src=$(readlink -f "$2") case=$3
if [ "${4:-normal}" = sanitize ]; then
  echo "skipped: timing-bound (hold within one 6.7 ms period after a 20 ms timeout); the sanitizer build runs the sensor path too slowly, test_bilateral_launch covers it"
  exit 77
fi
for b in d6sim delta6-virtual delta6d armd d6-leader d6-follower d6-log d6-launch; do
  [ -x "$bin/$b" ] || { echo "skipped: $bin/$b is not built"; exit 77; }
done
ip route get 239.255.76.67 2>/dev/null | grep -q 'dev lo' || { echo "skipped: no multicast route on lo (scripts/setup adds it)"; exit 77; }
case $case in
  kill_delta6d) victim=delta6d-F kill_at=15 restart_at=17 duration=24 ;;
  kill_world) victim=world-F kill_at=12 restart_at= duration=18 ;;
  *) echo "unknown case $case"; exit 2 ;;
esac
t=$(mktemp -d)
launch_pid= victim_pid=
cleanup() {
  for p in $victim_pid $launch_pid; do kill -TERM "$p" 2>/dev/null; done
  for _ in $(seq 50); do
    alive=0
    for p in $victim_pid $launch_pid; do kill -0 "$p" 2>/dev/null && alive=1; done
    [ $alive -eq 0 ] && break
    sleep 0.1
  done
  for p in $victim_pid $launch_pid; do kill -KILL "$p" 2>/dev/null; done
  if [ -n "${D6_KEEP:-}" ]; then echo "kept $t"; else rm -rf "$t"; fi
}
trap cleanup EXIT
p=$(( 30000 + ($$ % 1500) * 20 ))
args=("$src/sim/launch/bilateral.yaml" --out "$t/run" --net good
  --lcm-url "udpm://239.255.76.67:$p?ttl=0"
  --var can_l="udp:239.255.6.7:$((p + 11))" --var can_f="udp:239.255.6.8:$((p + 12))"
  --var counts_l=$((p + 13)) --var counts_f=$((p + 14)) --var arm_l=$((p + 15)) --var arm_f=$((p + 16))
  --var params="$src/sim/config/params.yaml")
line=$("$bin/d6-launch" "${args[@]}" --dry-run | grep "^$victim: ") || { echo "FAIL: no $victim in the launch file"; exit 1; }
read -r -a cmd <<<"${line#"$victim: "}"

start_victim() {  # its own process group, so that a kill reaches all of it
  setsid "${cmd[@]}" >>"$t/$victim.log" 2>&1 &
  victim_pid=$!
}
mkdir -p "$t/run"
t0=$(date +%s.%N)
since() { awk -v a="$t0" -v b="$(date +%s.%N)" 'BEGIN { print b - a }'; }
wait_until() {  # seconds since the launch, bounded by the run itself
  while awk -v s="$(since)" -v w="$1" 'BEGIN { exit !(s < w) }'; do sleep 0.05; done
}
"$bin/d6-launch" "${args[@]}" --duration "$duration" --skip "$victim" >"$t/launch.out" 2>"$t/launch.err" &
launch_pid=$!
# The victim starts when d6-launch would have started it (world: 0.3 s after
# the recorder; delta6d: 0.2 s after its sensor).
wait_until 0.5
start_victim
echo "started $victim (pid $victim_pid) at $(since) s"
wait_until "$kill_at"
kill -KILL -- "-$victim_pid" 2>/dev/null || kill -KILL "$victim_pid"
wait "$victim_pid" 2>/dev/null
echo "killed $victim at $(since) s"
victim_pid=
if [ -n "$restart_at" ]; then
  wait_until "$restart_at"
  start_victim
  echo "restarted $victim (pid $victim_pid) at $(since) s"
fi
# d6-launch stops by itself after --duration (bounded: the whole run plus its stop waits).
for _ in $(seq $(( (duration + 40) * 10 ))); do kill -0 "$launch_pid" 2>/dev/null || break; sleep 0.1; done
wait "$launch_pid"; rc=$?
launch_pid=
if [ -n "$victim_pid" ]; then kill -INT "$victim_pid"; for _ in $(seq 50); do kill -0 "$victim_pid" 2>/dev/null || break; sleep 0.1; done; wait "$victim_pid"; victim_pid=; fi
fail=0
[ $rc -eq 0 ] || { echo "FAIL: d6-launch exited $rc"; tail -30 "$t/launch.err"; fail=1; }
[ -s "$t/run/run.lcmlog" ] || { echo "FAIL: no run log"; exit 1; }
for c in F.DELTA6_SAMPLE F.ARM_COMMAND F.ARM_STATE F.HEALTH L.HEALTH TELEOP_FEEDBACK L.ARM_COMMAND; do
  "$bin/d6-log" csv "$t/run/run.lcmlog" "$c" --out "$t/$c.csv" 2>"$t/csv.err" || { echo "FAIL: d6-log csv $c: $(cat "$t/csv.err")"; fail=1; }
done
"${D6_PYTHON:-python3}" "$src/tests/integration/runtime/launch/faults_check.py" "$case" "$t" \
  "$("$bin/d6-follower" --print-config | awk '/sensor_s:/ { print $2 }')" || fail=1
if [ $fail -ne 0 ]; then
  echo "--- $victim log"; tail -20 "$t/$victim.log"
  echo "--- d6-follower log"; grep -E 'event=(hold|teleop|start|stop)' "$t/run/logs/d6-follower.log" | tail -20
  echo "--- armd-F log"; tail -10 "$t/run/logs/armd-F.log"
fi
[ $fail -eq 0 ] && echo "ok: bilateral $case"
exit $fail
