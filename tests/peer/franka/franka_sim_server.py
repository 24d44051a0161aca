"""franka-sim (pinned in scripts/requirements-franka.txt) on one loopback address.

Run with the franka venv's Python (.venv-franka, made by scripts/setup):
  python franka_sim_server.py --host 127.X.Y.Z [--object-width W]
It serves FCI v10 on HOST:1337 and the Franka Hand on HOST:1338 with the real
robot's motion-limit and communication-constraint checks enforced, until
SIGINT/SIGTERM. $FR3_MJCF must name an arm-only FR3 MJCF (setup writes one).
"""
import argparse
import ipaddress
import os
import signal
import sys


def main() -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("--host", required=True, help="a 127.0.0.0/8 address to bind")
    ap.add_argument("--object-width", type=float, default=None,
                    help="an object of this width (m) between the fingers")
    a = ap.parse_args()
    if not ipaddress.ip_address(a.host) in ipaddress.ip_network("127.0.0.0/8"):
        print(f"franka_sim_server: {a.host} is not a loopback address", file=sys.stderr)
        return 2
    if not os.path.isfile(os.environ.get("FR3_MJCF", "")):
        print("franka_sim_server: $FR3_MJCF does not name a file", file=sys.stderr)
        return 2
    from franka_sim import FrankaSimServer

    def stop(signum, frame):
        raise KeyboardInterrupt

    signal.signal(signal.SIGTERM, stop)
    server = FrankaSimServer(host=a.host, enforce_comm_constraints=True, enforce_motion_limits=True,
                             gripper_object_width=a.object_width)
    try:
        server.start()
    except KeyboardInterrupt:
        pass
    finally:
        server.stop()
    return 0


if __name__ == "__main__":
    sys.exit(main())
