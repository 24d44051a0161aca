#!/usr/bin/env python3
"""Layering check: the arrows between the project's folders, from the include
lines and the link lines, against the architecture (README.md, "Folders and
what may depend on what").

It configures the project into a scratch build tree with CMake's file API
(codemodel-v2: every target's folder, type, sources, include directories,
dependencies and link line), once for the host build and, when the
arm-none-eabi toolchain is present, once for the firmware's cross build. It
reads no build products, so it checks what the CMake files and the sources
say, whatever has been built.

Arrows checked:
- includes: every #include "..." / <...> that resolves to a file of this
  project (through the including file's folder, then the target's include
  directories), followed through headers, as an edge from the including file's
  folder to the included file's folder;
- links: every target's dependencies (direct and transitive) and every
  library on its link line, as an edge from the target's folder to the
  dependency's folder.

Forbidden:
- common/ -> host/, sim/, firmware/, tests/ (portable code knows no user);
- proto/ -> anything (definitions only);
- the firmware image (firmware/app, firmware/bsp, firmware/fil and whatever
  the cross build compiles) -> host/, sim/, tests/, firmware/posix;
- host/ -> sim/, firmware/, tests/;
- sim/ -> tests/;
- a library -> an executable (a daemon or tool): no library target depends on
  an executable target, and no library source includes a header from a folder
  that only executables compile.
Allowed on purpose: firmware/posix -> host/can. The POSIX port is not the
firmware image but a desktop program that runs the firmware's application;
its board's CAN peripheral is a host CAN port (udp: or socketcan:), so it
links host/can's port library (d6_can_host) and includes its headers. Any
other host folder stays forbidden to it, and the image never sees host/.

usage: check_layering.py SOURCE_DIR SCRATCH_DIR [ARM_TOOLCHAIN_FILE|-]
Exit 0 when no forbidden arrow is found, 1 otherwise (each one printed);
77 (skipped) when the host build holds but there is no cross toolchain to
check the firmware image with.
"""
import glob
import json
import os
import re
import shutil
import subprocess
import sys

INCLUDE_RE = re.compile(r'^\s*#\s*include\s*([<"])([^>"]+)[>"]', re.M)
ALLOWED = {("firmware/posix", "host/can"):
           "the POSIX port's CAN peripheral is a host CAN port (d6_can_host)"}


def configure(src, build, extra):
    shutil.rmtree(build, ignore_errors=True)
    q = os.path.join(build, ".cmake", "api", "v1", "query")
    os.makedirs(q)
    open(os.path.join(q, "codemodel-v2"), "w").close()
    cmd = ["cmake", "-S", src, "-B", build, "-G", "Ninja", "-DD6_BIN_DIR=" + os.path.join(build, "bin")] + extra
    p = subprocess.run(cmd, capture_output=True, text=True, timeout=300)
    if p.returncode != 0:
        raise SystemExit(f"FAIL: cmake configure of {src} failed:\n{p.stdout[-2000:]}\n{p.stderr[-2000:]}")
    reply = os.path.join(build, ".cmake", "api", "v1", "reply")
    index = glob.glob(os.path.join(reply, "codemodel-v2-*.json"))
    if not index:
        raise SystemExit(f"FAIL: no CMake code model in {reply}")
    cm = json.load(open(index[0]))
    targets = []
    for ref in cm["configurations"][0]["targets"]:
        targets.append(json.load(open(os.path.join(reply, ref["jsonFile"]))))
    return cm["paths"]["source"], targets


class Layers:
    def __init__(self, root, builds):
        self.root = os.path.realpath(root)
        self.builds = [os.path.realpath(b) for b in builds]

    def folder(self, path):
        """The project folder a file belongs to (two levels: host/can,
        firmware/posix, common/d6fix ...), generated files to the folder of
        their module; None outside the project (system headers)."""
        p = os.path.realpath(path)
        for b in self.builds:
            if p.startswith(b + os.sep):
                rel = os.path.relpath(p, b).split(os.sep)
                if "generated" in rel:  # <build>/generated/<module>/file
                    i = rel.index("generated")
                    mod = rel[i + 1] if i + 1 < len(rel) - 1 else ""
                    return "common/" + mod if os.path.isdir(os.path.join(self.root, "common", mod)) else "proto"
                return "build"
        if not p.startswith(self.root + os.sep):
            return None
        rel = os.path.relpath(p, self.root).split(os.sep)
        return "/".join(rel[:2]) if len(rel) > 2 else rel[0]


