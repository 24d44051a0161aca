#!/usr/bin/env python3
"""Baseline for `make bench`: the public Delta6 Python SDK's forward wrench
and inverse wrench map, timed in the same command as our C model, with the
ratio. The SDK is read at run time exactly as the peer check does
(tests/peer/delta6-sdk/sdk_peer.py: from $D6_DELTA6_SDK); when
it is absent the baseline lines say so and nothing else is printed.

usage: sdk_baseline.py BENCH_DELTA6_EXE
"""
import os
import random
import statistics
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
TESTS = os.path.abspath(os.path.join(HERE, "..", "..", ".."))  # tests/bench/common/delta6 -> tests
sys.path.insert(0, os.path.join(TESTS, "peer", "delta6-sdk"))
from sdk_peer import load_sdk  # noqa: E402

REPEATS = 21


def median_us(fn, args_list):
    times = []
    for _ in range(REPEATS):
        t0 = time.perf_counter()
        for a in args_list:
            fn(*a)
        times.append((time.perf_counter() - t0) / len(args_list) * 1e6)
    return statistics.median(times)


def ours(exe):
    out = subprocess.run([exe], check=True, capture_output=True, text=True).stdout
    vals = {}
    for line in out.splitlines():
        name, _, rest = line.partition(":")
        try:
            vals[name.strip()] = float(rest.split()[0])
        except (IndexError, ValueError):
            pass
    return vals


def main():
    exe = sys.argv[1]
    sdk, why = load_sdk()
    if sdk is None:
        print(f"sdk_baseline: skipped ({why})")
        return 0
    rng = random.Random(7)
    robot = sdk.DeltaRobot()
    thetas = [[rng.uniform(-0.3, 0.3) for _ in range(6)] for _ in range(20)]

    def fwd(*th):
        robot.update(*th)
        return robot.get_end_force()

    wrenches = [fwd(*th) for th in thetas[:5]]
    fwd_us = median_us(fwd, thetas)
    inv_us = median_us(robot.calculate_euler_pose, wrenches)
    c = ours(exe)
    print(f"sdk_forward_wrench_us: {fwd_us:.1f} us (public Python SDK, median of {REPEATS} batches of {len(thetas)})")
    print(f"sdk_inverse_wrench_us: {inv_us:.1f} us (public Python SDK calculate_euler_pose, fsolve from 0, median of {REPEATS} batches of {len(wrenches)})")
    if "d6_forward_wrench" in c:
        print(f"d6_forward_wrench_speedup_vs_sdk: {fwd_us * 1e3 / c['d6_forward_wrench']:.0f} x (same command)")
    if "d6_inverse_wrench_cold" in c:
        print(f"d6_inverse_wrench_cold_speedup_vs_sdk: {inv_us * 1e3 / c['d6_inverse_wrench_cold']:.0f} x (same command)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
