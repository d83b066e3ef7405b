#!/usr/bin/env python3
"""Plot one lift-box roll-out log (written by `wbmo rollout --log`).

Usage: rollout.py LOG.csv OUT.png [TITLE]

Top row: each reference channel (dashed) against the measured value (solid), with the
grasp region (Eqs. 15-16: X > 0.15, Z < 0.30) and the return height (Eq. 17: Z > 0.40).
Bottom row (paper Fig. 9 style): actuator torques of the hips, torso and shoulders.
The log is a wbmo table: '# key: value' metadata lines, a header, numeric rows.
"""
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import wbmo_table  # noqa: E402


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    try:
        table = wbmo_table.read_table(sys.argv[1])
    except wbmo_table.TableError as e:
        sys.exit(f"rollout.py: {e}")
    meta, col, header = table.meta, table.arrays(), table.columns
    title = sys.argv[3] if len(sys.argv) > 3 else meta.get("set", "")
    t = col["t"]
    grasp_t = None
    if "payload" in col and np.any(col["payload"] > 0.5):
        grasp_t = t[np.argmax(col["payload"] > 0.5)]

    # Reference channels: "ref:<Task>.<axis>" with the measured value under "<Task>.<axis>".
    channels = [h[4:] for h in header if h.startswith("ref:")]
    panels = []  # (title, [channel...])
    for axis_name, label in (("Waist.z", "waist Z"), ("CoM.x", "CoM X")):
        if axis_name in channels:
            panels.append((label, [axis_name]))
    for axis in ("x", "z"):
        hands = [c for c in channels if c.endswith("Hand." + axis)]
        if hands:
            panels.append((f"hands {axis.upper()}", hands))
    others = [c for c in channels if not any(c in p[1] for p in panels)]
    for c in others:
        panels.append((c, [c]))

    groups = [
        ("hips", ["hip_pitch", "hip_roll", "hip_yaw"]),
        ("torso", ["torso_pitch", "torso_roll", "torso_yaw"]),
        ("shoulders", ["shoulder_pitch", "shoulder_roll", "shoulder_yaw"]),
    ]
    ncols = max(len(panels), len(groups), 1)
    fig, axes = plt.subplots(2, ncols, figsize=(4.2 * ncols, 7.0), squeeze=False)

    for i, (name, chans) in enumerate(panels):
        ax = axes[0][i]
        for j, c in enumerate(chans):
            color = f"C{j}"
            ax.plot(t, col["ref:" + c], "--", color=color, lw=1.2, label=f"{c} ref")
            ax.plot(t, col[c], "-", color=color, lw=1.5, label=f"{c}")
        if name.startswith("hands X"):
            ax.axhline(0.15, color="0.4", lw=0.8, ls=":", label="grasp X > 0.15")
        if name.startswith("hands Z"):
            ax.axhline(0.30, color="0.4", lw=0.8, ls=":", label="grasp Z < 0.30")
            ax.axhline(0.40, color="0.6", lw=0.8, ls="-.", label="return Z > 0.40")
        if grasp_t is not None:
            ax.axvline(grasp_t, color="k", lw=0.6, alpha=0.5)
        ax.set_title(name)
        ax.set_xlabel("t [s]")
        ax.set_ylabel("[m]")
        ax.legend(fontsize=7)
        ax.grid(alpha=0.3)
    for i in range(len(panels), ncols):
        axes[0][i].axis("off")

    for i, (name, joints) in enumerate(groups):
        ax = axes[1][i]
        k = 0
        for side in ("l_", "r_", ""):
            for jn in joints:
                c = "tau:" + side + jn
                if c in col:
                    # The joint's effort: actuator torque plus the torque of its joint-limit
                    # stop (what Eq. 13 counts, task/lift_box/cost.h); the actuator's alone dashed.
                    lim = col.get("tau_limit:" + side + jn)
                    effort = col[c] if lim is None else [a + b for a, b in zip(col[c], lim)]
                    ax.plot(t, effort, lw=1.1, color=f"C{k % 10}", label=side + jn)
                    if lim is not None and any(abs(v) > 1e-9 for v in lim):
                        ax.plot(t, col[c], lw=0.7, ls="--", color=f"C{k % 10}")
                    k += 1
        if grasp_t is not None:
            ax.axvline(grasp_t, color="k", lw=0.6, alpha=0.5, label="grasp")
        ax.set_title(f"torques: {name} (dashed: actuator only)")
        ax.set_xlabel("t [s]")
        ax.set_ylabel("[N m]")
        if k:
            ax.legend(fontsize=7, ncol=2)
        ax.grid(alpha=0.3)
    for i in range(len(groups), ncols):
        axes[1][i].axis("off")

    verdict = "feasible" if meta.get("feasible") == "true" else "infeasible"
    cost = meta.get("cost", "?")
    sup = f"{title}: F = {cost}, {verdict}"
    if meta.get("reason"):
        sup += f"\n{meta['reason']}"
    fig.suptitle(sup, fontsize=10)
    fig.tight_layout()
    fig.savefig(sys.argv[2], dpi=110)


if __name__ == "__main__":
    main()
