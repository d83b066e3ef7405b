#!/usr/bin/env python3
"""scipy's COBYLA on the lift-box task through wbmo.LiftBox.evaluate: an independent check of
our problem and of our COBYLA (NLopt's, driven by src/wbmo/optim/nlopt_optimizer.cc).

The problem is the one `wbmo optimize --config configs/lift_box.yaml --set SET --algorithm
cobyla --budget K` solves (src/wbmo/bench/lift_box_problem.h):
  minimize F(x) (Eq. 13)  subject to  margins(x) <= 0 (each margin its own constraint)
  and lower <= x <= upper (Eq. 14: waist_z weights in [0, 1], com_x weights in [-0.5, 0.5]),
  from the set's ProMP mean weights clipped to the bounds (LiftBox.start).
The same rules as our ledger (src/wbmo/optim/optimizer.h): the start is evaluation 1; at most K
roll-outs; a point is feasible when every margin is <= 0 (no tolerance); F* is the least F over
the feasible roll-outs; I = 1 - F* / F_initial (Eq. 18).

scipy 1.10's COBYLA (Powell's Fortran) takes no bounds: they become 2n linear constraints, as
NLopt's COBYLA treats them; the margins are constraints c = -g >= 0. COBYLA's one initial step
rhobeg becomes one step per variable by scaling, x = x0 + step * u, rhobeg = 1 in u: with
--step nlopt (default) the steps are NLopt's own default initial steps at x0 (read from libnlopt
with nlopt_get_initial_step: what our COBYLA uses without --initial-step), with --step S they
are S times the bound ranges (our --initial-step S). A point outside the bounds (COBYLA may step
over a linear constraint) is clipped before the roll-out, as NLopt keeps its points inside them.

  PYTHONPATH=build/release/python python3 examples/scipy_cobyla.py --set all --budget 100
"""
import argparse
import ctypes
import ctypes.util
import json
import os
import sys
import time

import numpy as np
from scipy.optimize import minimize

import wbmo

SOURCE_DIR = os.path.abspath(os.path.join(os.path.dirname(__file__), ".."))


def nlopt_default_step(lower, upper, x0):
    """NLopt's default initial step of COBYLA at x0 for these bounds (nlopt_get_initial_step)."""
    name = ctypes.util.find_library("nlopt_cxx") or ctypes.util.find_library("nlopt")
    if name is None:
        raise RuntimeError("libnlopt not found: use --step S")
    lib = ctypes.CDLL(name)
    lib.nlopt_algorithm_from_string.argtypes = [ctypes.c_char_p]
    lib.nlopt_algorithm_from_string.restype = ctypes.c_int
    lib.nlopt_create.argtypes = [ctypes.c_int, ctypes.c_uint]
    lib.nlopt_create.restype = ctypes.c_void_p
    lib.nlopt_destroy.argtypes = [ctypes.c_void_p]
    array = np.ctypeslib.ndpointer(dtype=np.float64, flags="C_CONTIGUOUS")
    for f in (lib.nlopt_set_lower_bounds, lib.nlopt_set_upper_bounds):
        f.argtypes = [ctypes.c_void_p, array]
        f.restype = ctypes.c_int
    lib.nlopt_get_initial_step.argtypes = [ctypes.c_void_p, array, array]
    lib.nlopt_get_initial_step.restype = ctypes.c_int
    opt = lib.nlopt_create(lib.nlopt_algorithm_from_string(b"LN_COBYLA"), len(x0))
    try:
        dx = np.zeros(len(x0))
        ok = (lib.nlopt_set_lower_bounds(opt, np.ascontiguousarray(lower, float)) > 0
              and lib.nlopt_set_upper_bounds(opt, np.ascontiguousarray(upper, float)) > 0
              and lib.nlopt_get_initial_step(opt, np.ascontiguousarray(x0, float), dx) > 0)
        if not ok:
            raise RuntimeError("nlopt_get_initial_step failed")
        return dx
    finally:
        lib.nlopt_destroy(opt)


class Ledger:
    """One roll-out per distinct point (scipy asks for F and the constraints separately), at
    most `budget` of them; records every evaluation like our History."""

    class Spent(Exception):
        pass

    def __init__(self, box, budget):
        self.box, self.budget = box, budget
        self.memo, self.x, self.f, self.feasible, self.clipped = {}, [], [], [], 0

    def __call__(self, x):
        key = x.tobytes()
        if key not in self.memo:
            if len(self.f) >= self.budget:
                raise Ledger.Spent()
            xc = np.clip(x, self.box.lower, self.box.upper)
            self.clipped += int(np.any(xc != x))
            e = self.box.evaluate(xc, log=False)
            self.memo[key] = (e["F"], e["margins"])
            self.x.append(xc)
            self.f.append(e["F"])
            self.feasible.append(bool(np.all(e["margins"] <= 0.0)) and np.isfinite(e["F"]))
            print(f"\r  roll-out {len(self.f):4d}/{self.budget}  F {e['F']:9.3f}  "
                  f"{'feasible' if self.feasible[-1] else 'unsafe  '}", end="", file=sys.stderr)
        return self.memo[key]

    def summary(self):
        f = np.array(self.f)
        ok = np.array(self.feasible)
        f_star = float(f[ok].min()) if ok.any() else None
        f0 = float(f[0]) if ok[0] else None
        i = 1.0 - f_star / f0 if f0 is not None and f_star is not None else None
        return {"F_initial": f0, "F_star": f_star, "I": i, "evaluations": int(len(f)),
                "infeasible_evaluations": int((~ok).sum()), "clipped": self.clipped}


