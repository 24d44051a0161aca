"""The FR3 driver against franka-sim: starts franka-sim on a loopback address
of its own (127.77.X.Y, so parallel runs never meet: the hand's port 1338 is
fixed), waits (bounded) until it serves, runs fr3_sim_check's checks one after
the other, stops the server by its PID. Exit 0: all passed; 1: a check failed;
77: franka-sim is not available here (the reason is printed).

  check_franka_sim.py --check BIN [--checks state,move,stall,session,hand] [--session-seconds S]
"""
import argparse
import os
import signal
import socket
import subprocess
import sys
import tempfile
import time

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..", ".."))
HERE = os.path.dirname(os.path.abspath(__file__))
OBJECT_WIDTH = "0.02"


def skip(why: str) -> int:
    print(f"SKIPPED: {why}")
    return 77


def serving(host: str, port: int) -> bool:
    try:
        with socket.create_connection((host, port), timeout=0.2):
            return True
    except OSError:
        return False


def stop(proc: subprocess.Popen) -> None:
    if proc.poll() is not None:
        return
    for sig, wait in ((signal.SIGINT, 10), (signal.SIGTERM, 5), (signal.SIGKILL, 5)):
        try:
            os.kill(proc.pid, sig)
        except ProcessLookupError:
            return
        try:
            proc.wait(timeout=wait)
            return
        except subprocess.TimeoutExpired:
            continue


def main() -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("--check", required=True, help="the fr3_sim_check executable")
    ap.add_argument("--checks", default="state,move,stall,session,hand")
    ap.add_argument("--session-seconds", default="30")
    ap.add_argument("--log", default=None, help="keep franka-sim's output here")
    a = ap.parse_args()
    venv = os.environ.get("D6_FRANKA_VENV", os.path.join(ROOT, ".venv-franka"))
    py = os.path.join(venv, "bin", "python")
    mjcf = os.path.join(venv, "fr3-arm.xml")
    if not os.access(py, os.X_OK):
        return skip(f"no franka-sim venv at {venv} (scripts/setup makes it; it needs PyPI)")
    if not os.path.isfile(mjcf):
        return skip(f"no arm-only FR3 MJCF at {mjcf} (scripts/setup writes it from franky-sim's assets)")
    if subprocess.run([py, "-c", "import franka_sim, mujoco"], capture_output=True).returncode != 0:
        return skip(f"{py} cannot import franka_sim and mujoco")
    pid = os.getpid()
    host = f"127.77.{(pid >> 8) & 255}.{(pid & 255) % 254 + 1}"
    if serving(host, 1337) or serving(host, 1338):
        print(f"FAIL: {host} is already served")
        return 1
    env = dict(os.environ, FR3_MJCF=mjcf, FR3_SIM_OBJECT_WIDTH=OBJECT_WIDTH)
    log = open(a.log, "w") if a.log else tempfile.TemporaryFile(mode="w+")
    proc = subprocess.Popen([py, os.path.join(HERE, "franka_sim_server.py"), "--host", host,
                             "--object-width", OBJECT_WIDTH], stdout=log, stderr=subprocess.STDOUT, env=env)
    failed = []
    try:
        deadline = time.monotonic() + 90
        while not (serving(host, 1337) and serving(host, 1338)):
            if proc.poll() is not None or time.monotonic() > deadline:
                log.seek(0) if not a.log else None
                tail = "" if a.log else log.read()[-2000:]
                print(f"FAIL: franka-sim did not serve {host}:1337/1338 (exit {proc.poll()})\n{tail}")
                return 1
            time.sleep(0.2)
        # The probes above were connections: give the sim a moment to see them closed.
        time.sleep(0.5)
        for c in a.checks.split(","):
            argv = [a.check, c, host] + ([a.session_seconds] if c == "session" else [])
            t0 = time.monotonic()
            limit = 60 + (float(a.session_seconds) * 2 if c == "session" else 0)
            try:
                r = subprocess.run(argv, env=env, timeout=limit)
                rc = r.returncode
            except subprocess.TimeoutExpired:
                rc = "timeout"
            print(f"check {c}: {'ok' if rc == 0 else 'FAILED (' + str(rc) + ')'} in {time.monotonic() - t0:.1f} s",
                  flush=True)
            if rc != 0:
                failed.append(c)
            if proc.poll() is not None:
                print(f"FAIL: franka-sim exited ({proc.returncode}) during {c}")
                failed.append("server")
                break
            time.sleep(0.5)
    finally:
        stop(proc)
        if failed and not a.log:
            log.seek(0)
            print("franka-sim output (tail):\n" + log.read()[-3000:])
        log.close()
    print(f"{len(a.checks.split(',')) - len(failed)} passed, {len(failed)} failed")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
