#!/usr/bin/env python3
"""Appends the DDS section to the demo report: the bilateral experiment with
the teleop leg over DDS through the secured d6-server, beside the in-process
and the LCM-only multi-process runs.

  dds_report.py REPORT.md LABEL INPROC_DIR LCM_DIR DDS_DIR [LABEL INPROC_DIR LCM_DIR DDS_DIR ...]

Each *_DIR holds a metrics.json (d6sim experiment bilateral, or d6-log
metrics of a d6-launch run); an LCM_DIR without one is shown as n/a. The
agreement checks are those of runtime_report.py, DDS against in-process:
E_sum >= 0, contact force and force-tracking RMSE within 0.3 N. The DDS
run's server relay counts come from its session log summary
(DDS_DIR/relay.json, written by scripts/demo.d/65-dds), and its runtime
figures from runtime_figures.py. The verdict is in the report (exit 0)."""
import json
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import runtime_figures  # noqa: E402
from runtime_report import TOL_N, agreement, f, metrics  # noqa: E402


def video_lines(report, runs):
    """The camera relay of each DDS run: d6-camera (synthetic scene with its pixel
    timecode) -> d6-server -> d6-view --headless; latency read from the pixels shown."""
    out = ["### Video: the follower's camera on the leader's side\n",
           "`d6-camera` (the synthetic scene, 640x480 JPEG at 30 Hz, with its pixel timecode) on the follower's "
           "side, relayed by the server in the same session, shown by `d6-view --headless` on the leader's side. "
           "Glass-to-glass latency is read from the timecode in the pixels shown against the clock right after "
           "showing (one machine, one clock); the network emulation applies to the video too.\n",
           "| network | frames captured / shown | latency p50 / p99 | bandwidth | encode / decode p50 |",
           "|---|---|---|---|---|"]
    shots = []
    for label, _, _, dds_dir in runs:
        vd = os.path.join(dds_dir, "video")
        try:
            with open(os.path.join(vd, "view.json")) as fh:
                v = json.load(fh)
            with open(os.path.join(vd, "camera.json")) as fh:
                c = json.load(fh)
        except (OSError, ValueError):
            out.append(f"| {label} | n/a | n/a | n/a | n/a |")
            continue
        out.append(f"| {label} | {c.get('captured', 'n/a')} / {v.get('shown', 'n/a')} | "
                   f"{f(v.get('latency_ms_p50'), 1)} / {f(v.get('latency_ms_p99'), 1)} ms | "
                   f"{f(v.get('kbit_per_s'), 0)} kbit/s | {f(c.get('encode_ms_p50'))} / {f(v.get('decode_ms_p50'))} ms |")
        png = os.path.join(vd, "shown.png")
        if os.path.exists(png):
            shots.append((label, os.path.relpath(png, os.path.dirname(os.path.abspath(report)))))
    out.append("")
    for label, rel in shots:
        out.append(f"The last frame `d6-view` showed, {label}: the image with its band (contact force from the "
                   f"feedback stream, network profile, latency):\n\n![{label}]({rel})\n")
    return out


def main():
    if len(sys.argv) < 6 or (len(sys.argv) - 2) % 4:
        print(__doc__, file=sys.stderr)
        return 2
    report = sys.argv[1]
    runs = [sys.argv[i:i + 4] for i in range(2, len(sys.argv), 4)]
    lines = ["\n## Teleop over DDS through the secured server: against the in-process and LCM runs\n",
             "The same bilateral experiment with every process of both sides up, the teleop leg going over "
             "Cyclone DDS through `d6-server` with DDS Security on (`sim/launch/bilateral-dds.yaml`): the "
             "network is emulated by the server (Table I profile per direction), not by the nodes. Metrics by "
             "`d6-log metrics` from the recorded LCM log. Agreement (DDS against in-process): E_sum >= 0, contact "
             f"force and RMSE within {TOL_N} N.\n",
             "| network | metric | in-process | LCM | DDS | DDS − in-process | agrees |",
             "|---|---|---|---|---|---|---|"]
    ok_all = True
    for label, ip_dir, lcm_dir, dds_dir in runs:
        a, l, d = metrics(ip_dir), metrics(lcm_dir) if os.path.isdir(lcm_dir) else {}, metrics(dds_dir)
        for key, nd in (("E_sum_min_j", 3), ("E_sum_final_j", 3), ("contact_force_mean_n", 2),
                        ("force_tracking_rmse_n", 2), ("contact_samples", 0)):
            va, vl, vd = a.get(key), l.get(key), d.get(key)
            diff, agrees, good = agreement(key, va, vd)
            ok_all &= good
            lines.append(f"| {label} | {key} | {f(va, nd)} | {f(vl, nd)} | {f(vd, nd)} | {f(diff, nd)} | {agrees} |")
    lines.append("")
    lines.append("What the server relayed in each DDS run (its session log `sessions/s1.lcmlog`, one "
                 "`SERVER_RELAY` record per message received, by direction and outcome):\n")
    lines.append("| network | direction | forwarded | lost (emulation) | dropped (invalid, late, stale, unpaired, no peer) |")
    lines.append("|---|---|---|---|---|")
    for label, _, _, dds_dir in runs:
        try:
            with open(os.path.join(dds_dir, "relay.json")) as fh:
                rel = json.load(fh)
        except (OSError, ValueError):
            rel = {}
        for direction in ("setpoint", "feedback"):
            r = rel.get(direction, {})
            lines.append(f"| {label} | {direction} | {r.get('forwarded', 'n/a')} | {r.get('lost', 'n/a')} | "
                         f"{r.get('dropped', 'n/a')} |")
    lines.append("")
    lines.append("Runtime figures of the DDS runs (from each process's `--stats` report):\n")
    lines.append("| network | figure | value |")
    lines.append("|---|---|---|")
    for label, _, _, dds_dir in runs:
        for n, v, u in runtime_figures.figures(dds_dir):
            lines.append(f"| {label} | `{n}` | {v} {u} |")
    lines.append("")
    lines += video_lines(report, runs)
    lines.append(f"Overall: {'every check agrees' if ok_all else 'a check FAILED (see the table)'}.\n")
    with open(report, "a") as out:
        out.write("\n".join(lines) + "\n")
    print(f"dds_report: appended the DDS section to {report}: {'ok' if ok_all else 'FAILED'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
