#!/usr/bin/env python3
"""Peer check of the Delta6 CAN codec against cantools and proto/delta6.dbc.

1. codec -> cantools: the helper packs random messages of every type with our
   codec and prints each frame with the physical values the codec's units
   layer gives; cantools decodes the same bytes from the DBC (id minus node)
   and must agree on every signal, on the length and on the FD flag.
2. cantools -> codec: random signal values (seeded) are encoded by cantools
   and decoded by our codec through the helper; the values must agree.
3. Frames that cantools would also reject (truncated, unknown id) are
   refused by our codec.
Exit 0 on success, 1 on a mismatch, 77 if cantools is not installed.
"""
import argparse
import random
import subprocess
import sys

try:
    import cantools
except ImportError as exc:  # pragma: no cover
    print(f"cantools not available ({exc}); run scripts/setup")
    sys.exit(77)

TOL = 1e-12
NODE_MASK = 0xF


def parse_line(line):
    frame, _, rest = line.partition(" | ")
    fid, length, fd, hexdata = frame.split()
    data = b"" if hexdata == "-" else bytes.fromhex(hexdata)
    node_s, _, kvs = rest.partition(" |")
    values = {}
    err = None
    if node_s.startswith("ERR"):
        err = node_s[4:]
    else:
        for kv in kvs.split():
            k, v = kv.split("=")
            values[k] = float(v) if any(c in v for c in ".eE") else int(v)
    return int(fid, 16), int(length), fd == "1", data, (None if err else int(node_s)), values, err


def same(a, b):
    return abs(float(a) - float(b)) <= TOL * max(1.0, abs(float(a)))


def compare(where, ours, theirs):
    if set(ours) != set(theirs):
        return f"{where}: signal sets differ: ours-only {sorted(set(ours) - set(theirs))}, " \
               f"cantools-only {sorted(set(theirs) - set(ours))}"
    for k in ours:
        if not same(ours[k], theirs[k]):
            return f"{where}: {k}: codec {ours[k]!r} vs cantools {theirs[k]!r}"
    return None


def random_values(msg, rng):
    """Random valid signal values for one message, in physical units."""
    mux_value = None
    if msg.is_multiplexed():
        mux_value = rng.randint(1, 9)
    values = {}
    for sig in msg.signals:
        if sig.multiplexer_ids is not None and mux_value not in sig.multiplexer_ids:
            continue
        if sig.is_multiplexer:
            values[sig.name] = mux_value
            continue
        if sig.name.endswith("Reserved"):
            raw = 0
        else:
            lo = sig.conversion.numeric_scaled_to_raw(sig.minimum)
            hi = sig.conversion.numeric_scaled_to_raw(sig.maximum)
            raw = rng.randint(int(round(lo)), int(round(hi)))
        values[sig.name] = sig.conversion.raw_to_scaled(raw, decode_choices=False)
    if msg.name == "D6_FdSample":
        # Halves that Content does not select are zero, and so are their saturation bits.
        content = values["Content"]
        mask = values["SatMask"]
        if not content & 1:
            for n in ("Fx", "Fy", "Fz", "Mx", "My", "Mz"):
                values[n] = 0
            mask &= ~0x3F
        if not content & 2:
            for n in ("X", "Y", "Roll", "Pitch", "Yaw"):
                values[n] = 0
            values["Z"] = 0.167
            mask &= ~0xFC0
        values["SatMask"] = mask
    return values


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--helper", required=True)
    ap.add_argument("--dbc", required=True)
    ap.add_argument("--seed", type=int, default=0xD6)
    ap.add_argument("--count", type=int, default=300, help="messages per type")
    args = ap.parse_args()

    db = cantools.database.load_file(args.dbc)
    errors = []

    # 1. codec -> cantools
    out = subprocess.run([args.helper, "gen", str(args.seed), str(args.count)], check=True,
                         capture_output=True, text=True).stdout.splitlines()
    seen = set()
    for line in out:
        fid, length, fd, data, node, ours, err = parse_line(line)
        assert err is None, line
        msg = db.get_message_by_frame_id(fid & ~NODE_MASK)
        seen.add(msg.name)
        if msg.length != length or msg.is_fd != fd or node != (fid & NODE_MASK):
            errors.append(f"{line}: length/format/node differs from the DBC ({msg.length}, {msg.is_fd})")
            continue
        theirs = msg.decode(data, decode_choices=False)
        e = compare(f"codec->cantools {msg.name} {data.hex()}", ours, theirs)
        if e:
            errors.append(e)
    if len(seen) != len(db.messages):
        errors.append(f"codec produced only {sorted(seen)}")
    n_forward = len(out)

    # 2. cantools -> codec, and 3. malformed frames
    rng = random.Random(args.seed)
    lines, expected = [], []
    for msg in db.messages:
        for _ in range(args.count):
            values = random_values(msg, rng)
            node = rng.randint(0, 15)
            data = msg.encode(values, strict=True)
            fid = msg.frame_id | node
            lines.append(f"{fid:03X} {len(data)} {int(msg.is_fd)} {data.hex() or '-'}")
            expected.append((msg, node, msg.decode(data, decode_choices=False)))
        # truncated by one byte, and one byte too long
        data = msg.encode(random_values(msg, rng), strict=True)
        lines.append(f"{msg.frame_id:03X} {len(data) - 1} {int(msg.is_fd)} {data[:-1].hex() or '-'}")
        expected.append((msg, None, "wrong frame length"))
        lines.append(f"{msg.frame_id:03X} {len(data) + 1} {int(msg.is_fd)} {(data + bytes(1)).hex()}")
        expected.append((msg, None, "wrong frame length"))
    known = {m.frame_id for m in db.messages}
    unknown = [i for i in range(0, 0x800, 0x10) if i not in known]
    for fid in unknown:
        lines.append(f"{fid | 3:03X} 8 0 0000000000000000")
        expected.append((None, None, "unknown or invalid CAN id"))
    res = subprocess.run([args.helper, "decode"], input="\n".join(lines) + "\n", check=True,
                         capture_output=True, text=True).stdout.splitlines()
    if len(res) != len(lines):
        errors.append(f"helper answered {len(res)} of {len(lines)} frames")
    for sent, got, (msg, node, want) in zip(lines, res, expected):
        fid, length, fd, data, gnode, ours, err = parse_line(got)
        if isinstance(want, str):
            if err != want:
                errors.append(f"cantools->codec {sent}: expected error '{want}', got {got}")
            continue
        if err is not None or gnode != node:
            errors.append(f"cantools->codec {sent}: codec says {got}")
            continue
        e = compare(f"cantools->codec {msg.name} {sent}", ours, want)
        if e:
            errors.append(e)

    for e in errors[:20]:
        print("MISMATCH", e)
    print(f"cantools {cantools.__version__}: {n_forward} codec frames decoded by cantools, "
          f"{len(lines)} cantools frames decoded by the codec "
          f"({len(db.messages)} message types, FD: "
          f"{', '.join(m.name for m in db.messages if m.is_fd)}); {len(errors)} mismatches")
    return 1 if errors else 0


if __name__ == "__main__":
    sys.exit(main())
