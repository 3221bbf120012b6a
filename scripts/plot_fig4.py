#!/usr/bin/python3
"""Fig. 4 of the paper: the admissible (kv, kp) regions of robust string stability for each r.

Usage: plot_fig4.py OUT_DIR
Reads OUT_DIR/region.csv (polygon vertices per r) and OUT_DIR/checks.csv (the checked points, among
them the paper's gain point) written by `platoon sweep sweeps/paper_fig4.json`, and writes
OUT_DIR/figures/fig4_stability_region.png and .svg through figure_files (each atomically, from an
unpredictable temporary name, never through a link planted in the folder).
"""

import csv
import os
import sys

from plot_setup import matplotlib, plt  # exits 3 without matplotlib (a warning)
from matplotlib.patches import Polygon  # noqa: E402
import figure_files  # noqa: E402


def read_csv(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def main(argv):
    if len(argv) != 2:
        sys.stderr.write(__doc__)
        return 2
    out_dir = argv[1]
    regions = {}
    for row in read_csv(os.path.join(out_dir, "region.csv")):
        regions.setdefault(int(row["r"]), []).append((float(row["kv"]), float(row["kp"])))
    checks = read_csv(os.path.join(out_dir, "checks.csv"))
    point = next((row for row in checks if row["category"] == "paper_point"), None)
    all_r = sorted({int(row["r"]) for row in checks} | set(regions))

    fig, ax = plt.subplots(figsize=(6.4, 4.8))
    colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    xs, ys = [], []
    for i, r in enumerate(all_r):
        color = colors[i % len(colors)]
        verts = regions.get(r, [])
        label = f"r = {r}" + (" (CACC)" if r == 1 else " (CACC+)")
        if len(verts) >= 3:
            ax.add_patch(Polygon(verts, closed=True, facecolor=color, edgecolor=color,
                                 alpha=0.35, linewidth=1.5, label=label))
            xs += [v[0] for v in verts]
            ys += [v[1] for v in verts]
        else:
            ax.plot([], [], color=color, label=label + ": empty")
    if point is not None:
        kv, kp = float(point["kv"]), float(point["kp"])
        inside = [int(row["r"]) for row in checks
                  if row["category"] == "paper_point" and row["inside_region"] == "true"]
        where = ", ".join(f"r = {r}" for r in inside) if inside else "no r"
        ax.plot([kv], [kp], marker="*", markersize=13, color="black", linestyle="none",
                label=f"paper's gains ({kv:g}, {kp:g}): inside for {where}")
        xs.append(kv)
        ys.append(kp)
    if xs:
        ax.set_xlim(0, 1.08 * max(xs))
        ax.set_ylim(0, 1.08 * max(ys))
    ax.set_xlabel(r"$k_v$ (1/s)")
    ax.set_ylabel(r"$k_p$ (1/s$^2$)")
    ax.set_title("Admissible regions of $k_v$ and $k_p$ (robust string stability)")
    ax.grid(True, alpha=0.3)
    ax.legend(loc="upper right", fontsize=8)
    fig.tight_layout()

    fig_dir = figure_files.figures_dir(out_dir)
    for ext in ("png", "svg"):
        figure_files.save_figure(fig, os.path.join(fig_dir, f"fig4_stability_region.{ext}"),
                                 dpi=150)
    plt.close(fig)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
