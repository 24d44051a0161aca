#!/usr/bin/env python3
"""The real nodes over DDS through d6-server, and a server restart mid-run.

Usage: nodes_restart.py BIN_DIR SOURCE_DIR WORKDIR DOMAIN [normal|sanitize]

Runs the processes of sim/launch/bilateral-dds.yaml (as `d6-launch --dry-run`
expands them, with this test's own LCM URL, CAN buses, UDP ports and DDS
domain; the pre: step makes the PKI) one by one, so that the server can be
killed by PID: worlds, virtual sensors, delta6d, armd --driver sim, d6-leader
and d6-follower with --teleop dds, d6-server, the recorder (d6-log record). Checks:
  - the session pairs and both nodes' teleop streams turn fresh (setpoints
    and feedback cross the secured server);
  - kill -9 of the server: within the watchdog timeout (plus a margin for a
    loaded machine) the follower holds its target and the leader zeroes its
    reference (their logs and HEALTH say so); the follower's commands stay
    within 5 mm while the server is gone (its compliance to the contact force);
  - a new server: the session pairs again and both streams turn fresh;
  - neither arm steps more than armd's limit (guard.max_step_m per armd
    cycle, from ARM_STATE) at any time, the outage and the resume included;
  - every process stops cleanly (exit 0 on SIGINT).
Every wait is bounded; what it started is stopped by PID.
"""
import csv
import datetime
import os
import shutil
import signal
import subprocess
import sys
import time

WATCHDOG_S = 0.25   # teleop.watchdog_timeout_s of the nodes (their default)
MARGIN_S = 0.5      # scheduling margin on a loaded machine
MAX_STEP_M = 0.002  # armd guard.max_step_m (its default)
HOLD_SPAN_M = 0.005  # the held follower's commands: only its compliance to the contact force moves them


class Fail(Exception):
    pass


def check(cond, what):
    if not cond:
        raise Fail(what)
    print(f"ok: {what}")


def log_events(path, needle):
    """Wall times (s) of the log lines containing needle (spdlog's local time stamp)."""
    out = []
    try:
        with open(path, errors="replace") as f:
            for line in f:
                if needle in line:
                    try:
                        t = datetime.datetime.strptime(line[:23], "%Y-%m-%dT%H:%M:%S.%f").timestamp()
                    except ValueError:
                        continue
                    out.append(t)
    except FileNotFoundError:
        pass
    return out


def first_after(ts, t0):
    later = [t for t in ts if t > t0]
    return later[0] if later else None


class Run:
    def __init__(self, work):
        self.work = work
        self.procs = {}
        os.makedirs(os.path.join(work, "logs"), exist_ok=True)

    def start(self, name, argv):
        log = open(os.path.join(self.work, "logs", name + ".log"), "w")
        p = subprocess.Popen(argv, stdout=log, stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL)
        self.procs[name] = p
        return p

    def log(self, name):
        return os.path.join(self.work, "logs", name + ".log")

    def text(self, name):
        with open(self.log(name), errors="replace") as f:
            return f.read()

    def wait_for(self, name, needle, timeout, after=0.0):
        end = time.time() + timeout
        while time.time() < end:
            t = first_after(log_events(self.log(name), needle), after)
            if t is not None:
                return t
            for n, p in self.procs.items():
                if p.poll() is not None and n != "server":
                    raise Fail(f"{n} exited ({p.returncode}) while waiting for '{needle}' in {name}")
            time.sleep(0.05)
        raise Fail(f"no '{needle}' in {name}'s log within {timeout} s")

    def stop(self, name, timeout=8.0):
        p = self.procs[name]
        if p.poll() is None:
            p.send_signal(signal.SIGINT)
            try:
                p.wait(timeout=timeout)
            except subprocess.TimeoutExpired:
                p.kill()
                p.wait(timeout=5)
                return -9
        return p.returncode

    def cleanup(self):
        for p in self.procs.values():
            if p.poll() is None:
                p.kill()
                p.wait(timeout=5)


