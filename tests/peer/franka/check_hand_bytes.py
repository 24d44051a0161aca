"""The Franka Hand's request bytes: Franka's own client (pylibfranka 0.21.3's
Gripper, in .venv-franka) and ours (HandClient, `fr3_sim_check hand-seq`)
make the same calls -- connect, homing, move(0.03, 0.1), grasp(0.02, 0.1,
30, 0.005, 0.005), stop -- against a recording hand on a loopback address of
this run's own (the hand's port 1338 is fixed); every request must be equal
byte for byte, the Connect's UDP port (ephemeral) aside. Exit 77 without the venv.

  check_hand_bytes.py --check BIN
  check_hand_bytes.py --pylibfranka HOST     (run by the above in .venv-franka)
"""
import argparse
import os
import socket
import struct
import subprocess
import sys

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..", ".."))


def record(host: str, client_argv, env=None, timeout=30):
    """Serves one client on host:1338 (answers success), returns its request messages."""
    srv = socket.socket()
    srv.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
    srv.bind((host, 1338))
    srv.listen(1)
    srv.settimeout(timeout)
    proc = subprocess.Popen(client_argv, env=env)
    got = []
    try:
        c, _ = srv.accept()
        c.settimeout(timeout)
        buf = b""
        while True:
            while len(buf) < 10 or len(buf) < struct.unpack("<HII", buf[:10])[2]:
                d = c.recv(4096)
                if not d:
                    raise EOFError
                buf += d
            cmd, cid, size = struct.unpack("<HII", buf[:10])
            m, buf = buf[:size], buf[size:]
            got.append(m)
            if cmd == 0:
                c.sendall(struct.pack("<HII", 0, cid, 14) + struct.pack("<HH", 0, 3))
            else:
                c.sendall(struct.pack("<HII", cmd, cid, 12) + struct.pack("<H", 0))
            if cmd == 4:
                break
    except (EOFError, socket.timeout, OSError) as e:
        print(f"recording {client_argv[0]}: {type(e).__name__} {e}")
    finally:
        srv.close()
        try:
            rc = proc.wait(timeout=10)
        except subprocess.TimeoutExpired:
            proc.kill()
            rc = proc.wait()
    return got, rc


def pylibfranka_side(host: str) -> int:
    import pylibfranka
    g = pylibfranka.Gripper(host)
    ok = g.homing() and g.move(0.03, 0.1) and g.grasp(0.02, 0.1, 30.0, 0.005, 0.005) and g.stop()
    return 0 if ok else 1


def main() -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("--check")
    ap.add_argument("--pylibfranka")
    a = ap.parse_args()
    if a.pylibfranka:
        return pylibfranka_side(a.pylibfranka)
    venv = os.environ.get("D6_FRANKA_VENV", os.path.join(ROOT, ".venv-franka"))
    py = os.path.join(venv, "bin", "python")
    if not os.access(py, os.X_OK) or subprocess.run([py, "-c", "import pylibfranka"], capture_output=True).returncode:
        print(f"SKIPPED: no pylibfranka in {venv} (scripts/setup makes it; it needs PyPI)")
        return 77
    pid = os.getpid()
    host = f"127.78.{(pid >> 8) & 255}.{(pid & 255) % 254 + 1}"
    theirs, rc1 = record(host, [py, os.path.abspath(__file__), "--pylibfranka", host])
    ours, rc2 = record(host, [a.check, "hand-seq", host])
    print(f"pylibfranka: {len(theirs)} requests (exit {rc1}); ours: {len(ours)} requests (exit {rc2})")

    def masked(ms):  # the Connect's udp_port is ephemeral
        return [m[:-2] + b"\0\0" if m[:2] == b"\0\0" else m for m in ms]

    fail = rc1 != 0 or rc2 != 0 or len(theirs) != 5
    for i, (t, o) in enumerate(zip(masked(theirs), masked(ours))):
        same = t == o
        print(f"request {i}: {'equal' if same else 'DIFFERENT'}  {t.hex()}" + ("" if same else f" vs {o.hex()}"))
        fail |= not same
    fail |= len(theirs) != len(ours)
    print(f"{0 if fail else 1} passed, {1 if fail else 0} failed")
    return 1 if fail else 0


if __name__ == "__main__":
    sys.exit(main())
