#!/usr/bin/python3
"""Draws the paper's figures from a sweep's results folder.

Usage: /usr/bin/python3 scripts/plot_figures.py results/<sweep> [--formats png,svg]

Reads results/<sweep>/table.csv (the tidy table written by `platoon sweep`) with the csv module and
results/<sweep>/summary.json for the outputs the sweep asked for, and writes PNG and SVG files under
results/<sweep>/figures/:

  paper_figs_5_13    fig05_P_d2 .. fig13_S_d6: P, N and S against D0 for every r, one figure per
                     metric and d (Figs. 5-13 of the paper for d = 2, 4, 6 m)
  benefit_14_15      fig14_P_benefit, fig15_N_benefit: CACC (r = 1) at d = 4 and 6 m beside CACC+
                     (r = 2) at d = 2 and 4 m
  table1_comparison  table1: Table I (ours beside the paper's) as a figure, and
                     table1_comparison: N and S against D0, ours with 95% intervals, the paper's marked
  metrics_vs_D0      metrics_P, metrics_N, metrics_S: every job of the sweep, one line each

Error bars are the 95% intervals of the table (_lo, _hi; Wilson for P). Only matplotlib from Debian
(python3-matplotlib) is used, through the Agg backend.
"""

import argparse
import csv
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

matplotlib.rcParams["svg.hashsalt"] = "platoon"  # reproducible SVG ids

METRICS = {
    "P": ("p_collision", "P: probability of collision"),
    "N": ("expected_collisions", "N: expected number of collisions"),
    "S": ("severity", "S: relative velocity at impact (m/s)"),
}
X_LABEL = "D0: leader's maximum deceleration (m/s$^2$)"
PAPER_D = [2, 4, 6]
MARKERS = ["o", "s", "^", "D", "v", "P", "X", "*"]


def number(text):
    """A table cell as a float (None for empty or NA)."""
    if text is None or text == "" or text == "NA":
        return None
    try:
        return float(text)
    except ValueError:
        return None


def same(a, b):
    return a is not None and b is not None and abs(a - b) < 1e-9


