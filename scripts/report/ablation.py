#!/usr/bin/env python3
"""The ablation table of issue #11 (README): one row per config of configs/ablation/.

For each variant V it reads results/ablation/V_initial.json (`wbmo rollout --set all-sets
--json`: the verdict and F of every initial set) and results/ablation/V/results.json (`wbmo
benchmark --only-sets all`: COBYLA and the CCMA-ES seeds on `all`), and prints a Markdown
table: feasible initial sets, their F, the largest joint-limit torque of the 12 roll-outs,
COBYLA's I and the CCMA-ES's median I (IQR) on `all`.

Usage: scripts/report/ablation.py [results/ablation] > table.md
"""
import json
import statistics
import sys
from pathlib import Path

ROWS = [
    ("today", "earlier model (before #11)"),
    ("waist_z", "+ waist Z only, physical falls"),
    ("directional", "+ directional margins"),
    ("limit_torques", "+ joint-limit torques in F"),
    ("payload_com", "+ box in the CoM"),
    ("hands_pelvis", "+ hands relative to the pelvis"),
    ("home_knee_0.7", "+ home knee -0.7 rad"),
    ("all_changes", "all changes (configs/lift_box.yaml)"),
]


def quartiles(values):
    if len(values) < 2:
        return values[0], values[0], values[0]
    q = statistics.quantiles(values, n=4, method="inclusive")
    return q[0], statistics.median(values), q[2]


def row(folder, name, label):
    initial = json.loads((folder / f"{name}_initial.json").read_text())["sets"]
    feasible = [s for s in initial if s["feasible"]]
    sets = ", ".join(f"{s['set']} {s['cost']:.1f}" for s in feasible) or "none"
    limit = max(initial, key=lambda s: abs(s["max_limit_torque"]["torque"]))
    limit_text = f"{limit['max_limit_torque']['torque']:+.1f} ({limit['max_limit_torque']['joint']})"
    cobyla, ccmaes = "not run", "not run"
    results = folder / name / "results.json"
    if results.exists():
        units = json.loads(results.read_text())["units"]
        c = [u for u in units if u["algorithm"] == "cobyla" and u["set"] == "all"]
        if c:
            cobyla = "/" if c[0]["I"] is None else f"{100 * c[0]['I']:.1f} %"
        e = [u for u in units if u["algorithm"] == "ccmaes" and u["set"] == "all"]
        if e and all(u["I"] is not None for u in e):
            lo, med, hi = quartiles([100 * u["I"] for u in e])
            ccmaes = f"{med:.1f} % ({lo:.1f} - {hi:.1f}), {len(e)} seeds"
        elif e:
            ccmaes = "//"
    return f"| {label} | {len(feasible)} / {len(initial)}: {sets} | {limit_text} | {cobyla} | {ccmaes} |"


def table_lines(folder):
    """The Markdown table, one string per line (also read by scripts/plot/report.py)."""
    lines = ["| model | feasible initial sets: F | largest joint-limit torque, N m (joint) "
             "| COBYLA I on all, K = 500 | CCMA-ES median I (IQR) on all, K = 500 |",
             "|---|---|---|---:|---:|"]
    for name, label in ROWS:
        if (folder / f"{name}_initial.json").exists():
            lines.append(row(folder, name, label))
    return lines


def main():
    folder = Path(sys.argv[1] if len(sys.argv) > 1 else "results/ablation")
    print("\n".join(table_lines(folder)))


if __name__ == "__main__":
    main()
