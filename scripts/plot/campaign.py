#!/usr/bin/env python3
"""Figures of a benchmark campaign (paper Figs. 5-9) from a results folder.

    python3 scripts/plot/campaign.py results/ [--formats png,svg]

Reads results/results.json, results/units/<set>/<algorithm>/seed-<n>.json (histories) and, when
the problem wrote them, results/trajectories.csv (Fig. 8) and results/torques.csv (Fig. 9).
Writes results/figures/fig5_convergence, fig6_infeasible_starts, fig7_feasible_starts,
fig8_trajectories, fig9_torques (.png and .svg). A figure whose data is missing is skipped
with a note; the script fails only on unreadable input.
"""
import argparse
import json
import math
import os
import sys

try:
    import matplotlib
except ImportError:  # a python3 without Debian's matplotlib first on PATH (e.g. pyenv)
    if os.path.exists("/usr/bin/python3") and os.path.realpath(sys.executable) != os.path.realpath(
        "/usr/bin/python3"
    ):
        os.execv("/usr/bin/python3", ["/usr/bin/python3"] + sys.argv)
    raise

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import wbmo_table  # noqa: E402

COLORS = ["tab:blue", "tab:orange", "tab:green", "tab:red", "tab:purple", "tab:brown"]


def load_json(path):
    with open(path) as f:
        return json.load(f)


def save(fig, out_dir, name, formats):
    os.makedirs(out_dir, exist_ok=True)
    for fmt in formats:
        fig.savefig(os.path.join(out_dir, f"{name}.{fmt}"), dpi=120, bbox_inches="tight")
    plt.close(fig)
    print(f"campaign.py: wrote figures/{name}.{{{','.join(formats)}}}",
          file=sys.stderr)


def best_so_far(history):
    """Best feasible f after each evaluation (NaN until the first feasible one)."""
    out, best = [], math.inf
    for f, ok in zip(history["f"], history["feasible"]):
        if ok and f is not None and f < best:
            best = f
        out.append(best if math.isfinite(best) else math.nan)
    return np.array(out, dtype=float)


def fig5_convergence(results_dir, results, out_dir, formats):
    camp = results["campaign"]
    the_set = camp.get("convergence_set") or camp["sets"][0]
    labels = camp.get("labels", {})
    algs = [a["name"] for a in camp["spec"]["algorithms"]]
    fig, ax = plt.subplots(figsize=(7, 4.2))
    drawn = 0
    for k, alg in enumerate(algs):
        units = [u for u in results["units"] if u["set"] == the_set and u["algorithm"] == alg]
        curves = []
        for u in units:
            path = os.path.join(results_dir, "units", u["id"] + ".json")
            if os.path.exists(path):
                curves.append(best_so_far(load_json(path)["history"]))
        if not curves:
            continue
        n = max(len(c) for c in curves)
        # A run that stopped early keeps its last best value.
        m = np.array([np.concatenate([c, np.full(n - len(c), c[-1] if len(c) else np.nan)])
                      for c in curves])
        x = np.arange(1, n + 1)
        color = COLORS[k % len(COLORS)]
        label = labels.get(alg, alg)
        if len(curves) == 1:
            ax.plot(x, m[0], color=color, label=label)
        else:
            with np.errstate(all="ignore"):
                import warnings

                with warnings.catch_warnings():
                    warnings.simplefilter("ignore", RuntimeWarning)
                    med = np.nanmedian(m, axis=0)
                    q1 = np.nanpercentile(m, 25, axis=0)
                    q3 = np.nanpercentile(m, 75, axis=0)
            ax.plot(x, med, color=color, label=f"{label} (median of {len(curves)} runs)")
            ax.fill_between(x, q1, q3, color=color, alpha=0.25, linewidth=0)
        drawn += 1
    if not drawn:
        plt.close(fig)
        print(f"campaign.py: no units of set {the_set} yet, Fig. 5 skipped", file=sys.stderr)
        return
    ax.set_xscale("log")
    ax.set_xlabel("roll-outs (evaluations)")
    ax.set_ylabel("best feasible F so far")
    ax.set_title(f"Fig. 5: convergence, initial set {the_set}")
    ax.grid(True, alpha=0.3)
    ax.legend()
    save(fig, out_dir, "fig5_convergence", formats)