def read_table(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def read_summary(path):
    try:
        with open(path) as f:
            return json.load(f)
    except (OSError, ValueError):
        return {}


def fmt_num(x):
    return ("%g" % x) if x is not None else "?"


def coordination_label(r):
    r = int(r)
    return "CACC (r = 1)" if r == 1 else "CACC+ (r = %d)" % r


class Series:
    """The rows of one job, sorted by D0."""

    def __init__(self, rows):
        self.rows = sorted(rows, key=lambda row: number(row["D0"]))
        first = self.rows[0]
        self.job_id = first["job_id"]
        self.r = number(first["r"])
        self.d = number(first["d"])
        self.coordination = first["coordination"]

    def xs(self):
        return [number(row["D0"]) for row in self.rows]

    def metric(self, key):
        mean = [number(row[key]) for row in self.rows]
        lo = [number(row[key + "_lo"]) for row in self.rows]
        hi = [number(row[key + "_hi"]) for row in self.rows]
        return mean, lo, hi


def jobs_of(rows):
    by_job = {}
    order = []
    for row in rows:
        jid = row["job_id"]
        if jid not in by_job:
            by_job[jid] = []
            order.append(jid)
        by_job[jid].append(row)
    return [Series(by_job[j]) for j in order]


def other_varying(summary, job_id, skip):
    """' (kv=0.5)': the varying fields of a job other than those the figure already names."""
    for job in summary.get("jobs", []):
        if job.get("id") == job_id:
            parts = ["%s=%s" % (k, v) for k, v in sorted(job.get("varying", {}).items()) if k not in skip]
            return (" (" + ", ".join(parts) + ")") if parts else ""
    return ""


def draw_series(ax, series, key, label, index):
    mean, lo, hi = series.metric(key)
    xs = series.xs()
    err_lo = [max(0.0, m - l) if (m is not None and l is not None) else 0 for m, l in zip(mean, lo)]
    err_hi = [max(0.0, h - m) if (m is not None and h is not None) else 0 for m, h in zip(mean, hi)]
    ax.errorbar(xs, mean, yerr=[err_lo, err_hi], marker=MARKERS[index % len(MARKERS)], markersize=4,
                capsize=3, linewidth=1.2, label=label)


def save(fig, out_dir, stem, formats, written):
    for ext in formats:
        path = os.path.join(out_dir, stem + "." + ext)
        meta = {"Date": None} if ext == "svg" else ({"Software": None} if ext == "png" else None)
        fig.savefig(path, dpi=150, bbox_inches="tight", metadata=meta)
        written.append(path)
    plt.close(fig)


def new_axes(title, metric):
    fig, ax = plt.subplots(figsize=(6.4, 4.4))
    ax.set_title(title)
    ax.set_xlabel(X_LABEL)
    ax.set_ylabel(METRICS[metric][1])
    ax.grid(True, alpha=0.3)
    if metric == "P":
        ax.set_ylim(-0.03, 1.03)
    return fig, ax


def figs_5_13(jobs, summary, out_dir, formats, written):
    cacc = [s for s in jobs if s.coordination == "cacc"]
    ds = sorted({s.d for s in cacc})
    for d in ds:
        at_d = sorted([s for s in cacc if same(s.d, d)], key=lambda s: (s.r, s.job_id))
        for m_index, metric in enumerate(["P", "N", "S"]):
            key = METRICS[metric][0]
            paper_index = next((i for i, pd in enumerate(PAPER_D) if same(pd, d)), None)
            if paper_index is not None:
                n = 5 + 3 * paper_index + m_index
                stem = "fig%02d_%s_d%s" % (n, metric, fmt_num(d))
                title = "Fig. %d: %s, d = %s m" % (n, METRICS[metric][1].split(":")[1].split("(")[0].strip(), fmt_num(d))
            else:
                stem = "%s_d%s" % (metric, fmt_num(d))
                title = "%s, d = %s m" % (METRICS[metric][1].split(":")[1].split("(")[0].strip(), fmt_num(d))
            fig, ax = new_axes(title, metric)
            for i, s in enumerate(at_d):
                label = "%s, d = %s m%s" % (coordination_label(s.r), fmt_num(d),
                                            other_varying(summary, s.job_id, {"r", "d"}))
                draw_series(ax, s, key, label, i)
            ax.legend(fontsize=8)
            save(fig, out_dir, stem, formats, written)


def benefit_14_15(jobs, summary, out_dir, formats, written):
    wanted = [(1, 4), (1, 6), (2, 2), (2, 4)]
    picked = []
    for r, d in wanted:
        match = [s for s in jobs if s.coordination == "cacc" and same(s.r, r) and same(s.d, d)]
        if match:
            picked.append(match[0])
        else:
            print("plot_figures: no job with r = %d, d = %d m for Figs. 14-15" % (r, d), file=sys.stderr)
    if not picked:
        return
    for n, metric in [(14, "P"), (15, "N")]:
        title = "Fig. %d: %s, CACC beside CACC+" % (n, METRICS[metric][1].split(":")[1].split("(")[0].strip())
        fig, ax = new_axes(title, metric)
        for i, s in enumerate(picked):
            label = "%s, d = %s m" % (coordination_label(s.r), fmt_num(s.d))
            draw_series(ax, s, METRICS[metric][0], label, i)
        ax.legend(fontsize=8)
        save(fig, out_dir, "fig%d_%s_benefit" % (n, metric), formats, written)


def read_comparison(sweep_dir):
    path = os.path.join(sweep_dir, "comparison.csv")
    if not os.path.exists(path):
        return None
    out = {}
    for row in read_table(path):
        out[(round(number(row["D0"]), 6), row["metric"])] = row
    return out


def table1(jobs, sweep_dir, out_dir, formats, written):
    none = [s for s in jobs if s.coordination == "none"]
    if not none:
        print("plot_figures: no job without coordination for Table I", file=sys.stderr)
        return
    s = next((j for j in none if same(j.d, 6)), none[0])
    comparison = read_comparison(sweep_dir)
    header = ["D0 (m/s$^2$)", "P ours", "N ours", "S ours (m/s)"]
    if comparison:
        header = ["D0 (m/s$^2$)", "P paper", "P ours", "N paper", "N ours", "z(N)", "S paper", "S ours", "z(S)"]
    cells = []
    for row in s.rows:
        D0 = number(row["D0"])
        p, n, sv = (number(row[METRICS[m][0]]) for m in ["P", "N", "S"])
        nse, sse = number(row["expected_collisions_se"]), number(row["severity_se"])
        if comparison:
            c = {m: comparison.get((round(D0, 6), m)) for m in ["P", "N", "S"]}
            paper = {m: (number(c[m]["paper"]) if c[m] else None) for m in c}
            z = {m: (number(c[m]["diff_in_combined_se"]) if c[m] else None) for m in c}
            cells.append(["%.2f" % D0, fmt4(paper["P"]), "%.4f" % p, fmt4(paper["N"]), "%.4f ± %.3f" % (n, nse),
                          fmtz(z["N"]), fmt4(paper["S"]), "%.4f ± %.3f" % (sv, sse), fmtz(z["S"])])
        else:
            cells.append(["%.2f" % D0, "%.4f" % p, "%.4f ± %.3f" % (n, nse), "%.4f ± %.3f" % (sv, sse)])
    fig, ax = plt.subplots(figsize=(1.25 * len(header) + 0.5, 0.26 * len(cells) + 0.9))
    ax.axis("off")
    tab = ax.table(cellText=cells, colLabels=header, loc="center", cellLoc="center")
    tab.auto_set_font_size(False)
    tab.set_fontsize(8)
    tab.scale(1, 1.25)
    ax.set_title("Table I: safety metrics without coordination, d = %s m (n = %s; ± one standard error)"
                 % (fmt_num(s.d), s.rows[0]["samples"]), fontsize=9)
    save(fig, out_dir, "table1", formats, written)

    fig, axes = plt.subplots(1, 2, figsize=(11, 4.2))
    for ax, metric in zip(axes, ["N", "S"]):
        key = METRICS[metric][0]
        ax.set_xlabel(X_LABEL)
        ax.set_ylabel(METRICS[metric][1])
        ax.grid(True, alpha=0.3)
        draw_series(ax, s, key, "ours (95% interval)", 0)
        if comparison:
            xs, ys = [], []
            for x in s.xs():
                c = comparison.get((round(x, 6), metric))
                if c:
                    xs.append(x)
                    ys.append(number(c["paper"]))
            ax.plot(xs, ys, "x", color="black", markersize=7, label="paper (Table I)")
        ax.set_title("Table I, %s: no coordination, d = %s m" % (metric, fmt_num(s.d)))
        ax.legend(fontsize=8)
    save(fig, out_dir, "table1_comparison", formats, written)


def fmt4(x):
    return "%.4f" % x if x is not None else "-"


def fmtz(x):
    if x is None or (isinstance(x, float) and math.isnan(x)):
        return "-"
    return "%+.2f" % x


def metrics_vs_D0(jobs, summary, out_dir, formats, written):
    for metric in ["P", "N", "S"]:
        fig, ax = new_axes("%s against D0, every job" % metric, metric)
        for i, s in enumerate(jobs):
            label = other_varying(summary, s.job_id, set()).strip(" ()") or s.job_id
            draw_series(ax, s, METRICS[metric][0], label, i)
        ax.legend(fontsize=7, ncol=2 if len(jobs) > 6 else 1)
        save(fig, out_dir, "metrics_%s" % metric, formats, written)


def main(argv):
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("sweep_dir", help="results/<sweep>, holding table.csv and summary.json")
    parser.add_argument("--formats", default="png,svg", help="comma-separated file types (png,svg)")
    args = parser.parse_args(argv)
    table_path = os.path.join(args.sweep_dir, "table.csv")
    if not os.path.exists(table_path):
        print("plot_figures: %s not found: run `platoon sweep` first" % table_path, file=sys.stderr)
        return 2
    rows = read_table(table_path)
    if not rows:
        print("plot_figures: %s has no rows" % table_path, file=sys.stderr)
        return 2
    summary = read_summary(os.path.join(args.sweep_dir, "summary.json"))
    outputs = summary.get("outputs") or ["metrics_vs_D0"]
    formats = [f for f in args.formats.split(",") if f]
    out_dir = os.path.join(args.sweep_dir, "figures")
    os.makedirs(out_dir, exist_ok=True)
    jobs = jobs_of(rows)
    written = []
    if "paper_figs_5_13" in outputs:
        figs_5_13(jobs, summary, out_dir, formats, written)
    if "benefit_14_15" in outputs:
        benefit_14_15(jobs, summary, out_dir, formats, written)
    if "table1_comparison" in outputs:
        table1(jobs, args.sweep_dir, out_dir, formats, written)
    if "metrics_vs_D0" in outputs:
        metrics_vs_D0(jobs, summary, out_dir, formats, written)
    print("plot_figures: wrote %d files under %s" % (len(written), out_dir), file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
