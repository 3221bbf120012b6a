#!/usr/bin/python3
"""Draws a sweep's paired contrasts from its results folder.

Usage: /usr/bin/python3 scripts/plot_contrasts.py results/<sweep> [--formats png,svg]

Reads results/<sweep>/contrasts.csv (written by `platoon sweep` for a sweep with "contrasts") and
summary.json, and writes under results/<sweep>/figures/:

  contrast_<name>          per contrast, one panel per metric (P, N, S): the paired difference
                           A - B against D0 with its interval (Newcombe's for P, the normal one
                           of the per-sample differences for N and S), the equivalence margin
                           shaded, and each D0's verdict marked (equivalent, A lower, A higher,
                           inconclusive)
  fig14_P_benefit_paired   (a sweep that asks for benefit_14_15) Fig. 14 with a second panel:
                           above, P of every contrasted job against D0 (Wilson intervals); below,
                           the paired differences of P with their intervals

Only matplotlib from Debian (python3-matplotlib) is used, through the Agg backend.
"""

import argparse
import csv
import json
import math
import os
import sys

from plot_setup import matplotlib, plt  # exits 3 without matplotlib (a warning)
import figure_files  # noqa: E402
import sweep_labels  # noqa: E402

METRICS = [
    ("p", "P_A - P_B (probability of collision)"),
    ("N", "N_A - N_B (collisions per sample)"),
    ("S", "S_A - S_B (m/s, mean over all samples)"),
]
X_LABEL = "D0: leader's maximum deceleration (m/s$^2$)"
VERDICTS = {
    "equivalent": ("o", "tab:green", "equivalent within the margin"),
    "a_lower": ("v", "tab:blue", "A lower than B"),
    "a_higher": ("^", "tab:red", "A higher than B"),
    "inconclusive": ("s", "tab:gray", "inconclusive"),
}
COLOURS = ["tab:blue", "tab:orange", "tab:green", "tab:red", "tab:purple", "tab:brown",
           "tab:pink", "tab:olive", "tab:cyan", "black"]


def number(text):
    """A table cell as a float (None for empty or NA)."""
    if text is None or text == "" or text == "NA":
        return None
    try:
        return float(text)
    except ValueError:
        return None


