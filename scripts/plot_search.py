#!/usr/bin/python3
"""Draws a design search (`platoon run --search ... --out PREFIX`) from its result files.

Usage: /usr/bin/python3 scripts/plot_search.py PREFIX [--formats png,svg]
       /usr/bin/python3 scripts/plot_search.py SWEEP_DIR [--formats png,svg]

Reads PREFIX.json (its "search": the field, the grid, the threshold, per D0 the answer, the
bracket and every probe) and writes PREFIX_search.<format>: one panel per D0, every probe's
confidence sequence of P against the field's value (marked by verdict: below, above, undecided),
numbered in the order the bisection ran them, p0 as a line, the answer and the bracket shaded.

Given a search sweep's folder (`platoon sweep` of a file with a "search" key), reads its
search.json and writes figures/search_<k>.<format>, one per search: the answer against D0, one
line per combination of the sweep's other axes, the bracket (last failing to first passing) as a
bar; a D0 where no grid value met the target is drawn as an open marker above the grid's end,
labelled "none in the grid", never as a value.

Only matplotlib from Debian (python3-matplotlib) is used, through the Agg backend.
"""

import argparse
import json
import math
import os
import sys

try:
    import matplotlib
except ImportError:
    sys.exit(3)  # the sweep warns: no figures without matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import figure_files  # noqa: E402  (writes without following links)

matplotlib.rcParams["svg.hashsalt"] = "platoon"  # reproducible SVG ids

VERDICTS = {"below": ("v", "tab:green"), "above": ("^", "tab:red"),
            "undecided": ("o", "tab:grey")}


def combination_label(combination, labels):
    """'r = 2, comms.loss = bernoulli' from a case's combination (labels: field -> label)."""
    if not combination:
        return "base"
    return ", ".join("%s = %s" % (labels.get(k, k), v) for k, v in combination.items())


def draw_sweep(sweep_dir, formats):
    """One figure per search of a search sweep: answer against D0, a line per combination."""
    with open(os.path.join(sweep_dir, "search.json")) as f:
        doc = json.load(f)
    out_dir = figure_files.figures_dir(sweep_dir)
    for k, search in enumerate(doc["searches"]):
        field, grid = search["field"], search["grid"]
        threshold = search["threshold"]
        side = "at_most" if "at_most" in threshold else "at_least"
        lo, hi = min(grid), max(grid)
        span = (hi - lo) or 1.0
        # Where "none in the grid" is drawn: beyond the grid's favourable end, outside its range.
        none_y = hi + 0.12 * span if search["want"] == "smallest" else lo - 0.12 * span
        series = {}
        for case in search["cases"]:
            key = json.dumps(case["combination"], sort_keys=True)
            series.setdefault(key, (case["combination"], []))[1].append(case)
        fig, ax = plt.subplots(figsize=(7.2, 4.6))
        colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
        drew_none = False
        for n, (key, (combination, cases)) in enumerate(series.items()):
            colour = colours[n % len(colours)]
            cases = sorted(cases, key=lambda c: c["D0"])
            label = combination_label(combination, {})
            # The line joins only the D0 with an answer; breaks where there is none.
            xs = [c["D0"] for c in cases]
            ys = [c["answer"] if c["answer"] is not None else float("nan") for c in cases]
            offset = (n - 0.5 * (len(series) - 1)) * 0.03  # a little apart, bars not hidden
            ax.plot([x + offset for x in xs], ys, "-o", color=colour, label=label, ms=4)
            for c in cases:
                if c["answer"] is not None and c["last_failing"] is not None:
                    ax.plot([c["D0"] + offset] * 2, [c["last_failing"], c["answer"]], "-",
                            color=colour, lw=3, alpha=0.3)
                if c["answer"] is None:
                    ax.plot([c["D0"] + offset], [none_y], "^" if none_y > hi else "v",
                            mfc="none", color=colour, ms=7)
                    drew_none = True
        ax.axhspan(lo, hi, color="black", alpha=0.04, lw=0)
        if drew_none:
            ax.axhline(none_y, color="grey", lw=0.6, ls=":")
            ax.annotate("none in the grid (no %s up to %g meets it)" % (field, hi)
                        if search["want"] == "smallest" else
                        "none in the grid (no %s down to %g meets it)" % (field, lo),
                        (0.01, none_y), xycoords=("axes fraction", "data"),
                        xytext=(2, 4), textcoords="offset points", fontsize=7, color="grey")
        ax.set_ylim(min(lo, none_y) - 0.18 * span, max(hi, none_y) + 0.18 * span)
        ax.set_xlabel("D0 (m/s$^2$)")
        ax.set_ylabel("%s %s (answer; bar: bracket)" % (search["want"], field))
        ax.set_title("%s\nP %s %g at %g; grid %g..%g (%d values); each probe at %.4g"
                     % (search["name"], "<=" if side == "at_most" else ">=", threshold[side],
                        threshold["confidence"], lo, hi, len(grid), search["probe_confidence"]),
                     fontsize=9)
        ax.legend(fontsize=7, loc="best")
        fig.tight_layout()
        for fmt in formats:
            figure_files.save_figure(fig, os.path.join(out_dir, "search_%d.%s" % (k, fmt)), dpi=110)
        plt.close(fig)
    return 0


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("prefix")
    ap.add_argument("--formats", default="png,svg")
    args = ap.parse_args()
    if os.path.isdir(args.prefix):
        return draw_sweep(args.prefix, args.formats.split(","))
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
