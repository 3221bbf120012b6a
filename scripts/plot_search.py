#!/usr/bin/python3
"""Draws a design search (`platoon run --search ... --out PREFIX`) from its result files.

Usage: /usr/bin/python3 scripts/plot_search.py PREFIX [--formats png,svg]

Reads PREFIX.json (its "search": the field, the grid, the threshold, per D0 the answer, the
bracket and every probe) and writes PREFIX_search.<format>: one panel per D0, every probe's
confidence sequence of P against the field's value (marked by verdict: below, above, undecided),
numbered in the order the bisection ran them, p0 as a line, the answer and the bracket shaded.

Only matplotlib from Debian (python3-matplotlib) is used, through the Agg backend.
"""

import argparse
import json
import math
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

matplotlib.rcParams["svg.hashsalt"] = "platoon"  # reproducible SVG ids

VERDICTS = {"below": ("v", "tab:green"), "above": ("^", "tab:red"),
            "undecided": ("o", "tab:grey")}


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("prefix")
    ap.add_argument("--formats", default="png,svg")
    args = ap.parse_args()
    with open(args.prefix + ".json") as f:
        search = json.load(f)["search"]
    field, points = search["field"], search["points"]
    threshold = search["threshold"]
    side = "at_most" if "at_most" in threshold else "at_least"
    p0 = threshold[side]
    cols = min(3, len(points))
    rows = math.ceil(len(points) / cols)
    fig, axes = plt.subplots(rows, cols, figsize=(4.2 * cols, 3.4 * rows), squeeze=False)
    for ax, point in zip(axes.flat, points):
        for k, probe in enumerate(point["probes"]):
            lo, hi = probe["cs"]
            marker, colour = VERDICTS.get(probe["verdict"], VERDICTS["undecided"])
            mid = 0.5 * (lo + hi)
            ax.errorbar([probe["value"]], [mid], yerr=[[mid - lo], [hi - mid]], fmt=marker,
                        color=colour, capsize=3)
            ax.annotate("%d (n=%d)" % (k + 1, probe["n"]), (probe["value"], hi),
                        textcoords="offset points", xytext=(3, 3), fontsize=7)
        ax.axhline(p0, color="black", lw=0.8, ls="--", label="p0 = %g" % p0)
        fail, ok = point["last_failing"], point["first_passing"]
        if fail is not None and ok is not None:
            ax.axvspan(min(fail, ok), max(fail, ok), color="tab:blue", alpha=0.12,
                       label="bracket")
        if point["answer"] is not None:
            ax.axvline(point["answer"], color="tab:blue", lw=1.2,
                       label="answer %s = %g" % (field, point["answer"]))
        ax.set_title("D0 = %g m/s$^2$" % point["D0"], fontsize=9)
        ax.set_xlabel(field)
        ax.set_ylabel("P (confidence sequence)")
        ax.set_xlim(min(search["grid"]) - 0.05 * (max(search["grid"]) - min(search["grid"]) or 1),
                    max(search["grid"]) + 0.05 * (max(search["grid"]) - min(search["grid"]) or 1))
        ax.legend(fontsize=7)
    for ax in list(axes.flat)[len(points):]:
        ax.axis("off")
    fig.suptitle("%s %s with P %s %g; %d probes at most, each at %.4g" %
                 (search["want"], field, "<=" if side == "at_most" else ">=", p0,
                  search["max_probes"], search["probe_confidence"]), fontsize=9)
    fig.tight_layout()
    for fmt in args.formats.split(","):
        fig.savefig("%s_search.%s" % (args.prefix, fmt), dpi=120)
    return 0


if __name__ == "__main__":
    sys.exit(main())
