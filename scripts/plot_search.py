#!/usr/bin/python3
"""Draws a design search (`platoon run --search ... --out PREFIX`) from its result files.

Usage: /usr/bin/python3 scripts/plot_search.py PREFIX [--formats png,svg]
       /usr/bin/python3 scripts/plot_search.py SWEEP_DIR [--formats png,svg]

Reads PREFIX.json (its "search": the field, the grid, the threshold, per D0 the answer, the
bracket and every probe) and writes PREFIX_search.<format>: one panel per D0, P against the
searched field: every probe's confidence sequence as a bar and its estimate as a marker (by
verdict: below, above, within the zone, undecided; hollow for a probe that claimed nothing, such
as an importance probe that saw no event, filled grey-edged for its crude fall-back), numbered in
the order the bisection ran them, p0 as a line, the indifference zone as a band, the answer and
the bracket shaded, with P at its two ends in the legend.

Given a search sweep's folder (`platoon sweep` of a file with a "search" key), reads its
search.json and writes, per search k, figures/search_<k>.<format>: the answer against D0, one
line per combination of the sweep's other axes, the bracket (last failing to first passing) as a
bar; a D0 where no grid value met the target is drawn as an open marker above the grid's end,
labelled "none in the grid" (or "undecided" where no probe showed the claim false), never as a
value; and figures/search_<k>_probes.<format>: one panel per case (a row per combination, a
column per D0), P against the field with every probe as above.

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
            "within_zone": ("D", "tab:purple"), "undecided": ("o", "tab:grey")}


def draw_probes(ax, field, grid, threshold, point, numbers=True, small=False):
    """One case's panel: P against the field, every probe's sequence and estimate, p0, the zone,
    the answer and the bracket (with P at its two ends)."""
    side = "at_most" if "at_most" in threshold else "at_least"
    p0 = threshold[side]
    zone = threshold.get("zone", 0) or 0
    fs = 6 if small else 7
    for k, probe in enumerate(point["probes"]):
        lo, hi = probe["cs"]
        marker, colour = VERDICTS.get(probe["verdict"], VERDICTS["undecided"])
        est = probe.get("estimate", 0.5 * (lo + hi))
        claimed = probe.get("stopped_by") != "no event"
        ax.plot([probe["value"]] * 2, [lo, hi], "-", color=colour, lw=1.2 if claimed else 0.6,
                alpha=0.8 if claimed else 0.4)
        ax.plot([probe["value"]], [est], marker, color=colour, ms=4 if small else 6,
                mfc=colour if claimed else "none",
                mec="black" if probe.get("crude_fallback") else colour)
        if numbers:
            ax.annotate("%d%s (n=%d)" % (k + 1, "c" if probe.get("crude_fallback") else "",
                                         probe["n"]), (probe["value"], hi),
                        textcoords="offset points", xytext=(3, 3), fontsize=fs)
    ax.axhline(p0, color="black", lw=0.8, ls="--", label="p0 = %g" % p0)
    if zone > 0:
        ax.axhspan(p0 - zone, p0 + zone, color="tab:purple", alpha=0.1,
                   label="zone [%g, %g]" % (p0 - zone, p0 + zone))
    fail, ok = point["last_failing"], point["first_passing"]
    if fail is not None and ok is not None:
        ends = ""
        if point.get("p_last_failing") is not None and point.get("p_first_passing") is not None:
            ends = ": P %.3g at %g, %.3g at %g" % (point["p_last_failing"], fail,
                                                    point["p_first_passing"], ok)
        ax.axvspan(min(fail, ok), max(fail, ok), color="tab:blue", alpha=0.12,
                   label="bracket" + ends)
    result = point.get("result", "answer" if point["answer"] is not None else
                       "none in the grid")
    if point["answer"] is not None:
        ax.axvline(point["answer"], color="tab:blue", lw=1.2,
                   label="%s %s = %g" % ("within the zone at" if result == "within the zone"
                                         else "answer", field, point["answer"]))
    else:
        ax.annotate(result, (0.02, 0.93), xycoords="axes fraction", fontsize=fs,
                    color="tab:red" if result == "none in the grid" else "grey")
    span = (max(grid) - min(grid)) or 1
    ax.set_xlim(min(grid) - 0.05 * span, max(grid) + 0.05 * span)
    ax.set_xlabel(field, fontsize=fs + 1)
    ax.set_ylabel("P (estimate, confidence sequence)", fontsize=fs + 1)
    ax.tick_params(labelsize=fs)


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
                    undecided = c.get("result") == "undecided"
                    ax.plot([c["D0"] + offset], [none_y], "o" if undecided else
                            ("^" if none_y > hi else "v"), mfc="none", color=colour, ms=7)
                    drew_none = True
        ax.axhspan(lo, hi, color="black", alpha=0.04, lw=0)
        if drew_none:
            ax.axhline(none_y, color="grey", lw=0.6, ls=":")
            ax.annotate("none in the grid (no %s up to %g meets it; o: undecided)" % (field, hi)
                        if search["want"] == "smallest" else
                        "none in the grid (no %s down to %g meets it; o: undecided)" % (field, lo),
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
        draw_sweep_probes(search, series, out_dir, k, formats)
    return 0


def draw_sweep_probes(search, series, out_dir, k, formats):
    """figures/search_<k>_probes: a panel per case, P against the field with every probe."""
    D0s = sorted({c["D0"] for _, cases in series.values() for c in cases})
    rows, cols = len(series), len(D0s)
    fig, axes = plt.subplots(rows, cols, figsize=(2.6 * cols + 0.6, 2.2 * rows + 0.8),
                             squeeze=False)
    for r, (key, (combination, cases)) in enumerate(series.items()):
        for c, D0 in enumerate(D0s):
            ax = axes[r][c]
            case = next((x for x in cases if x["D0"] == D0), None)
            if case is None:
                ax.axis("off")
                continue
            draw_probes(ax, search["field"], search["grid"], search["threshold"], case,
                        numbers=False, small=True)
            result = case.get("result", "answer")
            said = ("%s = %g" % (search["field"], case["answer"]) if result == "answer" else
                    "zone at %g" % case["answer"] if result == "within the zone" else result)
            ax.set_title("%s, D0 = %g: %s" % (combination_label(combination, {}), D0, said),
                         fontsize=6)
            if r or c:
                ax.set_ylabel("")
    # The legend's shared entries (p0, the zone) once, below the panels.
    handles, labels = axes[0][0].get_legend_handles_labels()
    keep = [(h, l) for h, l in zip(handles, labels) if l.startswith(("p0", "zone"))]
    if keep:
        fig.legend([h for h, _ in keep], [l for _, l in keep], fontsize=7, loc="lower center",
                   ncol=len(keep))
    fig.suptitle("%s: P against %s, every probe (bar: confidence sequence; marker: estimate;\n"
                 "blue: the bracket and the answer)" % (search["name"], search["field"]),
                 fontsize=8)
    fig.tight_layout(rect=(0, 0.05, 1, 0.94))
    for fmt in formats:
        figure_files.save_figure(fig, os.path.join(out_dir, "search_%d_probes.%s" % (k, fmt)),
                                 dpi=100)
    plt.close(fig)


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
        draw_probes(ax, field, search["grid"], threshold, point)
        ax.set_title("D0 = %g m/s$^2$" % point["D0"], fontsize=9)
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