def read_csv(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def save(fig, out_dir, stem, formats):
    """The figure in each format, written through figure_files (no link followed)."""
    figure_files.save_formats(fig, os.path.join(out_dir, stem), formats, dpi=150,
                              bbox_inches="tight",
                              metadata=lambda ext: {"Date": None} if ext == "svg" else None)
    plt.close(fig)


def by_contrast(rows):
    out = {}
    for r in rows:
        out.setdefault(r["contrast"], []).append(r)
    for name in out:
        out[name].sort(key=lambda r: number(r["D0"]))
    return out


def sweep_facts(summary):
    sweep = summary.get("sweep", {}) if summary else {}
    seed = sweep.get("seed", sweep.get("base", {}).get("seed", "?"))
    return "seed %s" % seed


def add_setup_footnote(fig, summary):
    """Under the figure: every field of the sweep that differs from its default (summary.json's
    "setup"), so the figure says what it ran with without the sweep file."""
    phrases = sweep_labels.setup_phrases((summary or {}).get("setup"))
    if (summary or {}).get("setup") is None:
        return
    text = ("differs from the defaults (A and B differ as the title says): " + ", ".join(phrases)
            if phrases else "every field at its default but those A and B differ in")
    width_in = fig.get_size_inches()[0]
    fig.text(0.0, -0.02, sweep_labels.wrap(text, width_in * 17), ha="left", va="top",
             fontsize=6.5, color="0.25", transform=fig.transFigure)


def contrast_figure(name, rows, summary, out_dir, formats):
    fig, axes = plt.subplots(1, 3, figsize=(15, 4.6))
    xs = [number(r["D0"]) for r in rows]
    ns = sorted({int(r["n"]) for r in rows})
    n_text = "n = %d" % ns[0] if len(ns) == 1 else "n = %d..%d" % (ns[0], ns[-1])
    conf = number(rows[0]["confidence"]) or 0.95
    used = set()
    for ax, (m, ylabel) in zip(axes, METRICS):
        diff = [number(r[m + "_diff"]) for r in rows]
        lo = [number(r[m + "_diff_lo"]) for r in rows]
        hi = [number(r[m + "_diff_hi"]) for r in rows]
        margin = number(rows[0][m + "_margin"])
        if margin is not None:
            ax.axhspan(-margin, margin, color="tab:green", alpha=0.12, lw=0,
                       label="margin +-%g" % margin)
        ax.axhline(0, color="black", lw=0.8)
        ok = [i for i in range(len(xs)) if diff[i] is not None and lo[i] is not None
              and hi[i] is not None and math.isfinite(lo[i]) and math.isfinite(hi[i])]
        ax.errorbar([xs[i] for i in ok], [diff[i] for i in ok],
                    yerr=[[diff[i] - lo[i] for i in ok], [hi[i] - diff[i] for i in ok]],
                    fmt="-", color="0.35", lw=1, capsize=3, zorder=2)
        for i in ok:
            v = rows[i][m + "_verdict"]
            marker, colour, label = VERDICTS.get(v, VERDICTS["inconclusive"])
            ax.plot(xs[i], diff[i], marker=marker, color=colour, ms=7, ls="none", zorder=3,
                    label=label if (m, v) not in used else None)
            used.add((m, v))
        ax.set_xlabel(X_LABEL)
        ax.set_ylabel(ylabel)
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(0.0, -0.18), ncol=2,
                  frameon=False)
    # The sides' labels name every field in which A and B differ: cut to a bounded length, the
    # title wrapped to the figure's width (a long title once made a figure 3575 px wide).
    a, b = (sweep_labels.abbreviate(rows[0][k], 60) for k in ("a_label", "b_label"))
    title = ("contrast %s: A = %s minus B = %s, paired on the same samples (%s, %s); "
             "%g%% intervals (Newcombe for P, normal for N and S), equivalence by TOST"
             % (sweep_labels.abbreviate(name, 60), a, b, n_text, sweep_facts(summary), 100 * conf))
    title = sweep_labels.wrap(title, 170)
    fig.suptitle(title, fontsize=9)
    fig.tight_layout(rect=(0, 0, 1, 0.975 - 0.035 * (title.count("\n") + 1)))
    add_setup_footnote(fig, summary)
    save(fig, out_dir, "contrast_%s" % name, formats)


