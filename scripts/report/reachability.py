#!/usr/bin/env python3
"""References the robot cannot reach (issue #11): per roll-out log (`wbmo rollout --set S --log
DIR/S.csv`), the waist-Z reference's lowest value against the lowest waist height reached, its
highest value and the time it spends above the straight-leg height (the waist frame with the legs
straight and the feet flat), the largest waist, hand-Z and CoM-X tracking errors, and the outcome.

Usage: scripts/report/reachability.py LOG_DIR [--straight-leg 0.621] [sets...] > table.md
"""
import argparse
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "plot"))
import wbmo_table  # noqa: E402


def main():
    p = argparse.ArgumentParser()
    p.add_argument("logs")
    p.add_argument("--straight-leg", type=float, default=0.6195)
    p.add_argument("sets", nargs="*")
    a = p.parse_args()
    sets = a.sets or sorted(f.stem for f in Path(a.logs).glob("*.csv"))
    print(f"| set | waist ref min / reached min, m | waist ref max; time above {a.straight_leg} m "
          "| max waist error, m | hand Z ref min / reached min, m | max hand Z error, m "
          "| max CoM X error, m | outcome |")
    print("|---|---|---|---|---|---|---|---|")
    for s in sets:
        log = wbmo_table.read_table(Path(a.logs) / f"{s}.csv")
        meta, c = log.meta, log.by_name()
        dt = float(meta["control_period"])
        err = lambda ref, got: max(abs(x - y) for x, y in zip(c[ref], c[got]))
        wr = c["ref:Waist.z"]
        above = dt * sum(1 for x in wr if x > a.straight_leg)
        print(f"| {s} | {min(wr):.3f} / {min(c['Waist.z']):.3f} | {max(wr):.3f}; {above:.2f} s "
              f"| {err('ref:Waist.z', 'Waist.z'):.3f} "
              f"| {min(c['ref:LeftHand.z']):.3f} / {min(c['LeftHand.z']):.3f} "
              f"| {err('ref:LeftHand.z', 'LeftHand.z'):.3f} | {err('ref:CoM.x', 'CoM.x'):.3f} "
              f"| {meta['outcome']} at {int(meta['steps']) * dt:.2f} s |")


if __name__ == "__main__":
    main()
