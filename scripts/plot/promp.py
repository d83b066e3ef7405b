#!/usr/bin/env python3
"""Fig. 3 (3)-style plot of a ProMP fit: per trajectory the demonstrations, the mean and a
+/-2 sigma band (Eq. 9) against the phase.

usage: promp.py <band.csv> <demos.csv> <out.png>
  band.csv:  phase, <traj>_mean, <traj>_std, ...   (written by `wbmo promp fit --plot`)
  demos.csv: demo, phase, <traj>, ...               ('# ids: r1,r2,...' names the demos)
"""
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import wbmo_table  # noqa: E402


def main(argv):
    if len(argv) != 4:
        sys.exit(__doc__)
    _, band_path, demos_path, out_path = argv
    band_table, demos_table = wbmo_table.read_table(band_path), wbmo_table.read_table(demos_path)
    band_meta, band = band_table.meta, band_table.by_name()
    demos = demos_table.by_name()
    names = [c[: -len("_mean")] for c in band_table.columns if c.endswith("_mean")]
    ids = demos_table.meta.get("ids", "").split(",")
    n = len(names)
    ncols = min(n, 3)
    nrows = (n + ncols - 1) // ncols
    fig, axes = plt.subplots(nrows, ncols, figsize=(4.2 * ncols, 3.2 * nrows), squeeze=False)
    z = band["phase"]
    demo_index = demos["demo"]
    n_demos = int(max(demo_index)) + 1 if demo_index else 0
    for k, name in enumerate(names):
        ax = axes[k // ncols][k % ncols]
        for i in range(n_demos):
            rows = [r for r, d in enumerate(demo_index) if int(d) == i]
            label = "demonstrations" if i == 0 else None
            ax.plot([demos["phase"][r] for r in rows], [demos[name][r] for r in rows],
                    color="0.55", lw=0.8, alpha=0.8, label=label)
        mean, std = band[name + "_mean"], band[name + "_std"]
        lo = [m - 2 * s for m, s in zip(mean, std)]
        hi = [m + 2 * s for m, s in zip(mean, std)]
        ax.fill_between(z, lo, hi, color="tab:blue", alpha=0.25, lw=0, label="mean ± 2σ")
        ax.plot(z, mean, color="tab:blue", lw=2, label="ProMP mean")
        ax.set_title(name)
        ax.set_xlabel("phase z")
        ax.set_ylabel("m")
        ax.grid(alpha=0.3)
        if k == 0:
            ax.legend(fontsize=7, loc="best")
    for k in range(n, nrows * ncols):
        axes[k // ncols][k % ncols].axis("off")
    title = f"ProMP fit: {n_demos} demonstration(s), n_bf = {band_meta.get('nbf', '?')}"
    if n_demos and ids and ids[0]:
        title += " (" + ", ".join(ids[:9]) + ("..." if len(ids) > 9 else "") + ")"
    fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    fig.savefig(out_path, dpi=120)


if __name__ == "__main__":
    main(sys.argv)
