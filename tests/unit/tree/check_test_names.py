#!/usr/bin/env python3
"""Every CTest test follows the project's naming scheme (tests/README.md):
<kind>_<component>[_<what>], lower case, words joined by '_', where kind is
test (unit and integration), peer, fil, fuzz_replay, kernel, dds or video.
Usage: check_test_names.py CTEST BUILD_DIR. Exit 0 all conform, 1 with the
offending names listed, 2 when ctest can't list the tests."""
import re
import subprocess
import sys

SCHEME = re.compile(r"^(test|peer|fil|fuzz_replay|kernel|dds|video)_[a-z0-9]+(_[a-z0-9]+)*$")
# Names off the scheme kept on purpose (none now; a rename waits here with its reason).
PENDING = set()


def main():
    if len(sys.argv) != 3:
        print(__doc__, file=sys.stderr)
        return 2
    ctest, build = sys.argv[1], sys.argv[2]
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
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