def csv_rows(bin_dir, log, channel, out):
    subprocess.run([f"{bin_dir}/d6-log", "csv", log, channel, "--out", out], check=True, timeout=120,
                   stdout=subprocess.DEVNULL)
    with open(out) as f:
        return list(csv.DictReader(f))


def main():
    if len(sys.argv) == 6 and sys.argv[5] == "sanitize":
        print("SKIP: timing-bound (the watchdog within 0.25 s + 0.5 s): in the sanitizer build the 1 kHz sensor "
              "path runs at 69-84 Hz on this 2-core machine and the nodes hold on stale inputs; the normal build "
              "runs it, dds_bilateral_launch runs every process under the sanitizers")
        return 77
    if len(sys.argv) not in (5, 6):
        print(__doc__.split("\n\n")[1], file=sys.stderr)
        return 2
    bin_dir, src, work, domain = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2]), sys.argv[3], int(sys.argv[4])
    for tool in ("openssl",):
        if shutil.which(tool) is None:
            print(f"SKIP: needs {tool}")
            return 77
    for b in ("d6sim", "delta6-virtual", "delta6d", "armd", "d6-leader", "d6-follower", "d6-server", "d6-log", "d6-launch"):
        if not os.access(f"{bin_dir}/{b}", os.X_OK):
            print(f"SKIP: {bin_dir}/{b} is not built")
            return 77
    route = subprocess.run(["ip", "route", "get", "239.255.76.67"], capture_output=True, text=True)
    if "dev lo" not in route.stdout:
        print("SKIP: no multicast route on lo (scripts/setup adds it)")
        return 77
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    out = os.path.join(work, "run")
    p = 30000 + (os.getpid() % 1500) * 20
    dry = subprocess.run(
        [f"{bin_dir}/d6-launch", f"{src}/sim/launch/bilateral-dds.yaml", "--dry-run", "--out", out, "--net", "local",
         "--lcm-url", f"udpm://239.255.76.67:{p}?ttl=0", "--var", f"domain={domain}",
         "--var", f"can_l=udp:239.255.6.7:{p + 11}", "--var", f"can_f=udp:239.255.6.8:{p + 12}",
         "--var", f"counts_l={p + 13}", "--var", f"counts_f={p + 14}", "--var", f"arm_l={p + 15}",
         "--var", f"arm_f={p + 16}"], capture_output=True, text=True, timeout=30, check=True).stdout
    pre, procs = [], []
    for line in dry.splitlines():
        head, _, rest = line.partition(": ")
        if head.startswith("post "):
            continue
        (pre if head.startswith("pre ") else procs).append((head.split()[-1], rest.split()))
    run = Run(out)
    try:
        for name, argv in pre:
            subprocess.run(argv, check=True, timeout=120, stdout=subprocess.DEVNULL)
        for name, argv in procs:
            run.start(name, argv)
            time.sleep(0.3)
        server_argv = dict(procs)["server"]
        # 1. Paired: both streams fresh through the server.
        run.wait_for("d6-follower", "paired=true", 40)
        run.wait_for("d6-follower", "event=teleop state=fresh", 30)
        run.wait_for("d6-leader", "event=teleop state=fresh", 30)
        check(True, "the session pairs and both nodes' teleop streams are fresh through the secured server")
        time.sleep(4.0)
        # 2. kill -9 of the server.
        t_kill = time.time()
        run.procs["server"].kill()
        run.procs["server"].wait(timeout=5)
        t_f = run.wait_for("d6-follower", "event=teleop state=stale (target held)", 10, t_kill)
        t_l = run.wait_for("d6-leader", "event=teleop state=stale (reference zeroed)", 10, t_kill)
        print(f"  stale after the kill: follower {1e3 * (t_f - t_kill):.0f} ms, leader {1e3 * (t_l - t_kill):.0f} ms")
        check(t_f - t_kill <= WATCHDOG_S + MARGIN_S and t_l - t_kill <= WATCHDOG_S + MARGIN_S,
              f"both sides fall back within the watchdog ({WATCHDOG_S} s, + {MARGIN_S} s margin)")
        time.sleep(2.0)
        t_restart = time.time()
        run.start("server2", server_argv)
        t_rf = run.wait_for("d6-follower", "event=teleop state=fresh", 30, t_restart)
        t_rl = run.wait_for("d6-leader", "event=teleop state=fresh", 30, t_restart)
        print(f"  fresh again after the restart: follower {t_rf - t_restart:.2f} s, leader {t_rl - t_restart:.2f} s")
        check("session=s1 state=active" in run.text("server2"), "the restarted server pairs the session again")
        time.sleep(3.0)
        # 3. Stop: every process but the logger, then the logger.
        for name in [n for n in run.procs if n not in ("logger", "server")] + ["logger"]:
            rc = run.stop(name)
            check(rc == 0, f"{name} stops cleanly (exit {rc})")
        # 4. The commands.
        log = os.path.join(out, "run.lcmlog")
        for side in ("L", "F"):
            # What the arm did: armd's ARM_STATE, one per armd cycle (a seq gap: that many cycles).
            st = csv_rows(bin_dir, log, f"{side}.ARM_STATE", os.path.join(work, f"state-{side}.csv"))
            ps = [(int(r["seq"]), [float(r[f"flange_pose_m_rad[{i}]"]) for i in range(3)]) for r in st]
            worst = 0.0
            for (q0, x0), (q1, x1) in zip(ps, ps[1:]):
                d = sum((a - b) ** 2 for a, b in zip(x1, x0)) ** 0.5
                worst = max(worst, d / max(1, q1 - q0))
            # What the node asked for (armd interpolates it at its own rate, within its limit).
            rows = csv_rows(bin_dir, log, f"{side}.ARM_COMMAND", os.path.join(work, f"cmd-{side}.csv"))
            xyz = [(float(r["log_time_us"]) * 1e-6, [float(r[f"flange_pose_target_m_rad[{i}]"]) for i in range(3)])
                   for r in rows]
            steps = [sum((a - b) ** 2 for a, b in zip(x1, x0)) ** 0.5 for (_, x0), (_, x1) in zip(xyz, xyz[1:])]
            print(f"  {side}: {len(ps)} arm states, largest arm step {1e3 * worst:.3f} mm per armd cycle; "
                  f"{len(xyz)} node commands, largest command step {1e3 * max(steps or [0]):.3f} mm")
            check(len(ps) > 100 and len(xyz) > 100 and worst <= MAX_STEP_M + 1e-9,
                  f"{side}: the arm never steps more than armd's limit ({1e3 * MAX_STEP_M} mm per cycle)")
            if side == "F":
                held = [x for t, x in xyz if t_f + 0.05 < t < t_restart]
                span = max(max(c) - min(c) for c in zip(*held)) if held else 0.0
                print(f"  F: {len(held)} commands while the server was gone, span {1e3 * span:.3f} mm")
                # Its target is held; what moves is the impedance's compliance to the contact force
                # (|dW| / K: 1.5 mm for 0.5 N at K_x = 300 N/m), never the teleop reference.
                check(len(held) > 50 and span < HOLD_SPAN_M,
                      f"the follower holds while the server is gone (span < {1e3 * HOLD_SPAN_M:.0f} mm)")
        health = csv_rows(bin_dir, log, "F.HEALTH", os.path.join(work, "health-F.csv"))
        # F.HEALTH carries every follower-side process's health: the node's has hold=... teleop=...
        during = [r for r in health
                  if "hold=" in r["detail"] and t_f + 0.1 < float(r["log_time_us"]) * 1e-6 < t_restart]
        # HEALTH is 1 Hz, and a loaded machine may skip one: none may say fresh in the outage.
        print(f"  F: {len(during)} node HEALTH messages while the server was gone")
        check(all("teleop=stale" in r["detail"] for r in during),
              "the follower's HEALTH never says teleop=fresh while the server is gone")
    except (Fail, subprocess.SubprocessError) as e:
        print(f"FAIL: {e}")
        for n in run.procs:
            print(f"--- {n}.log (tail)")
            print("\n".join(run.text(n).splitlines()[-8:]))
        return 1
    finally:
        run.cleanup()
    print("PASS")
    return 0


if __name__ == "__main__":
    sys.exit(main())
