#!/usr/bin/env python3
"""The BO comparison of issue #15 (README): BO at K = 100 against COBYLA at K = 100 and K = 500.

Reads the unit files of two campaign folders made with the same roll-outs (same physics, same
task): REFERENCE (the paper's algorithms, e.g. results/full) and BO (e.g. results/bo, the `bo`
units). For every set it prints F_initial, COBYLA's best feasible F after 100 and after 500
roll-outs (its history), the CCMA-ES's median F* at K = 500, BO's median F* (IQR) over its
seeds at K = 100, BO's median unsafe roll-outs, and whether BO's median reaches COBYLA's
K = 500 value. Below the table: the medians of I over the feasible starts.

Usage: scripts/report/bo_comparison.py results/full results/bo > table.md
"""
import json
import statistics
import sys
from pathlib import Path


def quartiles(values):
    if len(values) < 2:
        return values[0], values[0], values[0]
    q = statistics.quantiles(values, n=4, method="inclusive")
    return q[0], statistics.median(values), q[2]


def units(folder, algorithm):
    """{set: [unit record, ...]} of one algorithm."""
    out = {}
    for f in sorted(Path(folder, "units").glob(f"*/{algorithm}/*.json")):
        d = json.loads(f.read_text())
        out.setdefault(d["set"], []).append(d)
    return out


def best_after(unit, k):
    """Best feasible f among the first k evaluations, None if none is feasible."""
    h = unit["history"]
    fs = [f for f, ok in zip(h["f"][:k], h["feasible"][:k]) if ok]
    return min(fs) if fs else None


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    reference, bo_folder = sys.argv[1], sys.argv[2]
    cobyla = units(reference, "cobyla")
    ccmaes = units(reference, "ccmaes")
    bo = units(bo_folder, "bo")
    if not bo:
        sys.exit(f"{bo_folder}: no bo units")
    sets = [s for s in json.loads(Path(bo_folder, "campaign.json").read_text())["sets"] if s in bo]
    print("| set | F initial | COBYLA F*, K = 100 | COBYLA F*, K = 500 | CCMA-ES median F*, K = 500 "
          "| BO median F* (IQR), K = 100 | BO unsafe, median | BO median <= COBYLA K = 500 |")
    print("|---|---:|---:|---:|---:|---:|---:|:---:|")
    i_bo, i_c100, i_c500, reached, feasible_sets = [], [], [], 0, 0
    fmt = lambda v: "none" if v is None else f"{v:.2f}"
    for s in sets:
        runs = bo[s]
        start_ok = runs[0]["feasible_start"]
        f0 = runs[0]["F_initial"]
        c = cobyla.get(s, [None])[0]
        c100 = best_after(c, 100) if c else None
        c500 = best_after(c, 500) if c else None
        cm = [u["F_star"] for u in ccmaes.get(s, []) if u["feasible_end"]]
        stars = [u["F_star"] for u in runs if u["feasible_end"]]
        unsafe = statistics.median(u["infeasible_evaluations"] for u in runs)
        if stars:
            q1, med, q3 = quartiles(stars)
            bo_text = f"{med:.2f} ({q1:.2f} - {q3:.2f})"
        else:
            med, bo_text = None, "none"
        ok = med is not None and c500 is not None and med <= c500
        if start_ok:
            feasible_sets += 1
            reached += ok
            i_bo.append(1 - med / f0)
            i_c100.append(1 - c100 / f0)
            i_c500.append(1 - c500 / f0)
        cm_text = f"{statistics.median(cm):.2f}" if cm and start_ok else "//"
        print(f"| {s} | {f'{f0:.2f}' if start_ok else '/'} | {fmt(c100)} | {fmt(c500)} | {cm_text} "
              f"| {bo_text} | {unsafe:g} of {runs[0]['budget']} | {'yes' if ok else 'no'} |")
    print()
    print(f"Over the {feasible_sets} feasible starts: median I of BO (median of its seeds) at "
          f"K = 100 {100 * statistics.median(i_bo):.1f} %, COBYLA at K = 100 "
          f"{100 * statistics.median(i_c100):.1f} %, COBYLA at K = 500 "
          f"{100 * statistics.median(i_c500):.1f} %; BO's median reaches COBYLA's K = 500 F* on "
          f"{reached} of {feasible_sets}.")


if __name__ == "__main__":
    main()
