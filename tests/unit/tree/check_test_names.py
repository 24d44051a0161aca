#!/usr/bin/env python3
"""Test names and test folders follow one scheme (tests/README.md).

Names: every CTest test is <kind>_<component>[_<what>], lower case, words
joined by '_', where kind is test (unit and integration), peer, fil,
fuzz_replay, kernel, dds or video.
Folders: tests/unit and tests/bench mirror the source folders: every folder
under them that holds a file is tests/<unit|bench>/<path> for an existing
source folder <path> under common/, host/, sim/ or firmware/, except the
whole-tree folders in EXCEPTIONS (and what is below them).
Usage: check_test_names.py CTEST BUILD_DIR SOURCE_DIR. Exit 0 all conform,
1 with the offending names and folders listed, 2 when ctest can't list the
tests or a tree is missing."""
import os
import re
import subprocess
import sys

SCHEME = re.compile(r"^(test|peer|fil|fuzz_replay|kernel|dds|video)_[a-z0-9]+(_[a-z0-9]+)*$")
# Names off the scheme kept on purpose (none now; a rename waits here with its reason).
PENDING = set()

# Source roots a test folder may mirror, and the folders that mirror none on purpose.
SOURCE_ROOTS = ("common", "host", "sim", "firmware")
MIRRORED = ("unit", "bench")
EXCEPTIONS = {
    "unit/tree": "whole-tree checks: the layering arrows, test names and test folders",
    "bench/util": "the benchmarks' timing helper d6_bench_util, no benchmark of its own",
}
IGNORED_DIRS = ("__pycache__",)


def misplaced_folders(src):
    """Folders under tests/unit and tests/bench holding files that mirror no
    source folder, as (folder relative to src, reason)."""
    bad = [(f"tests/{e}", "listed in EXCEPTIONS but absent") for e in EXCEPTIONS
           if not os.path.isdir(os.path.join(src, "tests", e))]
    for kind in MIRRORED:
        top = os.path.join(src, "tests", kind)
        if not os.path.isdir(top):
            bad.append((f"tests/{kind}", "missing"))
            continue
        for d, dirs, files in os.walk(top):
            rel = os.path.relpath(d, top).replace(os.sep, "/")
            dirs[:] = sorted(x for x in dirs if not x.startswith(".") and x not in IGNORED_DIRS
                             and f"{kind}/{x if rel == '.' else rel + '/' + x}" not in EXCEPTIONS)
            if rel == "." or not any(not f.startswith(".") for f in files):
                continue
            if rel.split("/")[0] not in SOURCE_ROOTS:
                bad.append((f"tests/{kind}/{rel}", f"not under a source root ({', '.join(SOURCE_ROOTS)})"))
            elif not os.path.isdir(os.path.join(src, rel)):
                bad.append((f"tests/{kind}/{rel}", f"no source folder {rel}/"))
    return bad


def main():
    if len(sys.argv) != 4:
        print(__doc__, file=sys.stderr)
        return 2
    ctest, build, src = sys.argv[1], sys.argv[2], sys.argv[3]
    try:
        out = subprocess.run([ctest, "-N"], cwd=build, capture_output=True, text=True, timeout=60, check=True).stdout
    except (OSError, subprocess.SubprocessError) as e:
        print(f"check_test_names: cannot list the tests: {e}", file=sys.stderr)
        return 2
    names = re.findall(r"^\s*Test\s+#\d+:\s+(\S+)\s*$", out, re.M)
    if not names:
        print("check_test_names: ctest -N listed no tests", file=sys.stderr)
        return 2
    bad = sorted(n for n in names if not SCHEME.match(n) and n not in PENDING)
    for n in bad:
        print(f"test name off the scheme <kind>_<component>[_<what>]: {n}")
    print(f"check_test_names: {len(names)} tests, {len(bad)} off the scheme, {len(PENDING)} pending")
    folders = misplaced_folders(src)
    for f, why in folders:
        print(f"test folder {f} mirrors no source folder: {why}")
    print(f"check_test_names: {len(folders)} test folders off the source layout "
          f"(exceptions: {', '.join('tests/' + e for e in EXCEPTIONS)})")
    if any(why == "missing" for _, why in folders):
        return 2
    return 1 if bad or folders else 0


if __name__ == "__main__":
    sys.exit(main())
