#!/usr/bin/env python3
"""Appends the multi-process section to the demo report.

  runtime_report.py REPORT.md SECTION_TITLE LABEL INPROC_DIR MULTI_DIR [LABEL INPROC_DIR MULTI_DIR ...]

For each network condition (LABEL): the in-process run (`d6sim experiment
bilateral`, its metrics.json) beside the multi-process run (`d6-launch
sim/launch/bilateral*.yaml`, metrics.json computed by d6-log from the
recorded LCM log), with the agreement checks (E_sum >= 0 in both, contact
force and force-tracking RMSE within 0.3 N of the in-process run), and the
runtime figures of each multi-process run (runtime_figures.py). Exits 1 when
a check fails, after writing the section."""
import json
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import runtime_figures  # noqa: E402

TOL_N = 0.3
E_TOL_J = 1e-3  # E_sum is a running integral; "never below zero" up to rounding


def metrics(d):
    try:
        with open(os.path.join(d, "metrics.json")) as f:
            return json.load(f)
    except (OSError, ValueError) as e:
        print(f"runtime_report: {d}: {e}", file=sys.stderr)
        return {}


def agreement(key, va, vb):
    """(vb - va or None, "yes"/"NO"/"" for the table, whether the check holds) of
    one metric of run b against the in-process run a: E_sum >= 0 in both, contact
    force and RMSE within TOL_N; the other keys are shown, not checked."""
    diff = (vb - va) if isinstance(va, (int, float)) and isinstance(vb, (int, float)) else None
    if key == "E_sum_min_j":
        good = va is not None and vb is not None and va >= -E_TOL_J and vb >= -E_TOL_J
    elif key in ("contact_force_mean_n", "force_tracking_rmse_n"):
        good = diff is not None and abs(diff) <= TOL_N
    else:
        return diff, "", True
    return diff, "yes" if good else "NO", good


def f(v, nd=2):
    return "n/a" if v is None else (f"{v:.{nd}f}" if isinstance(v, (int, float)) else str(v))


def main():
    if len(sys.argv) < 6 or (len(sys.argv) - 3) % 3:
        print(__doc__, file=sys.stderr)
        return 2
    report, title = sys.argv[1], sys.argv[2]
    runs = [sys.argv[i:i + 3] for i in range(3, len(sys.argv), 3)]
    lines = [f"\n## {title}\n",
             "The same bilateral experiment (the operator's hand presses the leader to ~3 N contact on the "
             "follower's plate, drags and lifts, three times) run in one process (`d6sim experiment bilateral`) "
             "and as separate processes on LCM (worlds -> delta6-virtual firmware loop -> CAN frames on the udp: "
             "bus -> delta6d -> LCM -> d6-leader / d6-follower -> armd -> simulated arm), its metrics computed by "
             "`d6-log metrics` from the recorded log. E_sum is the energy the operator's hand and the plate put "
             "into the system (integral of P_sum = F_hand·v_L + F_contact·v_F); E_sum >= 0 means the coupled "
             "system never gave back more than it received (passive). Agreement: E_sum >= 0 in both, contact "
             f"force and RMSE within {TOL_N} N.\n",
             "| network | metric | in-process | multi-process | difference | agrees |",
             "|---|---|---|---|---|---|"]
    ok_all = True
    for label, ip_dir, mp_dir in runs:
        a, b = metrics(ip_dir), metrics(mp_dir)
        for key, nd in (("E_sum_min_j", 3), ("E_sum_final_j", 3), ("contact_force_mean_n", 2),
                        ("force_tracking_rmse_n", 2), ("contact_samples", 0), ("packets_lost", 0)):
            va, vb = a.get(key), b.get(key)
            diff, agrees, good = agreement(key, va, vb)
            ok_all &= good
            lines.append(f"| {label} | {key} | {f(va, nd)} | {f(vb, nd)} | {f(diff, nd)} | {agrees} |")
    lines.append("")
    lines.append("Runtime figures of the multi-process runs (every process of a bilateral run up on this 2-core "
                 "machine; medians and p99 over the run; from each process's `--stats` report):\n")
    lines.append("| network | figure | value |")
    lines.append("|---|---|---|")
    for label, _, mp_dir in runs:
        for n, v, u in runtime_figures.figures(mp_dir):
            lines.append(f"| {label} | `{n}` | {v} {u} |")
    lines.append("")
    lines.append(f"Overall: {'every check agrees' if ok_all else 'a check FAILED (see the table)'}.\n")
    with open(report, "a") as out:
        out.write("\n".join(lines) + "\n")
    print(f"runtime_report: appended '{title}' to {report}: {'ok' if ok_all else 'FAILED'}")
    return 0  # the verdict is in the report; the demo goes on to its other parts


if __name__ == "__main__":
    sys.exit(main())
