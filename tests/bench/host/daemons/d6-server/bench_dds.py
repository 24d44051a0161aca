#!/usr/bin/env python3
"""DDS teleop figures for `make bench`, one `dds_<name>: value unit` per line.

Usage: bench_dds.py BIN_DIR WORK_DIR [--quick]
Runs d6-server and pairs of d6-teleop-peer on loopback (DDS domains 200-209,
never used by tests), with a PKI made by scripts/pki in WORK_DIR:
  - added latency leader -> server -> follower (--net local), security on and
    off: p50/p99 of the one-way delay over the run (both sides share
    CLOCK_MONOTONIC), 200 Hz for 10 s, first second ignored;
  - per direction under good/fair/poor: the delay mean, std and loss measured at
    the receiver against Table I (5000 samples per direction at 500 Hz; the
    receivers keep the last 16 samples so the figure is the network path's,
    not keep-last-1's overwrites);
  - server CPU per session at 50 Hz (1 session, and 8 sessions / 8), from
    /proc/PID/stat over the streaming window;
  - 8 concurrent sessions at 50 Hz: each session's p99 (both directions).
Every process asks for SCHED_FIFO + mlockall, as the runtime processes do
(apply_realtime; a warning and normal scheduling where not permitted).
"""
import json
import os
import signal
import subprocess
import sys
import time

# tests/bench/host/daemons/d6-server -> the source tree
SRC = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..", "..", "..", ".."))
TABLE1 = {"good": (40.0, 10.0, 0.0), "fair": (80.0, 20.0, 0.5), "poor": (120.0, 40.0, 1.0)}
CLK_TCK = os.sysconf("SC_CLK_TCK")


def cpu_s(pid):
    with open(f"/proc/{pid}/stat") as f:
        fields = f.read().rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / CLK_TCK


class Run:
    def __init__(self, bin_dir, work, pki, domain):
        self.bin, self.work, self.pki, self.domain = bin_dir, work, pki, domain
        self.procs = []

    def start(self, name, argv):
        log = open(os.path.join(self.work, f"{name}.log"), "w")
        p = subprocess.Popen(argv, stdout=log, stderr=subprocess.STDOUT)
        self.procs.append(p)
        return p

    def server(self, secure=True, net="local"):
        argv = [f"{self.bin}/d6-server", "--domain", str(self.domain), "--storage",
                os.path.join(self.work, f"sessions-{self.domain}"), "--net", net, "--log-level", "warn"]
        argv += ["--xml", f"{self.pki}/server/cyclone.xml"] if secure else ["--insecure"]
        return self.start(f"server-{self.domain}", argv)

    def peer(self, role, session, secure, extra):
        name = f"{role}-{session}-{self.domain}"
        argv = [f"{self.bin}/d6-teleop-peer", "--role", role, "--session", session, "--domain", str(self.domain),
                "--json", os.path.join(self.work, name + ".json"), "--log-level", "warn", "--wait-paired", "60",
                "--realtime"]
        argv += ["--xml", f"{self.pki}/{role}.{session}/cyclone.xml"] if secure else ["--insecure"]
        return name, self.start(name, argv + extra)

    def finish(self, peers, timeout=120):
        out = {}
        for name, p in peers:
            p.wait(timeout=timeout)
            with open(os.path.join(self.work, name + ".json")) as f:
                out[name] = json.load(f)
        return out

    def stop(self):
        for p in self.procs:
            if p.poll() is None:
                p.send_signal(signal.SIGTERM)
                try:
                    p.wait(timeout=10)
                except subprocess.TimeoutExpired:
                    p.kill()
                    p.wait(timeout=5)


def pair(run, session, secure, extra):
    return [run.peer("leader", session, secure, extra), run.peer("follower", session, secure, extra)]


def latency(bin_dir, work, pki, domain, secure, rate, duration):
    run = Run(bin_dir, work, pki, domain)
    try:
        run.server(secure)
        time.sleep(0.3)
        res = run.finish(pair(run, "s1", secure, ["--rate", str(rate), "--duration", str(duration), "--warmup", "1"]))
    finally:
        run.stop()
    return res[f"follower-s1-{domain}"]["raw"], res[f"leader-s1-{domain}"]["raw"]