def fig14_paired(contrasts, table, summary, out_dir, formats):
    """Fig. 14 (P of CACC vs CACC+) with a panel of the paired differences below it."""
    fig, (top, bottom) = plt.subplots(2, 1, figsize=(8, 8.5), sharex=True)
    jobs = []
    for rows in contrasts.values():
        for side in ("a", "b"):
            jid = rows[0][side + "_job_id"]
            if jid not in [j for j, _ in jobs]:
                jobs.append((jid, sweep_labels.short(rows[0][side + "_label"])))
    for k, (jid, label) in enumerate(jobs):
        pts = sorted((number(r["D0"]), number(r["p_collision"]), number(r["p_collision_lo"]),
                      number(r["p_collision_hi"])) for r in table if r["job_id"] == jid)
        if not pts:
            continue
        x = [p[0] for p in pts]
        y = [p[1] for p in pts]
        top.errorbar(x, y, yerr=[[p[1] - p[2] for p in pts], [p[3] - p[1] for p in pts]],
                     marker="os^Dv"[k % 5], color=COLOURS[k % len(COLOURS)], capsize=3,
                     label=label)
    top.set_ylabel("P: probability of collision")
    top.grid(True, alpha=0.3)
    top.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.01, 1.0), frameon=False)
    top.set_title("P per job (Wilson 95% intervals)", fontsize=9)
    bottom.axhline(0, color="black", lw=0.8)
    for k, (name, rows) in enumerate(contrasts.items()):
        x = [number(r["D0"]) for r in rows]
        d = [number(r["p_diff"]) for r in rows]
        lo = [number(r["p_diff_lo"]) for r in rows]
        hi = [number(r["p_diff_hi"]) for r in rows]
        off = (k - (len(contrasts) - 1) / 2) * 0.06
        bottom.errorbar([v + off for v in x], d, yerr=[[d[i] - lo[i] for i in range(len(d))],
                                                       [hi[i] - d[i] for i in range(len(d))]],
                        marker="o", color=COLOURS[k % len(COLOURS)], capsize=3,
                        label=sweep_labels.short("%s - %s" % (rows[0]["a_label"], rows[0]["b_label"])))
        margin = number(rows[0]["p_margin"])
        if margin is not None and k == 0:
            bottom.axhspan(-margin, margin, color="tab:green", alpha=0.12, lw=0,
                           label="margin +-%g" % margin)
    ns = sorted({int(r["n"]) for rows in contrasts.values() for r in rows})
    bottom.set_title("paired differences P_A - P_B on the same samples (Newcombe %g%%), n = %s, %s"
                     % (100 * (number(next(iter(contrasts.values()))[0]["confidence"]) or 0.95),
                        ns[0] if len(ns) == 1 else "%d..%d" % (ns[0], ns[-1]),
                        sweep_facts(summary)), fontsize=9)
    bottom.set_xlabel(X_LABEL)
    bottom.set_ylabel("P_A - P_B")
    bottom.grid(True, alpha=0.3)
    bottom.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.01, 1.0), frameon=False)
    fig.suptitle("Fig. 14: probability of collision, CACC vs CACC+, with the paired differences",
                 fontsize=10)
    fig.tight_layout(rect=(0, 0, 1, 0.96))
    add_setup_footnote(fig, summary)
    save(fig, out_dir, "fig14_P_benefit_paired", formats)


class SequentialTask:
    """A figure to draw (draw_sweep.py's Task, for this script run on its own)."""

    def __init__(self, name, draw, cost=1.0):
        self.name, self.draw, self.cost = name, draw, cost


def figure_tasks(sweep_dir, formats, Task=SequentialTask):
    """Every contrast figure of the folder, one Task each ([] without contrasts.csv)."""
    path = os.path.join(sweep_dir, "contrasts.csv")
    if not os.path.exists(path):
        return []
    summary = None
    spath = os.path.join(sweep_dir, "summary.json")
    if os.path.exists(spath):
        with open(spath) as f:
            summary = json.load(f)
    contrasts = by_contrast(read_csv(path))
    out_dir = figure_files.figures_dir(sweep_dir)
    tasks = [Task("contrast_%s" % name,
                  lambda name=name, rows=rows: contrast_figure(name, rows, summary, out_dir, formats))
             for name, rows in contrasts.items()]
    outputs = (summary or {}).get("outputs", [])
    table_path = os.path.join(sweep_dir, "table.csv")
    if "benefit_14_15" in outputs and os.path.exists(table_path):
        tasks.append(Task("fig14_P_benefit_paired",
                          lambda: fig14_paired(contrasts, read_csv(table_path), summary, out_dir,
                                               formats)))
    return tasks


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("sweep_dir")
    ap.add_argument("--formats", default="png,svg")
    args = ap.parse_args(argv)
    if not os.path.exists(os.path.join(args.sweep_dir, "contrasts.csv")):
        print("%s: no contrasts.csv (the sweep names no contrasts)" % args.sweep_dir)
        return 0
    figure_files.take_written()
    for task in figure_tasks(args.sweep_dir, [f for f in args.formats.split(",") if f]):
        task.draw()
    for w in figure_files.take_written():
        print(w)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