def top(folder):
    return folder.split("/")[0]


def image_folder(f):
    return f in ("firmware/app", "firmware/bsp", "firmware/fil")


def forbidden(a, b, image=False):
    """Why the arrow a -> b is forbidden, or None."""
    if a is None or b is None or a == b or b == "build":
        return None
    ta, tb = top(a), top(b)
    if (a, b) in ALLOWED and not image:
        return None
    if image or image_folder(a):
        if tb in ("host", "sim", "tests") or b == "firmware/posix":
            return "the firmware image may use only common/ and firmware/ (not the POSIX port)"
    if ta == "common" and tb in ("host", "sim", "firmware", "tests"):
        return "common/ is portable and knows none of its users"
    if ta == "proto" and tb != "proto":
        return "proto/ holds definitions only"
    if ta == "host" and tb in ("sim", "firmware", "tests"):
        return "host/ may use common/ and proto/ only"
    if a == "firmware/posix" and tb in ("host", "sim", "tests"):
        return "the POSIX port may use host/can (its CAN peripheral) and nothing else of host/"
    if ta == "sim" and tb == "tests":
        return "sim/ may not use tests/"
    return None


def resolve(name, angle, including, incdirs):
    cands = ([] if angle else [os.path.dirname(including)]) + incdirs
    for d in cands:
        p = os.path.join(d, name)
        if os.path.isfile(p):
            return os.path.realpath(p)
    return None


def include_edges(root, targets, layers, out):
    """(including file, included file, target) for every project include;
    root: the CMake project's source folder (relative paths start there)."""
    edges = set()
    for t in targets:
        for cg in t.get("compileGroups", []):
            incdirs = [i["path"] if os.path.isabs(i["path"]) else os.path.join(root, i["path"])
                       for i in cg.get("includes", [])]
            todo = [t["sources"][i]["path"] for i in cg["sourceIndexes"]]
            todo = [p if os.path.isabs(p) else os.path.join(root, p) for p in todo]
            seen = set()
            while todo:
                f = os.path.realpath(todo.pop())
                if f in seen:
                    continue
                if not os.path.isfile(f):
                    if layers.folder(f) != "build" and not any(f.startswith(b + os.sep) for b in layers.builds):
                        out.append(f"FAIL {t['name']}: source {f} does not exist")
                    continue
                seen.add(f)
                with open(f, errors="replace") as fh:
                    text = fh.read()
                for m in INCLUDE_RE.finditer(text):
                    r = resolve(m.group(2), m.group(1) == "<", f, incdirs)
                    if r and layers.folder(r) is not None:
                        edges.add((f, r, t["name"]))
                        todo.append(r)
    return edges


def lib_folder(word, root, layers):
    """The project folder of a library on a link line: a path in the build
    tree mirrors its source folder; system libraries have none."""
    build = layers.builds[0]
    p = os.path.realpath(word if os.path.isabs(word) else os.path.join(build, word))
    if p.startswith(build + os.sep):
        return layers.folder(os.path.join(root, os.path.relpath(p, build)))
    return layers.folder(p)