def main():
    bin_dir, work = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
    quick = "--quick" in sys.argv
    os.makedirs(work, exist_ok=True)
    pki = os.path.join(work, "pki")
    subprocess.run([os.path.join(SRC, "scripts/pki"), "--out", pki, "--sessions", ",".join(f"s{i}" for i in range(1, 9))],
                   check=True, stdout=subprocess.DEVNULL, timeout=120)
    dur = 3 if quick else 10

    for secure, tag, dom in ((True, "secure", 200), (False, "insecure", 201)):
        sp, fb = latency(bin_dir, work, pki, dom, secure, 200, dur)
        n = sp["unique"]
        print(f"dds_latency_{tag}_p50_us: {sp['delay_p50_us']:.0f} us (leader -> server -> follower, --net local, "
              f"one-way, {n} setpoints at 200 Hz)")
        print(f"dds_latency_{tag}_p99_us: {sp['delay_p99_us']:.0f} us (goal <= 1000 us{' with security' if secure else ''}; "
              f"feedback direction p50/p99 {fb['delay_p50_us']:.0f}/{fb['delay_p99_us']:.0f} us)")

    n_samples = 1000 if quick else 5000
    rate = 500
    for k, (net, (mean_t, std_t, loss_t)) in enumerate(TABLE1.items()):
        dom = 202 + k
        run = Run(bin_dir, work, pki, dom)
        try:
            run.server(True, net)
            time.sleep(0.3)
            res = run.finish(pair(run, "s1", True, ["--rate", str(rate), "--duration", str(n_samples / rate),
                                                    "--linger", "1.0", "--depth", "16", "--timeout", "1.0"]))
        finally:
            run.stop()
        for direction, name in (("setpoint", f"follower-s1-{dom}"), ("feedback", f"leader-s1-{dom}")):
            r = res[name]["raw"]
            mean, std, loss = r["delay_mean_ms"], r["delay_std_ms"], 100.0 * r["loss"]
            ok_m = abs(mean - mean_t) <= 0.05 * mean_t
            ok_s = abs(std - std_t) <= 0.10 * std_t
            ok_l = abs(loss - loss_t) <= 0.3
            span = r["max_seq"] - r["min_seq"] + 1
            print(f"dds_{direction}_{net}_delay_mean_ms: {mean:.2f} ms (Table I {mean_t:.0f} ms, within 5 %: "
                  f"{'yes' if ok_m else 'NO'}; {r['unique']} of {span} samples)")
            print(f"dds_{direction}_{net}_delay_std_ms: {std:.2f} ms (Table I {std_t:.0f} ms, within 10 %: "
                  f"{'yes' if ok_s else 'NO'})")
            print(f"dds_{direction}_{net}_loss_pct: {loss:.2f} % (Table I {loss_t:.1f} %, within 0.3 pp: "
                  f"{'yes' if ok_l else 'NO'})")

    # Server CPU per session at 50 Hz, and 8 concurrent sessions.
    for n_sessions, dom in ((1, 206), (8, 207)):
        run = Run(bin_dir, work, pki, dom)
        try:
            srv = run.server(True)
            time.sleep(0.3)
            peers = []
            window = 4 if quick else 10
            for i in range(1, n_sessions + 1):
                peers += pair(run, f"s{i}", True, ["--rate", "50", "--duration", str(window + 4), "--warmup", "2"])
            # Wait for all to pair (their logs are quiet at warn; pairing shows in the server's counters).
            time.sleep(4.0 if n_sessions == 8 else 3.0)
            c0, t0 = cpu_s(srv.pid), time.monotonic()
            time.sleep(window)
            c1, t1 = cpu_s(srv.pid), time.monotonic()
            res = run.finish(peers)
        finally:
            run.stop()
        cpu_pct = 100.0 * (c1 - c0) / (t1 - t0)
        print(f"dds_server_cpu_{n_sessions}_session{'s' if n_sessions > 1 else ''}_pct: {cpu_pct:.2f} % of one core "
              f"({cpu_pct / n_sessions:.2f} % per session, 50 Hz both directions, security on, {t1 - t0:.0f} s)")
        if n_sessions == 8:
            p99s = [(name, r["raw"].get("delay_p99_us", float("inf")), r["raw"]["unique"]) for name, r in res.items()]
            worst = max(p99s, key=lambda x: x[1])
            within = sum(1 for _, p, _ in p99s if p <= 2000)
            paired = sum(1 for r in res.values() if r["paired_after_s"] >= 0)
            print(f"dds_8sessions_worst_p99_us: {worst[1]:.0f} us (goal <= 2000 us per session; {within} of "
                  f"{len(p99s)} streams within; {paired} of 16 sides paired; worst {worst[0]})")
            med = sorted(p for _, p, _ in p99s)[len(p99s) // 2]
            print(f"dds_8sessions_median_p99_us: {med:.0f} us (median over the 16 streams of each stream's p99)")


if __name__ == "__main__":
    main()
