#!/usr/bin/env bash
# The bilateral run across three network namespaces through the secured
# d6-server: sim/launch/bilateral-dds-netns.yaml (each side's world,
# delta6-virtual, delta6d, armd, node and logger in its own namespace, the
# server in a third, joined by veth pairs; the server's namespace does not
# forward). Checks: d6-launch exits 0, the session was paired over the veths
# (the server's log), the run's metrics are sane (E_sum >= 0, contact reached
# with a plausible force), the follower moved, no arm or node fault, the
# server relayed both directions into its session log; the namespaces are gone
# afterwards. Needs root and `ip netns` (skipped with the reason otherwise).
#
#   netns_bilateral.sh BIN_DIR SOURCE_DIR WORKDIR [DURATION_S [sanitize]]
set -u
bin=$(cd "$1" && pwd) src=$(cd "$2" && pwd) work=$3 duration=${4:-12} build=${5:-normal}
if [ "$build" = sanitize ]; then
  echo "SKIP: in the sanitizer build the full stack runs its 1 kHz sensor path at 69-84 Hz on this 2-core machine" \
       "(the metrics would say nothing); the normal build runs it, dds_bilateral_launch runs every process sanitized"
  exit 77
fi
[ "$(id -u)" = 0 ] || { echo "SKIP: network namespaces need root"; exit 77; }
command -v ip >/dev/null || { echo "SKIP: no ip (iproute2)"; exit 77; }
command -v openssl >/dev/null || { echo "SKIP: no openssl for scripts/pki"; exit 77; }
for b in d6sim delta6-virtual delta6d armd d6-leader d6-follower d6-server d6-log d6-launch; do
  [ -x "$bin/$b" ] || { echo "SKIP: $bin/$b is not built"; exit 77; }
done
tag=t$(( $$ % 100000 ))
netns="$src/sim/launch/bilateral-dds-netns.sh"
probe=d6probe-$tag
if ! ip netns add "$probe" 2>/dev/null; then
  echo "SKIP: cannot create a network namespace here (ip netns add failed)"
  exit 77
fi
ip netns del "$probe"
cleanup() { bash "$netns" down "$tag" >/dev/null 2>&1 || true; }
trap cleanup EXIT
rm -rf "$work"
mkdir -p "$work"
fail=0
no() { echo "FAIL: $*"; fail=1; }
timeout -s INT $(( duration + 120 )) "$bin/d6-launch" "$src/sim/launch/bilateral-dds-netns.yaml" --out "$work/run" \
  --duration "$duration" --net good --var tag="$tag" >"$work/launch.out" 2>"$work/launch.err"
rc=$?
r=$work/run
[ $rc -eq 0 ] || { no "d6-launch exited $rc"; tail -20 "$work/launch.err"; tail -30 "$work/launch.out"; }
if [ $rc -eq 0 ]; then  # the launch file's post: removes them (after a failure: this script's trap)
  for n in d6srv d6lead d6fol; do
    ip netns list | grep -q "^$n-$tag\b" && no "namespace $n-$tag left behind"
  done
fi
grep -q "session=s1 state=active" "$r/logs/server.log" 2>/dev/null || no "the server never paired session s1"
grep -q "paired=true" "$r/logs/d6-follower.log" 2>/dev/null || no "the follower never saw its session paired"
[ -s "$r/sessions/s1.lcmlog" ] || no "no server session log"
[ -s "$r/metrics.json" ] || no "no metrics.json"
for s in L F; do
  "$bin/d6-log" csv "$r/run.lcmlog" "$s.ARM_STATE" --out "$work/arm-$s.csv" >/dev/null 2>&1 || no "no $s.ARM_STATE in the merged log"
  "$bin/d6-log" csv "$r/run.lcmlog" "$s.HEALTH" --out "$work/health-$s.csv" >/dev/null 2>&1 || no "no $s.HEALTH in the merged log"
done
"$bin/d6-log" channels "$r/sessions/s1.lcmlog" >"$work/session-channels" 2>&1 || no "server session log unreadable"
for c in TELEOP_SETPOINT TELEOP_FEEDBACK SERVER_RELAY; do
  grep -q "^$c " "$work/session-channels" || no "the server's session log has no $c"
done
"${D6_PYTHON:-python3}" - "$r/metrics.json" "$work" <<'PY' || fail=1
import csv, json, sys
m = json.load(open(sys.argv[1]))
w = sys.argv[2]
print({k: m[k] for k in ("E_sum_min_j", "E_sum_final_j", "contact_force_mean_n", "force_tracking_rmse_n", "contact_samples")})
bad = []
if not m["E_sum_min_j"] >= -1e-3: bad.append(f"E_sum went negative ({m['E_sum_min_j']})")
if not m["contact_samples"] > 0: bad.append("no contact")
if not 0.5 < m["contact_force_mean_n"] < 20: bad.append(f"contact force {m['contact_force_mean_n']} N implausible")
def rows(p):
    return list(csv.DictReader(open(p)))
z = [float(r["flange_pose_m_rad[2]"]) for r in rows(f"{w}/arm-F.csv")]
moved = max(z) - min(z) if z else 0.0
print(f"follower flange z range {moved * 1e3:.1f} mm over {len(z)} states")
if moved < 0.005: bad.append(f"the follower moved only {moved * 1e3:.2f} mm")
for s in "LF":
    # From the first POSITION state on: before it armd may report its link to a
    # world that is still starting (MODE_FAULT "no reply yet"), as on a loaded machine.
    # A link timeout that armd reports and recovers from within 0.5 s is its
    # guard doing its job when this VM stalls (seen once: both worlds silent
    # for 40 ms at the same instant, in a parallel ctest); it is printed. An
    # e-stop, another fault, or one that lasts is a failure.
    st = [(float(r["log_time_us"]) * 1e-6, int(r["mode"]), r["fault_text"]) for r in rows(f"{w}/arm-{s}.csv")]
    first = next((i for i, x in enumerate(st) if x[1] == 1), None)
    st = st[first:] if first is not None else st
    i = 0
    while i < len(st):
        t, mode, text = st[i]
        if mode == 3:
            bad.append(f"{s} arm in e-stop mode after it started following"); break
        if mode == 4:
            back = next((u for u, m, _ in st[i:] if m == 1), None)
            if "no reply from the sim world" not in text or back is None or back - t > 0.5:
                bad.append(f"{s} arm in fault mode after it started following ({text})"); break
            print(f"note: {s} arm link fault for {1e3 * (back - t):.0f} ms, recovered ({text})")
            while i < len(st) and st[i][1] != 1: i += 1
            continue
        i += 1
    states = [int(r["state"]) for r in rows(f"{w}/health-{s}.csv")]
    if any(st == 3 for st in states): bad.append(f"{s} node reported FAULT")
for b in bad: print("FAIL:", b)
sys.exit(1 if bad else 0)
PY
for n in d6-leader d6-follower; do
  grep -q "controller_faults=0" "$r/logs/$n.log" 2>/dev/null || no "$n: controller faults (or no stop line)"
done
[ $fail -eq 0 ] && echo "PASS: bilateral run across three namespaces"
exit $fail
