#!/usr/bin/env python3
"""Host side of kernel_interop: the guest's `candump -L` log of vcan0, decoded
by the cantools command line (`cantools decode --single-line proto/delta6.dbc`,
as a user would), gives the same physical values d6cat printed for the same
samples, in the classic and the FD layout; and the log holds the ACK / NACKs
of the frames cansend injected.

usage: check_interop.py OUTDIR --dbc proto/delta6.dbc
OUTDIR holds candump.log, d6cat-classic.txt and d6cat-fd.txt from the guest.
Exit 0 on success, 1 on a mismatch, 77 if cantools is not installed.
"""
import argparse
import re
import subprocess
import sys

try:
    import cantools  # noqa: F401  (the CLI below is the same package)
except ImportError:
    print("SKIP: cantools is not installed in this Python (scripts/setup puts it in .venv)")
    sys.exit(77)

CLASSIC = {"D6_Force": ("Fx", "Fy", "Fz"), "D6_Moment": ("Mx", "My", "Mz"),
           "D6_Position": ("X", "Y", "Z"), "D6_Orientation": ("Roll", "Pitch", "Yaw")}
FIELDS = ("Fx", "Fy", "Fz", "Mx", "My", "Mz", "X", "Y", "Z", "Roll", "Pitch", "Yaw")
# d6cat prints F with 3 decimals and M, X, R with 6; the wire LSBs (2 mN,
# 50 uN.m, 2 um, 50 urad) are exact at those precisions.
TOL = (5e-4,) * 3 + (5e-7,) * 9

LINE = re.compile(r"^\(\S+\) (\S+) ([0-9A-F]{3})#(#?)\S* :: (\w+)\((.*)\)$")
D6CAT = re.compile(r"seq=(\d+) st=0x([0-9a-f]+)(?:\[[A-Z_,]*\])? F=\[([^\]]*)\] N M=\[([^\]]*)\] N\.m "
                   r"X=\[([^\]]*)\] m R=\[([^\]]*)\] rad")


def decode(dbc, log):
    out = subprocess.run([sys.executable, "-m", "cantools", "decode", "--single-line", dbc],
                         stdin=open(log, "rb"), capture_output=True, text=True, check=True)
    msgs = []
    for line in out.stdout.splitlines():
        m = LINE.match(line.strip())
        if not m:
            continue
        sig = {}
        for part in m.group(5).split(", "):
            k, _, v = part.partition(": ")
            v = v.split(" ")[0]
            try:
                sig[k] = float(v)
            except ValueError:
                sig[k] = v
        msgs.append((m.group(4), int(m.group(2), 16), m.group(3) == "#", sig))
    return msgs


def samples_from_log(msgs):
    """Classic: FORCE, MOMENT, POSITION, ORIENTATION with one 8-bit Seq make a
    sample; FD: one D6_FdSample. Returns (layout, seq, values) in log order."""
    out, cur, cur_seq = [], {}, None
    for name, _id, _fd, sig in msgs:
        if name == "D6_FdSample":
            out.append(("fd", int(sig["Seq"]), tuple(sig[f] for f in FIELDS)))
        elif name in CLASSIC:
            seq = int(sig["Seq"])
            if seq != cur_seq:
                cur, cur_seq = {}, seq
            for f in CLASSIC[name]:
                cur[f] = sig[f]
            if len(cur) == 12:
                out.append(("classic", seq, tuple(cur[f] for f in FIELDS)))
                cur = {}
    return out


def d6cat_samples(path):
    out = []
    for line in open(path):
        m = D6CAT.search(line)
        if m:
            vals = []
            for g in m.groups()[2:]:
                vals += [float(x) for x in g.split()]
            out.append((int(m.group(1)), tuple(vals)))
    return out


def match(name, printed, logged, layout):
    """Every sample d6cat printed is, in order, a sample of the log with the
    same sequence number (8 bits on classic frames) and the same values."""
    logged = [s for s in logged if s[0] == layout]
    i, bad = 0, 0
    for seq, vals in printed:
        want = seq & 0xFF if layout == "classic" else seq
        while i < len(logged) and not (logged[i][1] == want and all(
                abs(a - b) <= t for a, b, t in zip(vals, logged[i][2], TOL))):
            i += 1
        if i == len(logged):
            bad += 1
            print(f"FAIL {name}: d6cat sample seq={seq} {vals} not in the cantools decode")
            i = 0
            continue
        i += 1
    distinct = len({v for _, v in printed})
    print(f"{name}: {len(printed)} d6cat samples, {len(printed) - bad} equal to cantools' decode "
          f"of candump -L ({distinct} distinct values; {len(logged)} {layout} samples logged)")
    return bad == 0 and len(printed) > 0 and distinct >= 5


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("outdir")
    ap.add_argument("--dbc", required=True)
    a = ap.parse_args()
    msgs = decode(a.dbc, f"{a.outdir}/candump.log")
    logged = samples_from_log(msgs)
    ok = match("classic", d6cat_samples(f"{a.outdir}/d6cat-classic.txt"), logged, "classic")
    ok &= match("fd", d6cat_samples(f"{a.outdir}/d6cat-fd.txt"), logged, "fd")
    fd_frames = sum(1 for n, _i, fd, _s in msgs if n == "D6_FdSample" and fd)
    if fd_frames == 0:
        print("FAIL: no CAN FD frame in the candump log")
        ok = False
    # The ACKs of the injected commands, as cantools names their results.
    acks = {(int(s["AckOpcode"]), int(s["AckToken"])): s["Result"]
            for n, _i, _fd, s in msgs if n == "D6_Ack"}
    want = {(0x01, 0xAA): "OK", (0x01, 0xBB): "NACK_LENGTH", (0x01, 0xCC): "NACK_ARGUMENT",
            (0xEE, 0xDD): "NACK_OPCODE", (0x02, 0xEE): "OK"}
    for k, v in want.items():
        got = acks.get(k)
        print(f"cansend opcode=0x{k[0]:02X} token=0x{k[1]:02X}: {got} (expected {v})")
        if got != v:
            ok = False
    print("interop (host side):", "ok" if ok else "FAILED")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
