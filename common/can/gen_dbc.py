#!/usr/bin/env python3
"""Generates d6_can_dbc.h, the message tables of the CAN codec, from
proto/delta6.dbc (the one definition of the protocol).

usage: gen_dbc.py DBC OUT.h

Run by the build (common/can/dbc.cmake) into the build tree, for the host
and for the firmware's cross build; never committed. The header holds only
integer constants (no code, no float), named D6DBC_<MESSAGE>_<SIGNAL>_<WHAT>:

- per message: ID (of node 0; the type is ID >> 4), LEN (bytes), FD (0/1,
  from the VFrameFormat attribute);
- per signal: START (Intel bit number), BITS, SIGNED, MIN and MAX (the
  physical range in raw units), FACTOR_E9 and OFFSET_E9 (factor and offset
  times 10^9, which must be integers);
- per multiplexed message: MUX_NONE_USED and MUX_<n>_USED, the bits the
  signals of no branch / of branch n use (little-endian 64-bit masks, for
  the reserved-bits check);
- per value table (VAL_): one constant per name (_V_NAME), VAL_MIN, VAL_MAX and
  VALID_MASK (bit v set for each defined value v < 32);
- D6DBC_PROTOCOL_VERSION from VERSION "delta6-can-N".

It refuses what the codec cannot follow: a Motorola (big-endian) signal, a
signal outside its frame, overlapping signals, a non-integer factor or
offset, and messages the codec handles with one code path (the four classic
value frames, the two classic raw frames) whose layouts differ.
"""
import re
import sys

MSG_RE = re.compile(r"^BO_\s+(\d+)\s+(\w+)\s*:\s*(\d+)\s+(\w+)")
SIG_RE = re.compile(
    r"^\s*SG_\s+(\w+)\s*(M|m\d+)?\s*:\s*(\d+)\|(\d+)@([01])([+-])\s*"
    r"\(\s*([-+0-9.eE]+)\s*,\s*([-+0-9.eE]+)\s*\)\s*\[\s*([-+0-9.eE]+)\s*\|\s*([-+0-9.eE]+)\s*\]")
VAL_RE = re.compile(r'^VAL_\s+(\d+)\s+(\w+)\s+(.*);\s*$')
ATTR_RE = re.compile(r'^BA_\s+"VFrameFormat"\s+BO_\s+(\d+)\s+(\d+)\s*;')
VERSION_RE = re.compile(r'^VERSION\s+"delta6-can-(\d+)"')


class DbcError(Exception):
    pass


def snake(name):
    """D6_FdSample -> FD_SAMPLE, EncFault -> ENC_FAULT, Enc1Count -> ENC1_COUNT."""
    if name.startswith("D6_"):
        name = name[3:]
    s = re.sub(r"(?<=[a-z0-9])(?=[A-Z])", "_", name)
    return s.upper()


def exact_e9(text, what):
    """A decimal number times 10^9 as an exact integer (error if it is not one)."""
    m = re.fullmatch(r"([-+]?)(\d*)(?:\.(\d*))?(?:[eE]([-+]?\d+))?", text)
    if not m:
        raise DbcError(f"{what}: not a number: {text}")
    sign, ip, fp, ex = m.group(1), m.group(2) or "0", m.group(3) or "", int(m.group(4) or 0)
    digits = int(ip + fp) if (ip + fp) else 0
    scale = 9 + ex - len(fp)
    if scale >= 0:
        v = digits * 10 ** scale
    else:
        q, r = divmod(digits, 10 ** -scale)
        if r:
            raise DbcError(f"{what}: {text} is not a multiple of 1e-9")
        v = q
    return -v if sign == "-" else v


