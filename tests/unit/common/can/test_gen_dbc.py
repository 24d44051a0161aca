#!/usr/bin/env python3
"""common/can/gen_dbc.py: the generated tables say what the DBC says, and a
DBC the codec cannot follow is refused with a message that names the problem.

1. Every message and signal of proto/delta6.dbc appears in the generated
   header with its id, length, FD flag, start bit, width, signedness, factor,
   offset and range, compared with cantools' own reading of the file
   (skipped, exit 77, without cantools).
2. Edited copies of the DBC (Motorola byte order, overlapping signals, a
   signal past the frame end, a factor that is not a multiple of 1e-9, a
   classic value frame whose layout differs from the others, no VERSION,
   two signals whose constants would have the same name) make the
   generator fail (exit 1) with the expected words on stderr.
usage: test_gen_dbc.py GEN_DBC_PY DBC
"""
import os
import re
import subprocess
import sys
import tempfile

gen, dbc = sys.argv[1], sys.argv[2]
fail = 0


def run(path):
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "d6_can_dbc.h")
        p = subprocess.run([sys.executable, gen, path, out], capture_output=True, text=True)
        text = open(out).read() if p.returncode == 0 else ""
    return p.returncode, text, p.stderr


def snake(name):
    if name.startswith("D6_"):
        name = name[3:]
    return re.sub(r"(?<=[a-z0-9])(?=[A-Z])", "_", name).upper()


rc, header, err = run(dbc)
if rc != 0:
    print(f"FAIL: the generator refused {dbc}: {err}")
    sys.exit(1)
consts = dict(re.findall(r"#define (\w+) \(?([-0-9A-Fa-fxXULl]+)\)?", header))


def num(name):
    v = consts[name].rstrip("ULul")
    return int(v, 16) if v.lower().startswith("0x") else int(v)


# 2. malformed copies
src = open(dbc).read()
cases = [
    ("Motorola byte order", src.replace(" SG_ Fx : 0|16@1- ", " SG_ Fx : 0|16@0- ", 1), "Motorola"),
    ("overlapping signals", src.replace(" SG_ Fy : 16|16@1- ", " SG_ Fy : 8|16@1- ", 1), "overlaps"),
    ("signal past the end", src.replace(" SG_ ConfigCrc : 32|32@1+", " SG_ ConfigCrc : 40|32@1+"), "outside"),
    ("factor not a multiple of 1e-9", src.replace("(0.002,0)", "(0.0020000001,0)", 1), "multiple of 1e-9"),
    ("vec3 layouts differ", src.replace(" SG_ Mx : 0|16@1- (5e-05,0)", " SG_ Mx : 0|16@1+ (5e-05,0)", 1), "same layout"),
    ("no VERSION", src.replace('VERSION "delta6-can-2"', 'VERSION ""'), "VERSION"),
    ("name collision", src.replace(" SG_ Enc1Reserved : 15|1@1+", " SG_ Enc1COUNT : 15|1@1+", 1), "two constants"),
]
for what, text, words in cases:
    if text == src:
        print(f"FAIL {what}: the edit did not apply (the DBC changed?)")
        fail = 1
        continue
    with tempfile.NamedTemporaryFile("w", suffix=".dbc", delete=False) as f:
        f.write(text)
    rc, _, err = run(f.name)
    os.unlink(f.name)
    if rc != 1 or words not in err:
        print(f"FAIL {what}: exit {rc}, stderr {err.strip()!r} (wanted exit 1 and {words!r})")
        fail = 1
    else:
        print(f"ok   refused ({what}): {err.strip()}")

# 1. against cantools
try:
    import cantools
except ImportError as e:
    print(f"SKIP the cantools half: cantools not available ({e}); run scripts/setup")
    sys.exit(1 if fail else 77)
db = cantools.database.load_file(dbc, strict=False)
n_sig = 0
for m in db.messages:
    p = "D6DBC_" + snake(m.name)
    want = {f"{p}_ID": m.frame_id, f"{p}_LEN": m.length, f"{p}_FD": 1 if m.is_fd else 0}
    for s in m.signals:
        q = f"{p}_{snake(s.name)}"
        n_sig += 1
        want.update({f"{q}_START": s.start, f"{q}_BITS": s.length, f"{q}_SIGNED": 1 if s.is_signed else 0,
                     f"{q}_FACTOR_E9": round(s.scale * 1e9), f"{q}_OFFSET_E9": round(s.offset * 1e9),
                     f"{q}_MIN": round((s.minimum - s.offset) / s.scale),
                     f"{q}_MAX": round((s.maximum - s.offset) / s.scale)})
        if s.byte_order != "little_endian":
            print(f"FAIL {m.name}.{s.name}: cantools reads it as {s.byte_order}")
            fail = 1
    for k, v in want.items():
        if k not in consts:
            print(f"FAIL {k}: not in the generated header")
            fail = 1
        elif num(k) != v:
            print(f"FAIL {k}: generated {num(k)}, cantools {v}")
            fail = 1
    for s in m.signals:
        if s.choices:
            for v, name in s.choices.items():
                k = f"{p}_{snake(s.name)}_V_{re.sub(r'[^A-Z0-9]', '_', str(name).upper())}"
                if k not in consts or num(k) != int(v):
                    print(f"FAIL {k}: generated {consts.get(k)}, cantools {v}")
                    fail = 1
print(f"{'ok  ' if not fail else 'FAIL'} generated tables: {len(db.messages)} messages, {n_sig} signals "
      f"agree with cantools {cantools.__version__}")
sys.exit(1 if fail else 0)
