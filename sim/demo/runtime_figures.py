#!/usr/bin/env python3
"""The runtime figures of one multi-process run, from the processes' run
reports (`--stats DIR/stats/NAME.json`, host/runtime/report.hpp).

  runtime_figures.py RUN_DIR            prints `runtime_<name>: value unit` lines
  runtime_figures.py RUN_DIR --json     prints them as one JSON object
  runtime_figures.py RUN_DIR --baseline BASE_DIR
                                        also each process's CPU in BASE_DIR (the
                                        same run on one LCM port, lanes=off) as
                                        runtime_cpu_pct_<p>_one_port and the ratio
                                        runtime_cpu_lanes_over_one_port_<p>

Figures (medians and p99 over the whole run, every process of the run up):
sensor sample -> node latency (delta6d's receive stamp to the node's receive),
sample -> arm command latency (to the command's publish), loop wake jitter
p99 of armd (f_c) and the nodes (150 Hz) with deadline misses per minute, and
CPU per process as a share of one core."""
import glob
import json
import os
import sys


def load(run):
    out = {}
    for p in sorted(glob.glob(os.path.join(run, "stats", "*.json"))):
        try:
            with open(p) as f:
                j = json.load(f)
        except (OSError, ValueError) as e:
            print(f"runtime_figures: {p}: {e}", file=sys.stderr)
            continue
        out[os.path.splitext(os.path.basename(p))[0]] = j
    return out


def figures(run):
    st = load(run)
    fig = []

    def add(name, value, unit):
        if value is not None:
            fig.append((name, value, unit))

    def worst(key, field, names):
        vals = [st[n][key][field] for n in names if n in st and key in st[n] and st[n][key].get("count", 0) > 0]
        return max(vals) if vals else None

    nodes = [n for n in st if n.endswith("leader") or n.endswith("follower")]
    nodes = [n for n in nodes if not n.startswith("world")]
    armds = [n for n in st if n.startswith("armd")]
    for n in sorted(nodes):
        tag = n.replace("-", "_")
        for key in ("sample_to_node", "sample_to_command"):
            if key in st[n]:
                add(f"runtime_{key}_p50_us_{tag}", round(st[n][key]["p50_us"], 1), "us")
                add(f"runtime_{key}_p99_us_{tag}", round(st[n][key]["p99_us"], 1), "us")
    add("runtime_sample_to_node_p99_us", worst("sample_to_node", "p99_us", nodes), "us")
    add("runtime_sample_to_command_p99_us", worst("sample_to_command", "p99_us", nodes), "us")
    for group, names in (("armd", armds), ("node", nodes)):
        add(f"runtime_{group}_jitter_p50_us", worst("loop_jitter", "p50_us", names), "us")
        add(f"runtime_{group}_jitter_p99_us", worst("loop_jitter", "p99_us", names), "us")
        misses = [60.0 * st[n].get("deadline_misses", 0) / st[n]["wall_s"] for n in names
                  if n in st and st[n].get("wall_s", 0) > 0]
        if misses:
            add(f"runtime_{group}_deadline_misses_per_min", round(max(misses), 2), "1/min")
    for n in sorted(st):
        add(f"runtime_cpu_pct_{n.replace('-', '_').replace('.', '_')}", round(st[n].get("cpu_pct_of_core", 0.0), 2),
            "%")
    return fig


def main():
    if len(sys.argv) < 2:
        print(__doc__, file=sys.stderr)
        return 2
    fig = figures(sys.argv[1])
    if not fig:
        print(f"runtime_figures: no run reports in {sys.argv[1]}/stats", file=sys.stderr)
        return 1
    args = sys.argv[2:]
    if "--baseline" in args:
        i = args.index("--baseline")
        if i + 1 >= len(args):
            print("runtime_figures: --baseline needs a run directory", file=sys.stderr)
            return 2
        base = {n: v for n, v, _ in figures(args[i + 1]) if n.startswith("runtime_cpu_pct_")}
        if not base:
            print(f"runtime_figures: no run reports in {args[i + 1]}/stats", file=sys.stderr)
            return 1
        mine = {n: v for n, v, _ in fig}
        for n, v in sorted(base.items()):
            fig.append((f"{n}_one_port", v, "%"))
            if n in mine and v > 0:
                p = n[len("runtime_cpu_pct_"):]
                fig.append((f"runtime_cpu_lanes_over_one_port_{p}", round(mine[n] / v, 2), "x"))
    if "--json" in args:
        print(json.dumps({n: v for n, v, _ in fig}, indent=2))
    else:
        for n, v, u in fig:
            print(f"{n}: {v} {u}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
