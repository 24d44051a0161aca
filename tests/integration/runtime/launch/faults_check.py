"""Checks a bilateral run with a killed process (test_bilateral_faults.sh).

Usage: faults_check.py CASE DIR SENSOR_TIMEOUT_S
DIR holds one CSV per channel from `d6-log csv` (NAME.csv). Prints what it
measured; exits 1 with a FAIL line per broken property.
"""
import csv
import math
import sys

NODE_PERIOD_S = 1.0 / 150.0   # the nodes' loop (loop.rate_hz)
ARMD_MAX_STEP_M = 0.002       # armd guard.max_step_m
ARMD_MAX_STEP_RAD = 0.02      # armd guard.max_step_rad
TELEOP_WATCHDOG_S = 0.25      # teleop.watchdog_timeout_s
MODE_POSITION, MODE_FAULT = 1, 4
GUARD_CLAMPED_STEP, GUARD_REFUSED = 2, 4
HEALTH_FAULT, HEALTH_STOPPING = 3, 4

case, d, sensor_timeout_s = sys.argv[1], sys.argv[2], float(sys.argv[3])
fails = []


def no(msg):
    print("FAIL:", msg)
    fails.append(msg)


def load(ch):
    with open(f"{d}/{ch}.csv", newline="") as f:
        return list(csv.DictReader(f))


def t_s(r, key="t_ns"):
    return int(r[key]) * 1e-9


def vec(r, name, n=6):
    return [float(r[f"{name}[{i}]"]) for i in range(n)]


def truthy(v):
    return v.strip().lower() in ("1", "true")


def held_after(cmds, t_from, t_to):
    """Commands published in [t_from, t_to): (count, max deviation from the first)."""
    w = [vec(r, "flange_pose_target_m_rad") for r in cmds if t_from <= t_s(r) < t_to]
    if not w:
        return 0, 0.0
    return len(w), max(max(abs(a - b) for a, b in zip(x, w[0])) for x in w)


def max_steps(cmds):
    """Largest position / rotation step between consecutive commands (seq n, n+1;
    a pair the recorder missed is not a step)."""
    cmds = sorted(cmds, key=lambda r: int(r["seq"]))
    dp = dr = 0.0
    for a, b in zip(cmds, cmds[1:]):
        if int(b["seq"]) != int(a["seq"]) + 1:
            continue
        pa, pb = vec(a, "flange_pose_target_m_rad"), vec(b, "flange_pose_target_m_rad")
        dp = max(dp, math.dist(pa[:3], pb[:3]))
        dr = max(dr, max(abs(math.remainder(y - x, 2 * math.pi)) for x, y in zip(pa[3:], pb[3:])))
    return dp, dr


samples = sorted(load("F.DELTA6_SAMPLE"), key=t_s)
cmds = load("F.ARM_COMMAND")
states = sorted(load("F.ARM_STATE"), key=t_s)
fhealth = load("F.HEALTH")
lhealth = load("L.HEALTH")
feedback = load("TELEOP_FEEDBACK")
lcmds = load("L.ARM_COMMAND")
def missing(rows, key):
    s = sorted(int(r[key]) for r in rows)
    return sum(b - a - 1 for a, b in zip(s, s[1:]) if 0 < b - a < 100)


print(f"recorder misses (by seq): {missing(samples, 'sensor_seq')} F samples, {missing(cmds, 'seq')} F commands")
print(f"log: {len(samples)} F samples, {len(cmds)} F commands, {len(states)} F states, "
      f"{len(feedback)} feedback, {len(lcmds)} L commands")
if len(samples) < 1000 or len(cmds) < 100:
    no("the run did not get going")
    sys.exit(1)

