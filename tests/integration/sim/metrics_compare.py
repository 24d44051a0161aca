#!/usr/bin/env python3
"""Compares two d6sim metrics.json files: every key of the recorded one must
be present in the new one with the same value (numbers within a relative
1e-12, everything else equal). Prints each difference; exit 1 if any.

The recorded file prints numbers with 6 significant digits (%.6g). Should the
writer print more digits one day, a new number that carries more digits than
that is compared after rounding it the same way (%.6g), exactly."""
import json
import math
import sys

REL = 1e-12


def walk(path, a, b, out):
    if isinstance(a, dict):
        if not isinstance(b, dict):
            out.append(f"{path}: recorded an object, now {type(b).__name__}")
            return
        for k, v in a.items():
            if k not in b:
                out.append(f"{path}.{k}: missing")
            else:
                walk(f"{path}.{k}", v, b[k], out)
    elif isinstance(a, list):
        if not isinstance(b, list) or len(a) != len(b):
            out.append(f"{path}: recorded a list of {len(a)}, now {b!r:.60}")
            return
        for i, (x, y) in enumerate(zip(a, b)):
            walk(f"{path}[{i}]", x, y, out)
    elif isinstance(a, (int, float)) and not isinstance(a, bool):
        if not isinstance(b, (int, float)) or isinstance(b, bool):
            out.append(f"{path}: recorded {a}, now {b!r}")
        elif a != b and not (math.isnan(a) and math.isnan(b)):
            scale = max(abs(a), abs(b))
            finer = float("%.6g" % b) != b  # printed with more digits than the record
            if finer and float("%.6g" % b) == a:
                return
            if not (abs(a - b) <= REL * scale):
                out.append(f"{path}: recorded {a!r}, now {b!r} (rel {abs(a - b) / scale:.3g})")
    elif a != b:
        out.append(f"{path}: recorded {a!r}, now {b!r}")


def main():
    if len(sys.argv) != 3:
        print("usage: metrics_compare.py RECORDED.json NEW.json", file=sys.stderr)
        return 2
    with open(sys.argv[1]) as f:
        rec = json.load(f)
    with open(sys.argv[2]) as f:
        new = json.load(f)
    diffs = []
    walk("", rec, new, diffs)
    for d in diffs:
        print("  " + d)
    return 1 if diffs else 0


if __name__ == "__main__":
    sys.exit(main())