def grouped_boxes(ax, sets, algs, labels, values, ylabel):
    """Boxes per set (groups) and algorithm (colours); one run is drawn as a marker."""
    width = 0.8 / max(1, len(algs))
    for k, alg in enumerate(algs):
        color = COLORS[k % len(COLORS)]
        for i, s in enumerate(sets):
            v = [x for x in values.get((s, alg), []) if x is not None and math.isfinite(x)]
            if not v:
                continue
            pos = i - 0.4 + width * (k + 0.5)
            if len(v) == 1:
                ax.plot([pos], v, marker="D", color=color, linestyle="none")
            else:
                bp = ax.boxplot([v], positions=[pos], widths=width * 0.85, patch_artist=True,
                                manage_ticks=False)
                for b in bp["boxes"]:
                    b.set_facecolor(color)
                    b.set_alpha(0.5)
                for med in bp["medians"]:
                    med.set_color("black")
        ax.plot([], [], color=color, marker="s", linestyle="none", label=labels.get(alg, alg))
    ax.set_xticks(range(len(sets)))
    ax.set_xticklabels(sets)
    ax.set_ylabel(ylabel)
    ax.grid(True, axis="y", alpha=0.3)


def figs6_7(results, out_dir, formats):
    camp = results["campaign"]
    labels = camp.get("labels", {})
    algs = [a["name"] for a in camp["spec"]["algorithms"]]
    start = {}
    for u in results["units"]:
        start.setdefault(u["set"], u["feasible_start"])
    f_star, imp = {}, {}
    for u in results["units"]:
        key = (u["set"], u["algorithm"])
        f_star.setdefault(key, []).append(u["F_star"])
        if u["I"] is not None:
            imp.setdefault(key, []).append(100.0 * u["I"])
    order = [s for s in camp["sets"] if s in start]
    infeasible = [s for s in order if not start[s]]
    feasible = [s for s in order if start[s]]

    if infeasible:
        fig, ax = plt.subplots(figsize=(max(6, 1.2 * len(infeasible) + 2), 4.2))
        grouped_boxes(ax, infeasible, algs, labels, f_star, "F* (best feasible)")
        ax.set_title("Fig. 6: optimal F from infeasible initial sets")
        ax.legend()
        save(fig, out_dir, "fig6_infeasible_starts", formats)
    else:
        print("campaign.py: no infeasible initial set, Fig. 6 skipped", file=sys.stderr)
    if feasible:
        fig, axes = plt.subplots(2, 1, figsize=(max(6, 1.2 * len(feasible) + 2), 7), sharex=True)
        grouped_boxes(axes[0], feasible, algs, labels, f_star, "F*")
        grouped_boxes(axes[1], feasible, algs, labels, imp, "I (%)")
        axes[0].set_title("Fig. 7: optimal F and improvement I from feasible initial sets")
        axes[0].legend()
        save(fig, out_dir, "fig7_feasible_starts", formats)
    else:
        print("campaign.py: no feasible initial set, Fig. 7 skipped", file=sys.stderr)


def read_optional(results_dir, name, why, figure):
    """results_dir/name as (header, data array), or None with a note when the problem did not
    write it (why) and the figure is skipped."""
    path = os.path.join(results_dir, name)
    if not os.path.exists(path):
        print(f"campaign.py: no {name} ({why}), {figure} skipped", file=sys.stderr)
        return None
    table = wbmo_table.read_table(path)
    return table.columns, table.array()


def series(header, prefix_filter):
    """Columns 'series:trajectory' or 'algorithm:seed:trajectory' -> dict."""
    out = {}
    for i, h in enumerate(header):
        parts = h.split(":")
        if len(parts) >= 2 and prefix_filter(parts):
            out.setdefault(tuple(parts[:-1]), {})[parts[-1]] = i
    return out