if case == "kill_delta6d":
    gaps = [(t_s(b) - t_s(a), i) for i, (a, b) in enumerate(zip(samples, samples[1:]))]
    gap, i = max(gaps)
    t_last, t_res = t_s(samples[i]), t_s(samples[i + 1])
    print(f"sensor outage: {gap:.3f} s")
    if gap < 1.0:
        no(f"no outage of the follower's samples (largest gap {gap:.3f} s)")
        sys.exit(1)
    before = [r for r in samples[: i + 1] if t_s(r) > t_last - 0.05 and truthy(r["valid"])]
    f_n = sum(math.hypot(*vec(r, "wrench_tcp_n_nm", 3)) for r in before) / max(len(before), 1)
    print(f"force at the kill: {f_n:.2f} N (mean of the last 50 ms)")
    if f_n < 1.0:
        no(f"not in contact at the kill: |F| = {f_n:.2f} N")
    hold_from = t_last + sensor_timeout_s + NODE_PERIOD_S
    n, dev = held_after(cmds, hold_from, t_res)
    print(f"follower commands during the outage (from timeout + 1 period): {n}, max deviation {dev:.2e}")
    if dev != 0.0:
        no(f"the follower's command moved during the outage by up to {dev:.3e}")
    moved_before = held_after(cmds, t_last - 1.0, t_last)[1]
    fb_out = [r for r in feedback if hold_from <= t_s(r, "source_time_ns") < t_res]
    print(f"feedback sent during the outage: {len(fb_out)}")
    if fb_out:
        no(f"{len(fb_out)} feedback messages sent while the follower's sensor was gone")
    lh = [r for r in lhealth if r["node"] == "d6-leader" and t_last + TELEOP_WATCHDOG_S + 0.3 <= t_s(r) < t_res]
    stale = [r for r in lh if "teleop=stale" in r["detail"]]
    print(f"leader health during the outage: {len(lh)} messages, {len(stale)} with teleop=stale")
    if not lh or len(stale) != len(lh):
        no("the leader's watchdog did not zero its reference during the outage (health not teleop=stale)")
    after = [r for r in samples if t_s(r) >= t_res]
    if not after or not all(truthy(r["valid"]) for r in after[100:]):
        no("samples did not resume valid after the restart")
    n2, dev2 = held_after(cmds, t_res + 0.5, t_res + 5.0)
    print(f"follower commands after the restart: {n2}, movement {dev2:.2e} (before the kill: {moved_before:.2e})")
    if n2 < 100 or dev2 < 1e-5:
        no("the follower did not resume commanding after the restart")
    if not [r for r in feedback if t_s(r, "source_time_ns") > t_res + 0.5]:
        no("feedback did not resume after the restart")
    dp, dr = max_steps(cmds)
    print(f"largest follower command step: {dp * 1e3:.3f} mm, {dr:.4f} rad "
          f"(armd limits {ARMD_MAX_STEP_M * 1e3:.1f} mm, {ARMD_MAX_STEP_RAD} rad)")
    if dp > ARMD_MAX_STEP_M or dr > ARMD_MAX_STEP_RAD:
        no("a command stepped more than armd's limit")
    # armd's speed limit (guard.max_speed_mps) also sets GUARD_CLAMPED_STEP: the
    # follower catching up after the outage can touch it for a few cycles; that
    # is the guard doing its job, reported here, not a step above the limit.
    guarded = [r for r in states if int(r["guard_flags"]) & GUARD_CLAMPED_STEP]
    refused = [r for r in states if int(r["guard_flags"]) & GUARD_REFUSED]
    resume = [r for r in guarded if t_res - 0.1 <= t_s(r) <= t_res + 1.0]
    print(f"arm states clamped by armd's step/speed limit: {len(resume)} in the second after the restart, "
          f"{len(guarded)} in the whole run; refused: {len(refused)}")
    if refused:
        no(f"armd refused {len(refused)} targets")

elif case == "kill_world":
    pos = [r for r in states if int(r["mode"]) == MODE_POSITION]
    if not pos:
        no("armd never reached POSITION")
        sys.exit(1)
    # A FAULT before the first POSITION is armd waiting for the world at start.
    faulted = [r for r in states if int(r["mode"]) == MODE_FAULT and t_s(r) > t_s(pos[0])]
    if not faulted:
        no("armd did not report FAULT after the world died")
        sys.exit(1)
    t_fault = t_s(faulted[0])
    t_alive = max(t_s(r) for r in pos if t_s(r) < t_fault)
    print(f"armd: last POSITION state, then FAULT {1e3 * (t_fault - t_alive):.1f} ms later")
    if any(int(r["mode"]) != MODE_FAULT for r in states if t_s(r) > t_fault):
        no("armd did not stay in FAULT with the world gone")
    text = faulted[0]["fault_text"]
    print(f"armd fault: {text!r}")
    if int(faulted[0]["fault_code"]) == 0 or not text:
        no("the FAULT state has no fault code or text")
    ah = [r for r in fhealth if r["node"] == "armd" and t_s(r) > t_fault + 1.1 and int(r["state"]) != HEALTH_STOPPING]
    if not ah or any(int(r["state"]) != HEALTH_FAULT for r in ah):
        no("armd's health is not FAULT after the world died")
    n, dev = held_after(cmds, t_fault + 0.05 + NODE_PERIOD_S, math.inf)
    print(f"follower commands after the fault: {n}, max deviation {dev:.2e}")
    if dev != 0.0:
        no(f"the follower's command moved with its arm faulted, by up to {dev:.3e}")
    ln = [r for r in lcmds if t_s(r) > t_fault + 1.0]
    print(f"leader commands after the fault: {len(ln)}")
    if len(ln) < 50:
        no("the leader side did not run on")
else:
    no(f"unknown case {case}")
sys.exit(1 if fails else 0)