def parse(path):
    msgs, order, vals, fd, version = {}, [], {}, {}, None
    with open(path, encoding="utf-8") as f:
        cur = None
        for n, line in enumerate(f, 1):
            where = f"{path}:{n}"
            m = VERSION_RE.match(line)
            if m:
                version = int(m.group(1))
                continue
            m = MSG_RE.match(line)
            if m:
                cur = {"id": int(m.group(1)), "name": m.group(2), "len": int(m.group(3)), "sigs": []}
                if cur["id"] > 0x7FF:
                    raise DbcError(f"{where}: {cur['name']}: only 11-bit identifiers")
                msgs[cur["id"]] = cur
                order.append(cur["id"])
                continue
            if line.strip().startswith("SG_"):
                m = SIG_RE.match(line)
                if not m or cur is None:
                    raise DbcError(f"{where}: cannot read the signal: {line.strip()}")
                name, mux, start, bits, order_bit, sign = m.group(1, 2, 3, 4, 5, 6)
                if order_bit != "1":
                    raise DbcError(f"{where}: {cur['name']}.{name}: Motorola (@0) byte order is not supported")
                sig = {"name": name, "mux": mux, "start": int(start), "bits": int(bits), "signed": sign == "-",
                       "factor": exact_e9(m.group(7), f"{where}: factor"),
                       "offset": exact_e9(m.group(8), f"{where}: offset"),
                       "min": m.group(9), "max": m.group(10)}
                if sig["bits"] < 1 or sig["bits"] > 32 or sig["start"] + sig["bits"] > 8 * cur["len"]:
                    raise DbcError(f"{where}: {cur['name']}.{name}: bits {sig['start']}..{sig['start'] + sig['bits'] - 1}"
                                   f" outside the {cur['len']}-byte frame")
                cur["sigs"].append(sig)
                continue
            if not line.strip():
                cur = None
            m = VAL_RE.match(line)
            if m:
                pairs = re.findall(r'(\d+)\s+"([^"]*)"', m.group(3))
                vals[(int(m.group(1)), m.group(2))] = [(int(v), s) for v, s in pairs]
                continue
            m = ATTR_RE.match(line)
            if m:
                fd[int(m.group(1))] = int(m.group(2)) in (14, 15)
    if version is None:
        raise DbcError(f'{path}: no VERSION "delta6-can-N" line')
    for i in order:
        msg = msgs[i]
        msg["fd"] = fd.get(i, False)
        if not msg["fd"] and msg["len"] > 8:
            raise DbcError(f"{msg['name']}: {msg['len']} bytes needs VFrameFormat StandardCAN_FD")
        # No two signals of the same multiplexer branch share a bit.
        branches = {}
        for s in msg["sigs"]:
            key = s["mux"] if s["mux"] and s["mux"] != "M" else None
            branches.setdefault(key, []).append(s)
        for key, ss in branches.items():
            if key is not None:
                ss = ss + branches.get(None, [])
            used = {}
            for s in ss:
                for b in range(s["start"], s["start"] + s["bits"]):
                    if b in used:
                        raise DbcError(f"{msg['name']}: {s['name']} overlaps {used[b]} at bit {b}")
                    used[b] = s["name"]
    return version, msgs, order, vals


def raw_limit(sig, text, what):
    """The raw value of a physical limit, (phys - offset) / factor, exact."""
    v = exact_e9(text, what)
    num = v - sig["offset"]
    if sig["factor"] == 0 or num % sig["factor"]:
        raise DbcError(f"{what}: {text} is not a whole number of LSBs")
    return num // sig["factor"]


def layout(msg):
    return [(s["name"], s["start"], s["bits"], s["signed"], s["factor"], s["offset"]) for s in msg["sigs"]]


def same_layout(msgs, names, why):
    ms = [m for m in msgs.values() if m["name"] in names]
    if len(ms) != len(names):
        raise DbcError(f"expected the messages {', '.join(names)}")
    ref = ms[0]
    for m in ms[1:]:
        a = [(x[1], x[2], x[3]) for x in layout(ref)]
        b = [(x[1], x[2], x[3]) for x in layout(m)]
        if a != b or m["len"] != ref["len"] or m["fd"] != ref["fd"]:
            raise DbcError(f"{m['name']} and {ref['name']} must have the same layout ({why})")