def check(src, targets, layers, image, out):
    """src: the CMake project's source folder (the repository, or firmware/
    for the cross build); folders are named from the repository (layers)."""
    root = os.path.realpath(src)
    n_out = len(out)
    bad = 0
    by_id = {t["id"]: t for t in targets}
    tfolder = {t["id"]: layers.folder(os.path.join(root, t["paths"]["source"], "x")) for t in targets}
    # Folders compiled only by executables (their sources, not headers they include).
    lib_types = ("STATIC_LIBRARY", "SHARED_LIBRARY", "MODULE_LIBRARY", "OBJECT_LIBRARY", "INTERFACE_LIBRARY")
    exe_dirs, lib_dirs = set(), set()
    for t in targets:
        for s in t.get("sources", []):
            p = s["path"] if os.path.isabs(s["path"]) else os.path.join(root, s["path"])
            (lib_dirs if t["type"] in lib_types else exe_dirs if t["type"] == "EXECUTABLE" else set()).add(
                os.path.dirname(os.path.realpath(p)))
    exe_only = exe_dirs - lib_dirs
    # Include arrows.
    for f, r, tname in sorted(include_edges(root, targets, layers, out)):
        a, b = layers.folder(f), layers.folder(r)
        t = next(x for x in targets if x["name"] == tname)
        why = forbidden(a, b, image and t["name"] in image)
        if why:
            out.append(f"FAIL include {os.path.relpath(f, layers.root)} -> {os.path.relpath(r, layers.root)} "
                       f"({a} -> {b}; target {tname}): {why}")
            bad += 1
        if t["type"] in lib_types and os.path.dirname(r) in exe_only and os.path.dirname(r) != os.path.dirname(f):
            out.append(f"FAIL include {os.path.relpath(f, layers.root)} -> {os.path.relpath(r, layers.root)} (library {tname}): "
                       f"a library may not use a header that only executables compile")
            bad += 1
    # Link arrows.
    for t in targets:
        if t["type"] == "UTILITY":
            continue
        a = tfolder[t["id"]]
        for d in t.get("dependencies", []):
            dep = by_id.get(d["id"])
            if dep is None or dep["type"] == "UTILITY":
                continue
            b = tfolder[d["id"]]
            why = forbidden(a, b, image and t["name"] in image)
            if why:
                out.append(f"FAIL link {t['name']} ({a}) -> {dep['name']} ({b}): {why}")
                bad += 1
            if t["type"] in lib_types and dep["type"] == "EXECUTABLE":
                out.append(f"FAIL link library {t['name']} -> executable {dep['name']}: a library never depends on a daemon or tool")
                bad += 1
        for frag in t.get("link", {}).get("commandFragments", []):
            if frag.get("role") != "libraries":
                continue
            for word in frag["fragment"].split():
                if word.startswith("-"):
                    continue
                b = lib_folder(word, root, layers)
                why = forbidden(a, b, image and t["name"] in image)
                if why:
                    out.append(f"FAIL link line of {t['name']} ({a}): {word} ({b}): {why}")
                    bad += 1
    return bad + sum(1 for line in out[n_out:] if "does not exist" in line)


def main():
    if len(sys.argv) < 3:
        print(__doc__)
        return 2
    src, scratch = sys.argv[1], sys.argv[2]
    toolchain = sys.argv[3] if len(sys.argv) > 3 and sys.argv[3] != "-" else None
    out = []
    host_build = os.path.join(scratch, "host")
    root, targets = configure(src, host_build, ["-DCMAKE_BUILD_TYPE=RelWithDebInfo"])
    layers = Layers(root, [host_build])
    bad = check(root, targets, layers, None, out)
    n_host = len(targets)
    msg_fw = "firmware image: not checked (no arm-none-eabi toolchain)"
    if toolchain:
        fw_build = os.path.join(scratch, "firmware")
        fw_root, fw_targets = configure(os.path.join(root, "firmware"), fw_build,
                                        ["-DCMAKE_TOOLCHAIN_FILE=" + toolchain, "-DCMAKE_BUILD_TYPE=Release"])
        layers_fw = Layers(root, [fw_build])
        image = {t["name"] for t in fw_targets if t["type"] == "EXECUTABLE"}
        bad += check(fw_root, fw_targets, layers_fw, image, out)
        msg_fw = f"firmware image: {len(fw_targets)} targets ({', '.join(sorted(image))})"
    for line in out:
        print(line)
    print(f"{'ok  ' if bad == 0 else 'FAIL'} layering: host build {n_host} targets; {msg_fw}; "
          f"{bad} forbidden arrow(s); allowed on purpose: "
          + "; ".join(f"{a} -> {b} ({why})" for (a, b), why in ALLOWED.items()))
    shutil.rmtree(scratch, ignore_errors=True)
    if bad:
        return 1
    if not toolchain:
        print("SKIP: the host build's arrows hold, but the firmware image's were not checked "
              "(no arm-none-eabi toolchain)")
        return 77
    return 0


if __name__ == "__main__":
    sys.exit(main())