def scipy_cobyla(box, budget, step):
    lower, upper, x0 = box.lower, box.upper, box.start
    dx = nlopt_default_step(lower, upper, x0) if step == "nlopt" else float(step) * (upper - lower)
    ledger = Ledger(box, budget)
    to_x = lambda u: x0 + dx * u
    constraints = [
        {"type": "ineq", "fun": lambda u: -ledger(to_x(u))[1]},    # margins <= 0
        {"type": "ineq", "fun": lambda u: to_x(u) - lower},        # x >= lower
        {"type": "ineq", "fun": lambda u: upper - to_x(u)},        # x <= upper
    ]
    objective = lambda u: ledger(to_x(u))[0]
    try:
        r = minimize(objective, np.zeros(len(x0)), method="COBYLA", constraints=constraints,
                     options={"rhobeg": 1.0, "maxiter": budget, "tol": 1e-12})
        message = r.message
    except Ledger.Spent:
        message = "budget spent"
    print(file=sys.stderr)
    out = ledger.summary()
    out.update({"message": str(message), "initial_step": dx.tolist()})
    return out, ledger


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--config", default=os.path.join(SOURCE_DIR, "configs", "lift_box.yaml"))
    ap.add_argument("--set", default="all", help="initial set (a feasible one: r1, all, ...)")
    ap.add_argument("--budget", type=int, default=100, help="roll-outs K")
    ap.add_argument("--step", default="nlopt",
                    help="'nlopt' (NLopt's default initial step) or a fraction of the bound ranges")
    ap.add_argument("--no-ours", action="store_true",
                    help="skip our COBYLA (wbmo.optimize) on the same start and budget")
    ap.add_argument("--out", help="write both results as JSON")
    a = ap.parse_args()

    box = wbmo.LiftBox(a.config, set=a.set)
    results = {"set": a.set, "budget": a.budget, "step": a.step}
    t = time.time()
    results["scipy"], ledger = scipy_cobyla(box, a.budget, a.step)
    results["scipy"]["seconds"] = time.time() - t
    if not a.no_ours:
        t = time.time()
        step = None if a.step == "nlopt" else float(a.step)
        r = wbmo.optimize(box, "cobyla", budget=a.budget, seed=1, initial_step=step)
        results["ours"] = {k: r[k] for k in ("F_initial", "F_star", "I", "evaluations",
                                             "infeasible_evaluations", "status")}
        results["ours"]["seconds"] = time.time() - t
        # The same problem: the runs agree as long as the two COBYLAs ask for the same points.
        same = 0
        for x, f, xo, fo in zip(ledger.x, ledger.f, r["history"]["x"], r["history"]["f"]):
            if not np.array_equal(x, xo):
                break
            if f != fo:
                raise SystemExit(f"F differs at the same x (evaluation {same + 1}): {f} vs {fo}")
            same += 1
        results["same_leading_points"] = same

    print(f"set {a.set}, K = {a.budget}, initial step: {a.step}")
    for who in ("scipy", "ours"):
        if who not in results:
            continue
        r = results[who]
        num = lambda v, f: "-" if v is None else f.format(v)
        print(f"  {who + ' COBYLA':13s} F_initial {num(r['F_initial'], '{:.4f}')}  "
              f"F* {num(r['F_star'], '{:.4f}')}  I {num(r['I'] and 100 * r['I'], '{:.2f}%')}  "
              f"({r['evaluations']} roll-outs, {r['infeasible_evaluations']} unsafe, "
              f"{r['seconds']:.0f} s)")
    same = results.get("same_leading_points")
    if same is not None and same == min(results["scipy"]["evaluations"],
                                        results["ours"]["evaluations"]):
        print(f"  all {same} roll-outs are at the same points with the same F")
    elif same is not None:
        print(f"  the first {same} roll-outs are at the same points with the same F (the initial "
              f"simplex has {box.dimension + 1}); then the two COBYLAs step differently")
    if a.out:
        with open(a.out, "w") as f:
            json.dump(results, f, indent=2)


if __name__ == "__main__":
    main()