def generate(dbc, out):
    version, msgs, order, vals = parse(dbc)
    same_layout(msgs, ["D6_Force", "D6_Moment", "D6_Position", "D6_Orientation"],
                "the codec packs the four classic value frames with one code path")
    same_layout(msgs, ["D6_RawA", "D6_RawB"], "the codec packs both classic raw frames with one code path")
    lines = ["/* Generated from proto/delta6.dbc by common/can/gen_dbc.py at build time: do not edit. */",
             "#ifndef D6_CAN_DBC_H", "#define D6_CAN_DBC_H", "",
             f"#define D6DBC_PROTOCOL_VERSION {version}U", ""]
    for i in order:
        m = msgs[i]
        p = "D6DBC_" + snake(m["name"])
        lines += [f"/* {m['name']}: id 0x{m['id']:03X} + node, {m['len']} bytes, {'CAN FD' if m['fd'] else 'classic'} */",
                  f"#define {p}_ID 0x{m['id']:03X}U", f"#define {p}_LEN {m['len']}U", f"#define {p}_FD {1 if m['fd'] else 0}"]
        for s in m["sigs"]:
            q = f"{p}_{snake(s['name'])}"
            what = f"{m['name']}.{s['name']}"
            lo, hi = raw_limit(s, s["min"], what + " min"), raw_limit(s, s["max"], what + " max")
            lines += [f"#define {q}_START {s['start']}U", f"#define {q}_BITS {s['bits']}U",
                      f"#define {q}_SIGNED {1 if s['signed'] else 0}",
                      f"#define {q}_MIN ({lo}L)", f"#define {q}_MAX ({hi}L)",
                      f"#define {q}_FACTOR_E9 ({s['factor']}LL)", f"#define {q}_OFFSET_E9 ({s['offset']}LL)"]
        if any(s["mux"] == "M" for s in m["sigs"]):
            plain = sum(((1 << s["bits"]) - 1) << s["start"] for s in m["sigs"] if not s["mux"] or s["mux"] == "M")
            lines.append(f"#define {p}_MUX_NONE_USED 0x{plain:016X}ULL")
            for k in sorted({int(s["mux"][1:]) for s in m["sigs"] if s["mux"] and s["mux"] != "M"}):
                used = plain | sum(((1 << s["bits"]) - 1) << s["start"] for s in m["sigs"] if s["mux"] == f"m{k}")
                lines.append(f"#define {p}_MUX_{k}_USED 0x{used:016X}ULL")
        for (mid, sname), table in sorted(vals.items()):
            if mid != i:
                continue
            q = f"{p}_{snake(sname)}"
            mask = 0
            for v, name in table:
                lines.append(f"#define {q}_V_{re.sub(r'[^A-Z0-9]', '_', name.upper())} {v}U")
                if v < 32:
                    mask |= 1 << v
            lines += [f"#define {q}_VAL_MIN {min(v for v, _ in table)}U",
                      f"#define {q}_VAL_MAX {max(v for v, _ in table)}U",
                      f"#define {q}_VALID_MASK 0x{mask:08X}UL"]
        lines.append("")
    seen = {}
    for ln in lines:
        if ln.startswith("#define "):
            name = ln.split()[1]
            if name in seen:
                raise DbcError(f"two constants would be named {name}: rename a signal or value")
            seen[name] = True
    lines.append("#endif /* D6_CAN_DBC_H */")
    text = "\n".join(lines) + "\n"
    if out:
        with open(out, "w", encoding="utf-8") as f:
            f.write(text)
    else:
        sys.stdout.write(text)


def main():
    if len(sys.argv) not in (2, 3):
        print(__doc__, file=sys.stderr)
        return 2
    try:
        generate(sys.argv[1], sys.argv[2] if len(sys.argv) == 3 else None)
    except (DbcError, OSError) as e:
        print(f"gen_dbc.py: {e}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
