#!/usr/bin/env python3
"""Peer check of build/bin/delta6-model against the public Delta6 Python SDK.

The SDK (https://github.com/WinGs-Robotics/delta6, file
delta6_python_SDK/delta6_kinematics/delta6_analytics.py; checked at commit
0eec5e4b1a80e67e8fce0c86d8166f922bd51b96) is not part of this repository.
The test reads it from the path in $D6_DELTA6_SDK (the .py file, or the
folder that holds it); README.md says how to get it. Without it, or without
numpy/scipy, the check is skipped (exit 77) and says why.

Compares, for both spring variants, on seeded random joint angles in the joint
range plus the 3^6 grid {-L, 0, L}^6:
  fk      vs DeltaRobot.forward_kinematics
  wrench  vs DeltaRobot.update + get_end_force
  ik      vs DeltaRobot.inverse_kinematics (on the SDK's FK poses)
and requires max |difference| <= 1e-9.
"""
import os
import subprocess
import sys

SKIP = 77
TOL = 1e-9
LIMIT = 0.6  # D6_THETA_LIMIT_RAD
N_RANDOM = 3000


SDK_FILE = "delta6_analytics.py"


def load_sdk():
    """The SDK module from $D6_DELTA6_SDK, or (None, why not)."""
    path = os.environ.get("D6_DELTA6_SDK")
    if not path:
        return None, ("no SDK: set D6_DELTA6_SDK to delta6_analytics.py of "
                      "github.com/WinGs-Robotics/delta6 (tests/peer/delta6-sdk/README.md)")
    if os.path.isdir(path):
        path = os.path.join(path, SDK_FILE)
    if not os.path.isfile(path) or os.path.basename(path) != SDK_FILE:
        return None, f"D6_DELTA6_SDK={path}: not a {SDK_FILE}"
    sys.path.insert(0, os.path.dirname(os.path.abspath(path)))
    try:
        import delta6_analytics  # noqa: E402
    except ImportError as e:
        return None, f"cannot import the SDK ({e}); numpy and scipy are needed"
    return delta6_analytics, None


def run_cli(binary, mode, variant, rows):
    text = "".join(" ".join("%.17g" % v for v in r) + "\n" for r in rows)
    p = subprocess.run([binary, mode, "--variant", variant], input=text,
                       capture_output=True, text=True)
    out = []
    for line in p.stdout.splitlines():
        out.append(None if line.startswith("error") else [float(x) for x in line.split()])
    if len(out) != len(rows):
        raise SystemExit(f"FAIL {mode}: {len(out)} output lines for {len(rows)} inputs")
    return out


def main():
    if len(sys.argv) != 2:
        print("usage: sdk_peer.py path/to/delta6-model")
        return 2
    binary = sys.argv[1]
    try:
        import numpy as np
        import scipy  # noqa: F401
    except ImportError as e:
        print(f"skipped: numpy/scipy not available in {sys.executable} ({e})")
        return SKIP
    sdk, why = load_sdk()
    if sdk is None:
        print("skipped:", why)
        return SKIP
    rng = np.random.default_rng(20261213)
    grid = np.array([[((k // 3 ** i) % 3 - 1) * LIMIT for i in range(6)] for k in range(729)])
    failed = False
    for variant in ("original", "double-springs-roll-pitch"):
        robot = sdk.DeltaRobot(version=variant)
        th = np.vstack([rng.uniform(-LIMIT, LIMIT, (N_RANDOM, 6)), grid])
        fk = run_cli(binary, "fk", variant, th)
        wr = run_cli(binary, "wrench", variant, th)
        e_pose = e_wrench = e_ik = 0.0
        poses = []
        for t, p, w in zip(th, fk, wr):
            robot.update(*t)
            sp = robot.get_FK_result()
            sw = robot.get_end_force()
            if sp is None or p is None or w is None:
                print(f"FAIL {variant}: theta {list(t)}: sdk {sp}, ours {p} {w}")
                failed = True
                continue
            e_pose = max(e_pose, float(np.max(np.abs(np.array(sp) - p))))
            e_wrench = max(e_wrench, float(np.max(np.abs(np.array(sw) - w))))
            poses.append(sp)
        ik = run_cli(binary, "ik", variant, poses)
        for sp, q in zip(poses, ik):
            st = robot.inverse_kinematics(*sp)
            if st is None or q is None:
                print(f"FAIL {variant}: ik of {sp}: sdk {st}, ours {q}")
                failed = True
                continue
            e_ik = max(e_ik, float(np.max(np.abs(np.array(st) - q))))
        ok = max(e_pose, e_wrench, e_ik) <= TOL
        failed |= not ok
        print(f"{'ok  ' if ok else 'FAIL'} {variant}: {len(th)} samples, max |dpose| {e_pose:.3g}, "
              f"max |dwrench| {e_wrench:.3g}, max |dtheta ik| {e_ik:.3g} (tolerance {TOL:g})")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
