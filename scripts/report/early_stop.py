#!/usr/bin/env python3
"""What stopping infeasible roll-outs early saves, measured on a finished campaign (issue #15).

It replays a seeded sample of the roll-outs a campaign made (the weights of its units'
histories) twice with the Python module: to the end (what COBYLA and AGS get, and what the
campaign recorded) and with early_stop=True (what the CMA-ES now gets for its offspring: the
roll-out ends one tick after a standing margin is > 0). Per algorithm it prints the roll-outs
sampled, how many are infeasible, the simulated seconds of both replays and the saving, and
checks that
  * the replay to the end gives the recorded F and margins bit for bit (same physics, same
    build of the physics; a different one is reported, not hidden),
  * the early-stopped replay gives the same verdict for every roll-out, and the same F and
    margins for every feasible one;
and counts the infeasible roll-outs whose violated constraints (the set the CMA-ES updates)
are the same both ways: a stopped roll-out reports grasp and return from the ticks it ran, as
a fall does, so a constraint it would have met later can count as violated.
The saving of the whole campaign is estimated per algorithm as (its roll-outs in the campaign)
x (mean simulated seconds saved per sampled roll-out).

Usage:
  PYTHONPATH=build/release/python /usr/bin/python3 scripts/report/early_stop.py \
      results/full --config configs/lift_box.yaml [--sample 150] [--seed 1]
"""
import argparse
import json
import random
import sys
from collections import defaultdict
from pathlib import Path

import wbmo

# The optimizers that evaluate with early stop (optim::BudgetedEvaluator::Detail::kVerdict).
VERDICT_ONLY = {"ccmaes"}


def violated(evaluation):
    return [g > 0 for g in evaluation["margins"]]


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("results", type=Path, help="a campaign folder (units/<set>/<algorithm>/)")
    ap.add_argument("--config", required=True, help="the campaign's experiment config")
    ap.add_argument("--sample", type=int, default=150, help="roll-outs per algorithm")
    ap.add_argument("--seed", type=int, default=1)
    args = ap.parse_args()

    # Every (set, weights, recorded f, g, feasible) of the campaign, per algorithm.
    points = defaultdict(list)
    for unit in sorted((args.results / "units").glob("*/*/*.json")):
        d = json.loads(unit.read_text())
        h = d["history"]
        for x, f, g, ok in zip(h["x"], h["f"], h["g"], h["feasible"]):
            points[d["algorithm"]].append((d["set"], x, f, g, ok))
    if not points:
        sys.exit(f"{args.results}: no unit files under units/")

    base = wbmo.LiftBox(args.config)
    tasks = {}
    rng = random.Random(args.seed)
    print("| algorithm | roll-outs in the campaign | sampled | infeasible | sim s to the end "
          "| sim s early-stopped | saved | same verdicts | same violated set (infeasible) "
          "| recorded F and margins reproduced |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    total_saved = 0.0
    total_full = 0.0
    used_saved = 0.0
    for algo in sorted(points):
        pts = points[algo]
        sample = rng.sample(pts, min(args.sample, len(pts)))
        full = stopped = 0.0
        infeasible = same_verdict = same_violated = reproduced = 0
        for s, x, f, g, ok in sample:
            task = tasks.setdefault(s, base.with_set(s))
            a = task.evaluate(x, log=False)
            b = task.evaluate(x, log=False, early_stop=True)
            full += a["sim_seconds"]
            stopped += b["sim_seconds"]
            infeasible += not a["feasible"]
            same = a["feasible"] == b["feasible"]
            if a["feasible"]:
                same = same and a["F"] == b["F"] and list(a["margins"]) == list(b["margins"])
            same_verdict += same
            if not a["feasible"]:
                same_violated += violated(a) == violated(b)
            recorded_g = [float("inf") if v is None else v for v in g]
            reproduced += a["F"] == f and list(a["margins"]) == recorded_g and a["feasible"] == ok
        n = len(sample)
        saved = (full - stopped) / n  # s per roll-out
        total_saved += saved * len(pts)
        total_full += full / n * len(pts)
        if algo in VERDICT_ONLY:
            used_saved += saved * len(pts)
        print(f"| {algo} | {len(pts)} | {n} | {infeasible} | {full:.1f} | {stopped:.1f} | "
              f"{100 * (full - stopped) / full:.1f} % | {same_verdict}/{n} | {same_violated}/{infeasible} "
              f"| {reproduced}/{n} |")
    print()
    print(f"Estimated over the campaign's {total_full:.0f} simulated seconds: the early stop of the "
          f"algorithms that use it ({', '.join(sorted(VERDICT_ONLY))}) saves {used_saved:.0f} s "
          f"({100 * used_saved / total_full:.1f} %); were every roll-out early-stopped, "
          f"{total_saved:.0f} s ({100 * total_saved / total_full:.1f} %).")


if __name__ == "__main__":
    main()
