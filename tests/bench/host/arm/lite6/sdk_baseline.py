#!/usr/bin/env python3
"""Baseline of the Lite6 command round trip: the official xarm-python-sdk's
get_state() against the same emulator (fixed ports: 502 needs root)."""
import os
import signal
import subprocess
import sys
import tempfile
import time

RUNS, N = 5, 2000


def main():
    emu_path = sys.argv[1]
    if os.geteuid() != 0:
        print("lite6_sdk_cmd_round_trip: skipped (the SDK's port 502 is privileged: run as root)")
        return
    import contextlib
    import io
    with contextlib.redirect_stdout(io.StringIO()):  # the SDK prints its banner on import
        from xarm.wrapper import XArmAPI
    with tempfile.TemporaryDirectory(prefix="lite6-bench-") as d:
        ports = os.path.join(d, "ports")
        emu = subprocess.Popen([emu_path, "--bind", "127.0.0.1", "--ports-file", ports],
                               stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        try:
            deadline = time.monotonic() + 10
            while not os.path.exists(ports):
                if emu.poll() is not None or time.monotonic() > deadline:
                    sys.exit("lite6-emu did not serve on the fixed ports")
                time.sleep(0.02)
            with contextlib.redirect_stdout(io.StringIO()):
                a = XArmAPI("127.0.0.1")
            p50, p99 = [], []
            for _ in range(RUNS):
                us = []
                for _ in range(N):
                    t0 = time.perf_counter()
                    code, _ = a.get_state()
                    us.append((time.perf_counter() - t0) * 1e6)
                    if code != 0:
                        sys.exit("get_state returned %d" % code)
                us.sort()
                p50.append(us[int(0.50 * (N - 1) + 0.5)])
                p99.append(us[int(0.99 * (N - 1) + 0.5)])
            a.disconnect()
        finally:
            emu.send_signal(signal.SIGTERM)
            try:
                emu.wait(timeout=5)
            except subprocess.TimeoutExpired:
                emu.kill()
                emu.wait()
    p50.sort()
    p99.sort()
    print("lite6_sdk_cmd_round_trip_p50_us: %.1f us (baseline: xarm-python-sdk 1.18.4 get_state, median of %d runs of %d)"
          % (p50[RUNS // 2], RUNS, N))
    print("lite6_sdk_cmd_round_trip_p99_us: %.1f us (baseline, same runs)" % p99[RUNS // 2])


if __name__ == "__main__":
    main()
