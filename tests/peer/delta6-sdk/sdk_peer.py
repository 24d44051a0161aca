#!/usr/bin/env python3
"""Peer check of build/bin/delta6-model against the public Delta6 Python SDK.

The SDK (WinGs-Robotics/delta6, delta6_python_SDK/delta6_kinematics/
delta6_analytics.py) is not part of this repository. It is read at test time:
from $D6_DELTA6_SDK (path to delta6_analytics.py), or from a bare mirror of
the repository ($D6_DELTA6_MIRROR, default /work/.mirror/WinGs-Robotics+delta6/repo)
into a temporary directory. Without it, or without numpy/scipy, the check is
skipped (exit 77).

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
import tempfile

SKIP = 77
TOL = 1e-9
LIMIT = 0.6  # D6_THETA_LIMIT_RAD
N_RANDOM = 3000


def load_sdk(tmp):
    path = os.environ.get("D6_DELTA6_SDK")
    if not path:
        mirror = os.environ.get("D6_DELTA6_MIRROR", "/work/.mirror/WinGs-Robotics+delta6/repo")
        if not os.path.isdir(mirror):
            return None, f"no SDK: set D6_DELTA6_SDK or D6_DELTA6_MIRROR (no {mirror})"
        try:
            src = subprocess.run(
                ["git", "-C", mirror, "show",
                 "HEAD:delta6_python_SDK/delta6_kinematics/delta6_analytics.py"],
                check=True, capture_output=True).stdout
        except (OSError, subprocess.CalledProcessError) as e:
            return None, f"cannot read the SDK from {mirror}: {e}"
        path = os.path.join(tmp, "delta6_analytics.py")
        with open(path, "wb") as f:
            f.write(src)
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
    with tempfile.TemporaryDirectory() as tmp:
        sdk, why = load_sdk(tmp)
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