def fig8_trajectories(results_dir, results, out_dir, formats):
    table = read_optional(results_dir, "trajectories.csv", "problem without trajectories", "Fig. 8")
    if table is None:
        return
    header, data = table
    labels = results["campaign"].get("labels", {})
    t = data[:, header.index("t")]
    trajectories = [h.split(":")[1] for h in header if h.startswith("initial:")]
    groups = series(header, lambda p: True)
    fig, axes = plt.subplots(len(trajectories), 1, figsize=(7, 3.2 * len(trajectories)),
                             sharex=True, squeeze=False)
    algs = []
    for key in groups:
        if key[0] != "initial" and key[0] not in algs:
            algs.append(key[0])
    for row, traj in enumerate(trajectories):
        ax = axes[row][0]
        ax.plot(t, data[:, header.index(f"initial:{traj}")], color="black", linestyle="--",
                label="initial")
        for k, alg in enumerate(algs):
            cols = [g[traj] for key, g in groups.items() if key[0] == alg and traj in g]
            if not cols:
                continue
            color = COLORS[k % len(COLORS)]
            m = data[:, cols]
            label = labels.get(alg, alg)
            if m.shape[1] == 1:
                ax.plot(t, m[:, 0], color=color, label=label)
            else:
                ax.plot(t, np.median(m, axis=1), color=color,
                        label=f"{label} (median, IQR of {m.shape[1]} runs)")
                ax.fill_between(t, np.percentile(m, 25, axis=1), np.percentile(m, 75, axis=1),
                                color=color, alpha=0.25, linewidth=0)
        ax.set_ylabel(f"{traj} reference (m)")
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=8)
    axes[-1][0].set_xlabel("time (s)")
    the_set = results["campaign"].get("trajectory_set", "")
    axes[0][0].set_title(f"Fig. 8: reference trajectories, initial set {the_set}")
    save(fig, out_dir, "fig8_trajectories", formats)


def fig9_torques(results_dir, results, out_dir, formats):
    table = read_optional(results_dir, "torques.csv", "problem without roll-outs", "Fig. 9")
    if table is None:
        return
    header, data = table
    t = data[:, header.index("t")]
    # Columns "<run>:<group>:<joint>", run in {initial, optimized}.
    groups = []
    for h in header[1:]:
        parts = h.split(":")
        if len(parts) == 3 and parts[1] not in groups:
            groups.append(parts[1])
    fig, axes = plt.subplots(len(groups), 1, figsize=(7, 2.8 * len(groups)), sharex=True,
                             squeeze=False)
    for row, g in enumerate(groups):
        ax = axes[row][0]
        joints = []
        for h in header[1:]:
            parts = h.split(":")
            if len(parts) == 3 and parts[1] == g and parts[2] not in joints:
                joints.append(parts[2])
        for k, j in enumerate(joints):
            color = COLORS[k % len(COLORS)]
            for run, style in (("initial", "--"), ("optimized", "-")):
                name = f"{run}:{g}:{j}"
                if name in header:
                    ax.plot(t, data[:, header.index(name)], color=color, linestyle=style,
                            label=f"{j} ({run})")
        ax.set_ylabel(f"{g} torque (N m)")
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=7, ncol=2)
    axes[-1][0].set_xlabel("time (s)")
    the_set = results["campaign"].get("trajectory_set", "")
    axes[0][0].set_title(f"Fig. 9: torques, initial (dashed) vs optimized (solid), set {the_set}")
    save(fig, out_dir, "fig9_torques", formats)


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("results", help="results folder of `wbmo benchmark`")
    p.add_argument("--formats", default="png,svg")
    args = p.parse_args()
    formats = [f for f in args.formats.split(",") if f]
    results = load_json(os.path.join(args.results, "results.json"))
    out_dir = os.path.join(args.results, "figures")
    if not results.get("units"):
        print("campaign.py: no finished unit yet, no figures", file=sys.stderr)
        return 0
    fig5_convergence(args.results, results, out_dir, formats)
    figs6_7(results, out_dir, formats)
    fig8_trajectories(args.results, results, out_dir, formats)
    fig9_torques(args.results, results, out_dir, formats)
    return 0


if __name__ == "__main__":
    sys.exit(main())
