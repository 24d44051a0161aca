#!/usr/bin/env python3
"""Peer test of the Lite6 emulator and the native client against the official
xarm-python-sdk (pinned in scripts/requirements-test.txt).

1. The SDK connects to build/bin/lite6-emu on the controller's fixed ports
   (502, 30001-30003), reads the version, enables, sets servo mode, streams
   servo-Cartesian targets, and the emulated arm follows (its reported pose).
2. The native client (lite6_native_seq) runs the same calls against a fresh
   emulator; the request frames both sent (captured by the emulator) are
   compared byte for byte except the transaction id, for the registers of the
   calls (the SDK's own background get_state requests, register 13, are not
   calls of the sequence and are left out).

Port 502 is privileged and the SDK's ports are fixed: the test runs as root
and is skipped otherwise; CTest runs it under a RESOURCE_LOCK.
"""
import argparse
import math
import os
import signal
import subprocess
import sys
import tempfile
import time

# 25 mm/s: the servo's lag (~4 mm) stays well inside the native client's 8 mm
# step limit even on a loaded machine, so no limit acts and the calls are the same.
STEPS, STEP_MM, RATE_HZ = 100, 0.25, 100.0
# The targets: this start pose (the emulator's, mm and rad) plus STEP_MM * k in x,
# the same numbers in both runs (get_position's values are rounded by the SDK).
START = [250.0, 0.0, 200.0, math.pi, 0.0, 0.0]
CALL_REGS = {1, 11, 12, 16, 17, 19, 30, 41}


def skip(why):
    print("SKIPPED:", why)
    sys.exit(77)


def start_emu(emu, d, tag):
    ports = os.path.join(d, tag + ".ports")
    cmd = [emu, "--bind", "127.0.0.1", "--ports-file", ports, "--capture", os.path.join(d, tag + ".cap"),
           "--summary", os.path.join(d, tag + ".sum")]
    p = subprocess.Popen(cmd)
    deadline = time.monotonic() + 10
    while not os.path.exists(ports):
        if p.poll() is not None:
            sys.exit("lite6-emu exited with %d before serving (ports in use?)" % p.returncode)
        if time.monotonic() > deadline:
            stop_emu(p)
            sys.exit("lite6-emu did not start within 10 s")
        time.sleep(0.02)
    return p


def stop_emu(p):
    p.send_signal(signal.SIGTERM)
    try:
        p.wait(timeout=5)
    except subprocess.TimeoutExpired:
        p.kill()
        p.wait(timeout=5)
    if p.returncode != 0:
        sys.exit("lite6-emu exited with %d" % p.returncode)


def summary(path):
    out = {}
    for line in open(path):
        k, *v = line.split()
        out[k] = v
    return out


def frames(path):
    """(register, frame without the tid) for the sequence's calls."""
    out = []
    for line in open(path):
        b = bytes.fromhex(line.strip())
        if b[6] in CALL_REGS:
            out.append((b[6], b[2:]))
    return out


def run_sdk():
    from xarm.wrapper import XArmAPI
    a = XArmAPI("127.0.0.1", is_radian=True)
    try:
        print("SDK: version", a.version)
        assert a.version.startswith("6,9,"), a.version
        assert a.clean_error() == 0 and a.clean_warn() == 0
        assert a.motion_enable(True) == 0
        assert a.set_mode(1) == 0
        assert a.set_state(0) == 0
        time.sleep(0.5)  # the rich report (5 Hz) brings the ready state
        code, p0 = a.get_position(is_radian=True)
        assert code == 0, code
        assert all(abs(math.remainder(a - b, 2 * math.pi) if i >= 3 else a - b) < 1e-3
                   for i, (a, b) in enumerate(zip(p0, START))), p0
        t = time.monotonic()
        for i in range(STEPS):
            p = list(START)
            p[0] += STEP_MM * (i + 1)
            c = a.set_servo_cartesian(p, is_radian=True)
            assert c == 0, "set_servo_cartesian returned %d at step %d" % (c, i)
            t += 1.0 / RATE_HZ
            time.sleep(max(0.0, t - time.monotonic()))
        time.sleep(1.0)
        code, p1 = a.get_position(is_radian=True)
        assert code == 0, code
        return p0, p1
    finally:
        a.disconnect()


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--emu", required=True)
    ap.add_argument("--native", required=True)
    args = ap.parse_args()
    if os.geteuid() != 0:
        skip("the SDK's command port 502 is privileged (run as root, as CI does)")
    try:
        import xarm  # noqa: F401
    except ImportError:
        skip("xarm-python-sdk is not installed in this Python (bash scripts/setup installs it)")
    with tempfile.TemporaryDirectory(prefix="lite6-peer-") as d:
        emu = start_emu(args.emu, d, "sdk")
        try:
            p0, p1 = run_sdk()
        finally:
            stop_emu(emu)
        print("SDK: start", p0, "end", p1)
        want = START[0] + STEPS * STEP_MM
        assert abs(p1[0] - want) < 0.5, "the arm did not follow: x %.3f, want %.3f" % (p1[0], want)
        assert abs(p1[1] - p0[1]) < 0.01 and abs(p1[2] - p0[2]) < 0.01, (p0, p1)
        s = summary(os.path.join(d, "sdk.sum"))
        assert int(s["servo_accepted"][0]) == STEPS, s
        assert int(s["error"][0]) == 0, s

        emu = start_emu(args.emu, d, "native")
        try:
            r = subprocess.run([args.native, "--steps", str(STEPS), "--step-mm", str(STEP_MM),
                                "--rate-hz", str(RATE_HZ)], capture_output=True, text=True, timeout=60)
        finally:
            stop_emu(emu)
        print(r.stdout, end="")
        if r.returncode != 0:
            sys.exit("native sequence failed (%d): %s" % (r.returncode, r.stderr))
        final = [float(v) for v in r.stdout.split("final", 1)[1].split()]
        clamped = int(r.stdout.split("clamped", 1)[1].split()[0])
        if clamped:
            sys.exit("the native client's limits acted on %d targets (machine too loaded to compare)" % clamped)
        assert abs(final[0] - want) < 0.5, "native: the arm did not follow: x %.3f" % final[0]

        fs, fn = frames(os.path.join(d, "sdk.cap")), frames(os.path.join(d, "native.cap"))
        print("frames compared: SDK %d, native %d" % (len(fs), len(fn)))
        for i, (a, b) in enumerate(zip(fs, fn)):
            if a != b:
                sys.exit("frame %d differs:\n  SDK    reg %d %s\n  native reg %d %s" % (i, a[0], a[1].hex(), b[0], b[1].hex()))
        if len(fs) != len(fn):
            sys.exit("frame counts differ: SDK %d, native %d" % (len(fs), len(fn)))
        regs = sorted({r for r, _ in fs})
        print("OK: %d request frames equal (protocol id, length, register, parameters) for registers %s"
              % (len(fs), regs))


if __name__ == "__main__":
    main()
