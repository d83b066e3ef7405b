#!/usr/bin/env python3
"""Plot of one retargeted demonstration (paper Fig. 3 (1)-(2)): the human trajectories in
the demonstration's floor frame, the same scaled by the limb ratios (k y_h, Eq. 10 without
the offset), and the robot trajectories y_r = k (y_h - y_h(0)) + y_r(0), over the phase.

usage: demo.py <demo.csv> <out.png>
  demo.csv: written by `wbmo retarget --out` (src/wbmo/retarget/demonstration.h)
"""
import os
import sys

try:
    import matplotlib
except ImportError:  # a python3 first on PATH without matplotlib: use Debian's
    if os.path.exists("/usr/bin/python3") and os.path.realpath(sys.executable) != os.path.realpath(
        "/usr/bin/python3"
    ):
        os.execv("/usr/bin/python3", ["/usr/bin/python3"] + sys.argv)
    raise

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import wbmo_table  # noqa: E402


def main(argv):
    if len(argv) != 3:
        sys.exit(__doc__)
    table = wbmo_table.read_table(argv[1])
    meta, c = table.meta, table.by_name()
    z = c["phase"]
    pick = meta.get("picking_hand", "left")
    other = "right" if pick == "left" else "left"
    p, o = pick[0] + "hand", other[0] + "hand"
    k = {q: float(meta.get("ratio." + q, "nan")) for q in ("waist", "com", "hands")}

    human_c, scaled_c, robot_c = "0.55", "tab:orange", "tab:blue"
    panels = [
        ("waist height", "waist", "z", "waist", "Z (m)"),
        ("CoM forward", "com", "x", "com", "X (m)"),
        ("CoM height", "com", "z", "com", "Z (m)"),
        (f"hands forward ({pick} hand picks)", p, "x", "hands", "X (m)"),
        (f"hands height ({pick} hand picks)", p, "z", "hands", "Z (m)"),
        ("hands lateral (robot: Y kept at home)", p, "y", "hands", "Y (m)"),
    ]
    fig, axes = plt.subplots(2, 3, figsize=(13, 7), sharex=True)
    for ax, (title, q, axis, ratio, ylabel) in zip(axes.flat, panels):
        h = c[f"human_{q}_{axis}"]
        ax.plot(z, h, color=human_c, ls="--", lw=1.2, label="human")
        ax.plot(z, [k[ratio] * v for v in h], color=scaled_c, ls=":", lw=1.6,
                label=f"human scaled (k = {k[ratio]:.3f})")
        if q in ("lhand", "rhand"):
            ax.plot(z, c[f"human_{o}_{axis}"], color="0.8", ls="--", lw=1.0,
                    label=f"human {other} hand")
            ax.plot(z, c[f"lhand_{axis}"], color=robot_c, lw=2.0, label="robot left hand")
            ax.plot(z, c[f"rhand_{axis}"], color="tab:red", lw=1.2, ls="-.",
                    label="robot right hand")
        else:
            ax.plot(z, c[f"{q}_{axis}"], color=robot_c, lw=2.0, label="robot")
        if (q, axis) in ((p, "x"),):
            ax.axhline(0.15, color="tab:green", lw=0.8, ls=":", label="grasp X > 0.15 (Eq. 15)")
        if (q, axis) in ((p, "z"),):
            ax.axhline(0.30, color="tab:green", lw=0.8, ls=":", label="grasp Z < 0.30 (Eq. 16)")
            ax.axhline(0.40, color="tab:purple", lw=0.8, ls=":", label="return Z > 0.40 (Eq. 17)")
            ax.axhline(0.0, color="k", lw=0.6)
        ax.set_title(title, fontsize=10)
        ax.set_ylabel(ylabel)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7, loc="best")
    for ax in axes[1]:
        ax.set_xlabel("phase z")
    t0, _, t1 = meta.get("window", "nan:nan").partition(":")
    fig.suptitle(
        f"{meta.get('id', '?')} ({meta.get('group', '')}): {meta.get('source', '')} "
        f"window {float(t0):.2f}-{float(t1):.2f} s ({float(meta.get('duration', 'nan')):.2f} s), "
        f"robot {meta.get('robot', '')}; chains: waist, CoM <- {meta.get('chains.waist', '?')}, "
        f"hands <- {meta.get('chains.hands', '?')}",
        fontsize=10,
    )
    fig.tight_layout(rect=(0, 0, 1, 0.96))
    fig.savefig(argv[2], dpi=110)


if __name__ == "__main__":
    main(sys.argv)
