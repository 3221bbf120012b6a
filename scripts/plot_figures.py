#!/usr/bin/python3
"""Draws a sweep's figures from its results folder.

Usage: /usr/bin/python3 scripts/plot_figures.py results/<sweep> [--formats png,svg]

Reads results/<sweep>/table.csv (the tidy table written by `platoon sweep`) with the csv module,
results/<sweep>/summary.json (the outputs and "figures" the sweep asked for, the jobs) and the job
files jobs/<id>.json (the collision histograms), and writes PNG and SVG files under
results/<sweep>/figures/:

  paper_figs_5_13    fig05_P_d2 .. fig13_S_d6: P, N and S against D0 for every r, one figure per
                     metric and d (Figs. 5-13 of the paper for d = 2, 4, 6 m), and
                     S_given_collision_d2 ..: the mean severity over the colliding samples
  benefit_14_15      fig14_P_benefit, fig15_N_benefit: CACC (r = 1) at d = 4 and 6 m beside CACC+
                     (r = 2) at d = 2 and 4 m
  table1_comparison  table1: Table I (ours beside the paper's) as a figure, and
                     table1_comparison: N and S against D0, ours with 95% intervals, the paper's marked
  metrics_vs_D0      metrics_P, metrics_N, metrics_S, metrics_S_given_collision: every job against
                     D0; past six jobs one panel per value of the slower fields (metrics_P_2, ...
                     when more than nine panels)
  (always)           distributions_1, ...: per job (six a page) the histograms of the collision
                     times and impact speeds, a line per D0; at most four pages (the first 24
                     jobs; table.csv's quantile columns hold every job)
  "figures"          <name>: the sweep's own line figures and maps (docs/SWEEPS.md)

Every figure states n, the seed, the intervals drawn (95% Wilson for crude P, 95% normal for
importance-sampled P and for N and S) and the parameters that are the same in all of its rows.
Only matplotlib and numpy from Debian (python3-matplotlib) are used, through the Agg backend.
"""

import argparse
import csv
import json
import math
import os
import sys
import textwrap

from plot_setup import matplotlib, plt  # exits 3 without matplotlib (a warning)
import figure_files  # noqa: E402
import sweep_labels  # noqa: E402
import numpy as np  # noqa: E402

METRIC_KEYS = {"P": "p_collision", "N": "expected_collisions", "S": "severity",
               "Sc": "severity_given_collision"}
METRIC_LABELS = {
    "p_collision": "P: probability of collision",
    "expected_collisions": "N: expected number of collisions",
    "severity": "S: relative velocity at impact (m/s),\nmean over all samples (0 without collision)",
    "severity_given_collision": "S given a collision: relative velocity\nat impact (m/s), mean over colliding samples",
}
METRIC_SHORT = {"p_collision": "P", "expected_collisions": "N", "severity": "S",
                "severity_given_collision": "S given a collision"}
INTERVALS = ("error bars: 95% Wilson score interval for P; 95% normal interval (estimate -/+ 1.96 se) "
             "for N, S and S given a collision")
X_LABEL = "D0: leader's maximum deceleration (m/s$^2$)"
PAPER_D = [2, 4, 6]
PAPER_GAINS = (0.92, 0.03)  # the paper's kv, kp
MARKERS = ["o", "s", "^", "D", "v", "P", "X", "*", "<", ">", "h", "p"]
JOBS_PER_PAGE = 6
# At most this many pages of distributions_* per sweep (the first jobs of the plan).
MAX_DISTRIBUTION_PAGES = 4
PANELS_PER_PAGE = 9


# ----------------------------------------------------------------------------------------------
# Reading

def number(text):
    """A table cell as a float (None for empty, NA or text)."""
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


def read_json(path):
    try:
        with open(path) as f:
            return json.load(f)
    except (OSError, ValueError):
        return {}


def fmt_num(x):
    return ("%g" % x) if x is not None else "?"


def cell_text(text):
    """A cell as it reads in a label: numbers in %g, text as is."""
    x = number(text)
    return fmt_num(x) if x is not None else (text if text else "-")


def sort_key(text):
    """Cells sorted as numbers when they are, else as text (empty last)."""
    x = number(text)
    return (0, x, "") if x is not None else (1, 0.0, text or "~")


def coordination_label(r):
    r = int(r)
    return "CACC (r = 1)" if r == 1 else "CACC+ (r = %d)" % r


# ----------------------------------------------------------------------------------------------
# What every figure says: n, seed, intervals, fixed parameters

class Context:
    """The sweep: its table's header, summary and the fields a footnote may name."""

    def __init__(self, sweep_dir, rows, summary):
        self.sweep_dir = sweep_dir
        self.rows = rows
        self.summary = summary
        self.columns = list(rows[0].keys()) if rows else []
        self.fields = summary.get("figure_fields") or []
        self.name = summary.get("name", os.path.basename(os.path.normpath(sweep_dir)))
        self.dictionary = sweep_labels.read_dictionary(sweep_dir)
        #: Every field that differs from its default (summary.json's "setup"); None in a summary
        #: written before it existed.
        self.setup = summary.get("setup")
        #: The threshold target ("at_most" or "at_least", P0), drawn on every P axis; or None.
        self.threshold = threshold_target(summary)

    def label(self, field):
        """An axis label with its unit from the data dictionary ("time between V2V broadcasts
        (s)"), for a figure FIELD {"field", "column"}."""
        return sweep_labels.axis_label(field["column"], self.dictionary, field["field"])

    def value(self, field, cell):
        """"standstill spacing d = 4 m": a FIELD and a cell, labelled from the dictionary (facet
        titles)."""
        return sweep_labels.value_label(field["column"], self.dictionary, field["field"],
                                        cell_text(cell))

    def field_label(self, path):
        """The axis label of a field path ("d: standstill spacing (m)")."""
        return sweep_labels.axis_label(figure_column(path), self.dictionary, path)

    def unit_label(self, job_id, fields):
        """"d = 4 m, r = 2": a job's values of `fields` with their units (legend entries)."""
        v = job_varying(self.summary, job_id)
        return ", ".join(sweep_labels.value_label(figure_column(f), self.dictionary, f,
                                                  value_text(v.get(f)), short=True)
                         for f in fields)

    def has(self, column):
        return column in self.columns


def threshold_target(summary):
    """(side, P0) of the sweep's threshold target (summary.json's "threshold"), or None."""
    target = summary.get("threshold") or {}
    for side in ("at_most", "at_least"):
        if isinstance(target.get(side), (int, float)):
            return side, float(target[side])
    return None


def scale_metric_axis(ctx, ax, key, rows):
    """A P axis scaled to the data and its intervals (0.042..0.051 is not drawn flat on 0..1),
    with a threshold target's P0 drawn as a dashed line and kept in view."""
    if key != "p_collision" or ax.get_yscale() == "log":
        return
    values = []
    for row in rows:
        for column in ("p_collision", "p_collision_lo", "p_collision_hi"):
            x = number(row.get(column))
            if x is not None and math.isfinite(x):
                values.append(x)
    if ctx.threshold:
        side, p0 = ctx.threshold
        values.append(p0)
        ax.axhline(p0, color="black", linestyle="--", linewidth=0.9, zorder=1,
                   label="P0 = %g (P %s P0 sought)" % (p0, "<=" if side == "at_most" else ">="))
    if not values:
        return
    lo, hi = min(values), max(values)
    if hi - lo > 0.5:
        ax.set_ylim(-0.03, 1.03)
        return
    pad = max(0.08 * (hi - lo), 0.002)
    ax.set_ylim(max(-0.03, lo - pad), min(1.03, hi + pad))


def constant(rows, column):
    values = {row.get(column) for row in rows}
    if len(values) == 1:
        v = values.pop()
        return v if v not in (None, "") else None
    return None


def precision_target(rows):
    """The precision target that chose the rows' n ({metric, halfwidth, confidence, cap}), or None.

    Under a target, table.csv's samples is each row's n and every _lo/_hi is the anytime-valid
    confidence sequence (docs/SWEEPS.md); precision_max_samples holds the cap."""
    caps = {number(r.get("precision_max_samples")) for r in rows} - {None}
    if not caps:
        return None
    return {"metric": constant(rows, "precision_metric"),
            "halfwidth": constant(rows, "precision_halfwidth"),
            "confidence": number(constant(rows, "precision_confidence")) or 0.95,
            "cap": max(caps)}


def importance_share(rows):
    """'none', 'some' or 'all': how many rows are importance-sampled (sampling_method; a blank
    cell is the default, crude). Their P interval is normal (weighted mean -/+ 1.96 se), not
    Wilson's."""
    weighted = sum(1 for r in rows if r.get("sampling_method") == "importance")
    if weighted == 0:
        return "none"
    return "all" if weighted == len(rows) else "some"


def interval_name(rows, metric, threshold=None):
    """The interval the rows' _lo/_hi of metric are, as a footnote names it (`threshold`: the
    sweep's threshold target, summary.json's "threshold", under which every _lo/_hi is its
    sequence)."""
    target = precision_target(rows)
    if target:
        return "%g%% anytime-valid confidence sequence" % (100 * target["confidence"])
    if threshold:
        return "%g%% anytime-valid confidence sequence" % (100 * (threshold.get("confidence") or 0.95))
    if metric != "p_collision":
        return "95% normal interval"
    return {"none": "95% Wilson interval",
            "some": "95% Wilson interval (crude rows) or normal interval (importance-sampled rows)",
            "all": "95% normal interval (importance-weighted estimate -/+ 1.96 se)"}[
                importance_share(rows)]


def default_intervals(rows):
    """The footnote's error-bar sentence for rows without a precision target: Wilson for crude
    P, normal for importance-sampled P and for N, S and S given a collision."""
    share = importance_share(rows)
    if share == "none":
        return INTERVALS
    if share == "all":
        return ("error bars: 95% normal interval (estimate -/+ 1.96 se of the importance-weighted "
                "mean) for P, N, S and S given a collision")
    return ("error bars: P: 95% Wilson score interval for crude Monte Carlo, 95% normal interval "
            "(estimate -/+ 1.96 se of the weighted mean) for importance sampling; 95% normal "
            "interval for N, S and S given a collision")


def footnote(ctx, rows, shown=(), intervals=INTERVALS, extra=None):
    """n, seed, the intervals and every field of the setup (those that differ from their
    defaults) the figure does not show, with its values in the plotted rows."""
    ns = sorted({number(r.get("samples")) for r in rows if number(r.get("samples")) is not None})
    seeds = sorted({r.get("seed") for r in rows if r.get("seed")})
    if len(ns) == 1:
        n_text = "n = %d samples per point" % ns[0]
    elif ns:
        n_text = "n = %d to %d samples per point" % (ns[0], ns[-1])
    else:
        n_text = "n unknown"
    target = precision_target(rows)
    threshold = ctx.summary.get("threshold") if ctx.threshold else None
    if target:
        n_text += (" (chosen per point by a precision target: %s half-width %s, at most %d)"
                   % (target["metric"] or "?", target["halfwidth"] or "?", target["cap"]))
        if intervals is INTERVALS:
            intervals = ("error bars: %s (valid at the n the target chose, unlike a fixed-n "
                         "Wilson or normal interval)" % interval_name(rows, None))
    elif threshold:
        side, p0 = ctx.threshold
        n_text += (" (chosen per point by a threshold target: P %s %g at %g%%, at most %s)"
                   % ("<=" if side == "at_most" else ">=", p0,
                      100 * (threshold.get("confidence") or 0.95), threshold.get("max_samples", "?")))
        if intervals is INTERVALS:
            intervals = ("error bars: %s (valid at the n the target chose, unlike a fixed-n "
                         "Wilson or normal interval)" % interval_name(rows, None, threshold))
    elif intervals is INTERVALS:
        intervals = default_intervals(rows)
    parts = ["%s; seed %s" % (n_text, ", ".join(seeds) if seeds else "?")]
    if intervals:
        parts.append(intervals)
    if extra:
        parts.append(extra)
    shown = set(shown)
    if ctx.threshold:
        parts.append("dashed line on P: the threshold target's P0 = %g" % ctx.threshold[1])
    if ctx.setup is not None:
        differing = setup_text(ctx, rows, shown)
        parts.append(("differs from the defaults: " + ", ".join(differing)) if differing else
                     "every field not shown at its default")
    else:  # a summary from before "setup": the fields the sweep file wrote
        fixed = []
        for entry in ctx.fields:
            column = entry.get("column")
            if column in shown or not ctx.has(column):
                continue
            v = constant(rows, column)
            if v is not None:
                fixed.append("%s = %s" % (entry.get("field", column), cell_text(v)))
        if fixed:
            parts.append("fixed: " + ", ".join(fixed))
    parts.append("sweep %s" % ctx.name)
    return ". ".join(parts) + "."


def setup_text(ctx, rows, shown):
    """Every field of the sweep's setup (summary.json: those that differ from their defaults)
    that the figure does not show, with its values in the figure's rows: "comms.mean_loss = 0.1"."""
    def values_in_rows(entry):
        column = entry.get("column") or ""
        if not (column and ctx.has(column)):
            return None  # no column (a spelling kept as written): the sweep's value
        cells = sorted({row.get(column) for row in rows} - {None, ""}, key=sort_key)
        return [number(c) if number(c) is not None else c for c in cells]
    return sweep_labels.setup_phrases(ctx.setup, shown, values_in_rows)


def add_footnote(fig, text, below_in=0.0):
    """The footnote under the figure, `below_in` inches lower (under a legend placed there)."""
    width_in, height_in = fig.get_size_inches()
    wrapped = "\n".join(textwrap.wrap(text, width=max(60, int(width_in * 17))))
    fig.text(0.0, -below_in / height_in, wrapped, ha="left", va="top", fontsize=6.5, color="0.25",
             transform=fig.transFigure)


def colours(n):
    """n colours that do not repeat: tab10 up to 10, else evenly spaced on a colormap."""
    if n <= 10:
        cmap = plt.get_cmap("tab10")
        return [cmap(i) for i in range(n)]
    cmap = plt.get_cmap("turbo") if "turbo" in plt.colormaps() else plt.get_cmap("viridis")
    return [cmap(i / (n - 1)) for i in range(n)]


def save(fig, out_dir, stem, formats):
    """The figure in each format under out_dir, written through figure_files (no link followed,
    unpredictable temporary names); figure_files records what was written."""
    figure_files.save_formats(
        fig, os.path.join(out_dir, stem), formats, dpi=150, bbox_inches="tight",
        metadata=lambda ext: {"Date": None} if ext == "svg" else (
            {"Software": None} if ext == "png" else None))
    plt.close(fig)


def legend_outside(ax_or_fig, handles=None, labels=None, title=None, fontsize=7):
    """A legend right of the axes (or of the figure), never over the data."""
    if handles is None:
        handles, labels = ax_or_fig.get_legend_handles_labels()
    if not handles:
        return
    labels = [sweep_labels.short(label) for label in labels]
    if title:
        title = sweep_labels.short(title, sweep_labels.AXIS_LABEL_CHARS)
    ncol = 1 if len(handles) <= 20 else 2
    if hasattr(ax_or_fig, "add_subplot"):  # a figure
        ax_or_fig.legend(handles, labels, loc="center left", bbox_to_anchor=(1.0, 0.5),
                         fontsize=fontsize, title=title, title_fontsize=fontsize, ncol=ncol,
                         frameon=False)
    else:
        ax_or_fig.legend(handles, labels, loc="upper left", bbox_to_anchor=(1.02, 1.0),
                         borderaxespad=0.0, fontsize=fontsize, title=title,
                         title_fontsize=fontsize, ncol=ncol, frameon=False)


# ----------------------------------------------------------------------------------------------
# Series against D0 (the paper's figures, metrics_vs_D0)

class Series:
    """The rows of one job, sorted by D0."""

    def __init__(self, rows):
        self.rows = sorted(rows, key=lambda row: number(row["D0"]))
        first = self.rows[0]
        self.job_id = first["job_id"]
        self.job_index = int(first.get("job_index") or 0)
        self.r = number(first.get("r"))
        self.d = number(first.get("d"))
        self.coordination = first.get("coordination")

    def xs(self):
        return [number(row["D0"]) for row in self.rows]


def metric_of(rows, key):
    mean = [number(row.get(key)) for row in rows]
    lo = [number(row.get(key + "_lo")) for row in rows]
    hi = [number(row.get(key + "_hi")) for row in rows]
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


def job_varying(summary, job_id):
    for job in summary.get("jobs", []):
        if job.get("id") == job_id:
            return job.get("varying", {})
    return {}


def value_text(v):
    if isinstance(v, float):
        return "%g" % v
    if isinstance(v, (dict, list)):
        return json.dumps(v, separators=(",", ":"))
    return str(v).lower() if isinstance(v, bool) else str(v)


def other_varying(summary, job_id, skip):
    """' (kv=0.5)': the varying fields of a job other than those the figure already names."""
    parts = ["%s=%s" % (k, value_text(v)) for k, v in sorted(job_varying(summary, job_id).items())
             if k not in skip]
    return (" (" + ", ".join(parts) + ")") if parts else ""


def errorbar(ax, xs, rows, key, label, colour, marker):
    mean, lo, hi = metric_of(rows, key)
    pts = [(x, m, l, h) for x, m, l, h in zip(xs, mean, lo, hi) if x is not None and m is not None]
    if not pts:
        return
    xs, mean, lo, hi = zip(*pts)
    err_lo = [max(0.0, m - l) if l is not None else 0 for m, l in zip(mean, lo)]
    err_hi = [max(0.0, h - m) if h is not None else 0 for m, h in zip(mean, hi)]
    ax.errorbar(xs, mean, yerr=[err_lo, err_hi], marker=marker, markersize=4, capsize=3,
                linewidth=1.2, label=label, color=colour)


def draw_series(ax, series, key, label, colour, index):
    errorbar(ax, series.xs(), series.rows, key, label, colour, MARKERS[index % len(MARKERS)])


def style_axes(ax, key, xlabel=X_LABEL, ylabel=True, log=()):
    """Labels and grid; `log` names the axes drawn on a log scale ("x", "y": zeros not drawn)."""
    ax.set_xlabel(xlabel)
    if ylabel:
        ax.set_ylabel(METRIC_LABELS[key], fontsize=8)
    ax.grid(True, alpha=0.3)
    if "x" in log:
        ax.set_xscale("log")
    if "y" in log:
        ax.set_yscale("log", nonpositive="mask")


def new_axes(title, key):
    fig, ax = plt.subplots(figsize=(6.4, 4.4))
    ax.set_title(title, fontsize=10)
    style_axes(ax, key)
    return fig, ax


def series_rows(series_list):
    return [row for s in series_list for row in s.rows]


def figs_5_13(ctx, jobs, out_dir, formats, Task):
    cacc = [s for s in jobs if s.coordination == "cacc"]
    ds = sorted({s.d for s in cacc if s.d is not None})
    summary = ctx.summary
    tasks = []
    for d in ds:
        at_d = sorted([s for s in cacc if same(s.d, d)], key=lambda s: (s.r, s.job_index))
        paper_index = next((i for i, pd in enumerate(PAPER_D) if same(pd, d)), None)
        for m_index, metric in enumerate(["P", "N", "S", "Sc"]):
            key = METRIC_KEYS[metric]
            what = METRIC_SHORT[key]
            if metric == "Sc":
                stem = "S_given_collision_d%s" % fmt_num(d)
                title = "S given a collision (the paper draws S), d = %s m" % fmt_num(d)
            elif paper_index is not None:
                n = 5 + 3 * paper_index + m_index
                stem = "fig%02d_%s_d%s" % (n, metric, fmt_num(d))
                title = "Fig. %d: %s against D0, d = %s m" % (n, what, fmt_num(d))
            else:
                stem = "%s_d%s" % (metric, fmt_num(d))
                title = "%s against D0, d = %s m" % (what, fmt_num(d))

            def draw(at_d=at_d, key=key, stem=stem, title=title):
                fig, ax = new_axes(title, key)
                cs = colours(len(at_d))
                for i, s in enumerate(at_d):
                    label = "%s%s" % (coordination_label(s.r),
                                      other_varying(summary, s.job_id, {"r", "d"}))
                    draw_series(ax, s, key, label, cs[i], i)
                scale_metric_axis(ctx, ax, key, series_rows(at_d))
                legend_outside(ax)
                add_footnote(fig, footnote(ctx, series_rows(at_d), shown={"r", "d"}))
                save(fig, out_dir, stem, formats)
            tasks.append(Task(stem, draw))
    return tasks


def benefit_14_15(ctx, jobs, out_dir, formats, Task):
    wanted = [(1, 4), (1, 6), (2, 2), (2, 4)]
    picked = []
    for r, d in wanted:
        match = [s for s in jobs if s.coordination == "cacc" and same(s.r, r) and same(s.d, d)]
        if match:
            picked.append(match[0])
        else:
            print("plot_figures: no job with r = %d, d = %d m for Figs. 14-15" % (r, d), file=sys.stderr)
    if not picked:
        return []
    tasks = []
    for n, metric in [(14, "P"), (15, "N")]:
        def draw(n=n, metric=metric):
            key = METRIC_KEYS[metric]
            title = "Fig. %d: %s against D0, CACC beside CACC+" % (n, METRIC_SHORT[key])
            fig, ax = new_axes(title, key)
            cs = colours(len(picked))
            for i, s in enumerate(picked):
                label = "%s, d = %s m" % (coordination_label(s.r), fmt_num(s.d))
                draw_series(ax, s, key, label, cs[i], i)
            scale_metric_axis(ctx, ax, key, series_rows(picked))
            legend_outside(ax)
            add_footnote(fig, footnote(ctx, series_rows(picked), shown={"r", "d"}))
            save(fig, out_dir, "fig%d_%s_benefit" % (n, metric), formats)
        tasks.append(Task("fig%d_%s_benefit" % (n, metric), draw))
    return tasks


def read_comparison(sweep_dir):
    path = os.path.join(sweep_dir, "comparison.csv")
    if not os.path.exists(path):
        return None
    out = {}
    for row in read_table(path):
        out[(round(number(row["D0"]), 6), row["metric"])] = row
    return out


def fmt4(x):
    return "%.4f" % x if x is not None else "-"


def fmtz(x):
    if x is None or (isinstance(x, float) and math.isnan(x)):
        return "-"
    return "%+.2f" % x


def table1(ctx, jobs, out_dir, formats, Task):
    none = [s for s in jobs if s.coordination == "none"]
    if not none:
        print("plot_figures: no job without coordination for Table I", file=sys.stderr)
        return []
    s = next((j for j in none if same(j.d, 6)), none[0])
    return [Task("table1", lambda: table1_table(ctx, s, out_dir, formats)),
            Task("table1_comparison", lambda: table1_comparison(ctx, s, out_dir, formats))]


def table1_table(ctx, s, out_dir, formats):
    comparison = read_comparison(ctx.sweep_dir)
    header = ["D0 (m/s$^2$)", "P ours", "N ours", "S ours (m/s)"]
    if comparison:
        header = ["D0 (m/s$^2$)", "P paper", "P ours", "N paper", "N ours", "z(N)", "S paper", "S ours", "z(S)"]
    cells = []
    for row in s.rows:
        D0 = number(row["D0"])
        p, n, sv = (number(row[METRIC_KEYS[m]]) for m in ["P", "N", "S"])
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
    ax.set_title("Table I: safety metrics without coordination, d = %s m (± one standard error; "
                 "S is the mean over all samples, 0 without collision)" % fmt_num(s.d), fontsize=9)
    add_footnote(fig, footnote(ctx, s.rows, shown={"d"}, intervals="± is one standard error; z is "
                               "(ours - paper) in combined standard errors"))
    save(fig, out_dir, "table1", formats)


def table1_comparison(ctx, s, out_dir, formats):
    comparison = read_comparison(ctx.sweep_dir)
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.2))
    for ax, metric in zip(axes, ["N", "S"]):
        key = METRIC_KEYS[metric]
        style_axes(ax, key)
        draw_series(ax, s, key, "ours (95% interval)", colours(2)[0], 0)
        if comparison:
            xs, ys = [], []
            for x in s.xs():
                c = comparison.get((round(x, 6), metric))
                if c:
                    xs.append(x)
                    ys.append(number(c["paper"]))
            ax.plot(xs, ys, "x", color="black", markersize=7, label="paper (Table I)")
        ax.set_title("Table I, %s: no coordination, d = %s m" % (metric, fmt_num(s.d)), fontsize=10)
    legend_outside(fig, *axes[1].get_legend_handles_labels())
    fig.tight_layout()
    add_footnote(fig, footnote(ctx, s.rows, shown={"d"}))
    save(fig, out_dir, "table1_comparison", formats)


def varying_units(summary):
    """The sweep's axes and groups (D0 left out) as lists of fields, in the file's order."""
    sweep = summary.get("sweep") or {}
    units = []
    for axis in sweep.get("axes") or []:
        if axis.get("field") != "D0":
            units.append([axis.get("field")])
    for group in sweep.get("groups") or []:
        units.append(list(group.get("fields") or []))
    return units


def unit_label(summary, job_id, fields):
    v = job_varying(summary, job_id)
    return ", ".join("%s = %s" % (f, value_text(v.get(f))) for f in fields)


def metrics_vs_D0(ctx, jobs, out_dir, formats, Task):
    summary = ctx.summary
    units = [u for u in varying_units(summary) if u]
    if len(jobs) <= JOBS_PER_PAGE or not units:
        colour_fields, panel_fields = [f for u in units for f in u], []
    else:
        # The fastest axis (or group) colours the lines; the slower ones make the panels.
        colour_fields = units[-1]
        panel_fields = [f for u in units[:-1] for f in u]
    panels = {}
    order = []
    for s in jobs:
        key = ctx.unit_label(s.job_id, panel_fields) if panel_fields else ""
        if key not in panels:
            panels[key] = []
            order.append(key)
        panels[key].append(s)
    line_keys = []
    for s in jobs:
        k = ctx.unit_label(s.job_id, colour_fields) if colour_fields else s.job_id
        if k not in line_keys:
            line_keys.append(k)
    cs = colours(len(line_keys))
    pages = [order[i:i + PANELS_PER_PAGE] for i in range(0, len(order), PANELS_PER_PAGE)]
    shown = {figure_column(f) for f in colour_fields + panel_fields}
    legend_title = "; ".join(ctx.field_label(f) for f in colour_fields) if colour_fields else "job"

    def draw(metric, page_index, page):
        key = METRIC_KEYS[metric]
        ncols = min(3, len(page))
        nrows = int(math.ceil(len(page) / ncols))
        fig, axes = plt.subplots(nrows, ncols, figsize=(4.6 * ncols, 3.4 * nrows + 0.4),
                                 squeeze=False, sharex=True, sharey=True)
        handles = {}
        plotted = []
        for p_index, panel in enumerate(page):
            ax = axes[p_index // ncols][p_index % ncols]
            for s in panels[panel]:
                k = ctx.unit_label(s.job_id, colour_fields) if colour_fields else s.job_id
                i = line_keys.index(k)
                draw_series(ax, s, key, k, cs[i], i)
                plotted.extend(s.rows)
            style_axes(ax, key, xlabel=X_LABEL if p_index // ncols == nrows - 1 else "",
                       ylabel=p_index % ncols == 0)
            if panel:
                ax.set_title(sweep_labels.short(panel, 50), fontsize=9)
            for h, label in zip(*ax.get_legend_handles_labels()):
                handles.setdefault(label, h)
        scale_metric_axis(ctx, axes[0][0], key, plotted)  # the axes share y
        for p_index in range(len(page), nrows * ncols):
            axes[p_index // ncols][p_index % ncols].axis("off")
        title = "%s against D0, every job" % METRIC_SHORT[key]
        if len(pages) > 1:
            title += " (panels %d-%d of %d)" % (page_index * PANELS_PER_PAGE + 1,
                                                page_index * PANELS_PER_PAGE + len(page), len(order))
        fig.suptitle(title, fontsize=11)
        fig.tight_layout()
        labels = [k for k in line_keys if k in handles]
        legend_outside(fig, [handles[k] for k in labels], labels, title=legend_title)
        add_footnote(fig, footnote(ctx, plotted, shown=shown))
        save(fig, out_dir, metrics_stem(metric, page_index), formats)

    return [Task(metrics_stem(metric, page_index),
                 lambda m=metric, k=page_index, p=page: draw(m, k, p))
            for metric in ["P", "N", "S", "Sc"] for page_index, page in enumerate(pages)]


def metrics_stem(metric, page_index):
    stem = "metrics_%s" % ("S_given_collision" if metric == "Sc" else metric)
    return stem + ("_%d" % (page_index + 1) if page_index > 0 else "")


FIELD_COLUMNS = {}


def figure_column(field):
    """The table column of a field path (from summary.json's figure_fields), else the path's
    last part with dots as underscores."""
    return FIELD_COLUMNS.get(field, field.replace(".", "_"))


# ----------------------------------------------------------------------------------------------
# Distributions of the collisions

def job_histograms(sweep_dir, summary, job_id):
    """[(D0, n, time histogram, speed histogram)] from jobs/<id>.json."""
    doc = read_json(os.path.join(sweep_dir, "jobs", job_id + ".json"))
    out = []
    for entry in doc.get("results", []):
        tally = entry.get("tally", {})
        out.append((entry.get("D0"), tally.get("samples", 0), tally.get("collision_time_s", {}),
                    tally.get("impact_speed_mps", {})))
    return out


def step_histogram(ax, hist, n, colour):
    bins = hist.get("bins") or []
    if not bins or not n:
        return False
    width = hist.get("width", 1.0)
    origin = hist.get("origin", 0.0)
    lo, hi = bins[0][0], bins[-1][0]
    counts = dict((b, c) for b, c in bins)
    edges = [origin + width * b for b in range(lo, hi + 2)]
    values = [counts.get(b, 0) / n for b in range(lo, hi + 1)]
    ax.stairs(values, edges, color=colour, linewidth=1.0)
    return True


def distributions(ctx, jobs, out_dir, formats, Task):
    summary = ctx.summary
    D0s = sorted({number(r["D0"]) for r in ctx.rows if number(r["D0"]) is not None})
    if not jobs or not D0s:
        return []
    cmap = plt.get_cmap("viridis")
    norm = matplotlib.colors.Normalize(vmin=min(D0s), vmax=max(D0s) if max(D0s) > min(D0s) else min(D0s) + 1)
    pages = [jobs[i:i + JOBS_PER_PAGE] for i in range(0, len(jobs), JOBS_PER_PAGE)]
    if len(pages) > MAX_DISTRIBUTION_PAGES:
        # A map of hundreds of jobs would give hundreds of pages: the first ones show the shapes,
        # and the quantile columns of table.csv hold every job's distribution.
        print("plot_figures: distributions of the first %d of %d jobs (the quantile columns of "
              "table.csv hold every job)" % (MAX_DISTRIBUTION_PAGES * JOBS_PER_PAGE, len(jobs)),
              file=sys.stderr)
        pages = pages[:MAX_DISTRIBUTION_PAGES]

    def draw(page_index, page):
        fig, axes = plt.subplots(len(page), 2, figsize=(10, 2.1 * len(page) + 0.6), squeeze=False)
        for row_index, s in enumerate(page):
            ax_t, ax_v = axes[row_index]
            any_drawn = False
            for D0, n, ht, hv in job_histograms(ctx.sweep_dir, summary, s.job_id):
                colour = cmap(norm(D0))
                any_drawn |= step_histogram(ax_t, ht, n, colour)
                step_histogram(ax_v, hv, n, colour)
            label = other_varying(summary, s.job_id, set()).strip(" ()") or "job %s" % s.job_id
            ax_t.set_title(sweep_labels.short(label, 70), fontsize=8, loc="left")
            for ax in (ax_t, ax_v):
                ax.grid(True, alpha=0.3)
                ax.tick_params(labelsize=7)
                if not any_drawn:
                    ax.text(0.5, 0.5, "no collisions", ha="center", va="center", transform=ax.transAxes,
                            fontsize=8, color="0.4")
            ax_t.set_ylabel("collisions per sample\nper bin", fontsize=7)
            if row_index == len(page) - 1:
                ax_t.set_xlabel("time of a collision (s), 0.1 s bins", fontsize=8)
                ax_v.set_xlabel("relative velocity at impact (m/s), 0.25 m/s bins", fontsize=8)
        fig.suptitle("Distributions of the collisions, every link pooled (jobs %d-%d of %d)"
                     % (page_index * JOBS_PER_PAGE + 1, page_index * JOBS_PER_PAGE + len(page), len(jobs)),
                     fontsize=10)
        fig.tight_layout()
        if len(D0s) == 1:  # one value: a colour bar would invent a range around it
            handle = matplotlib.lines.Line2D([], [], color=cmap(norm(D0s[0])), linewidth=1.0)
            fig.legend([handle], ["D0 = %s m/s$^2$" % fmt_num(D0s[0])], loc="center left",
                       bbox_to_anchor=(1.0, 0.5), fontsize=8, frameon=False)
        else:
            mappable = matplotlib.cm.ScalarMappable(norm=norm, cmap=cmap)
            bar = fig.colorbar(mappable, ax=axes.ravel().tolist(), location="right", shrink=0.8,
                               pad=0.02)
            bar.set_label("D0 (m/s$^2$): one line per D0", fontsize=8)
        rows = series_rows(page)
        add_footnote(fig, footnote(ctx, rows, shown=set(), intervals="bin counts divided by n, so "
                                   "the bars of a line sum to N (collisions per sample); exact counts"))
        save(fig, out_dir, "distributions_%d" % (page_index + 1), formats)

    # A page draws 12 panels of step lines: the longest tasks, handed out first.
    return [Task("distributions_%d" % (k + 1), lambda k=k, page=page: draw(k, page), cost=6.0)
            for k, page in enumerate(pages)]


# ----------------------------------------------------------------------------------------------
# The sweep's own figures ("figures")

def with_blanks(rows, spec):
    """The rows with each empty (or absent) cell of a column that is blank at its default read as
    that default (the figure field's "blank": sampling_method crude, event_at_or_behind 1)."""
    blanks = {}
    for key in ("x", "y", "color", "facet"):
        field = spec.get(key)
        if isinstance(field, dict) and field.get("blank"):
            blanks[field["column"]] = field["blank"]
    for c in spec.get("where") or []:
        if c.get("blank"):
            blanks[c["column"]] = c["blank"]
    if not blanks:
        return rows
    out = []
    for row in rows:
        filled = dict(row)
        for column, blank in blanks.items():
            if not filled.get(column):
                filled[column] = blank
        out.append(filled)
    return out


def rows_where(rows, spec):
    out = []
    for row in with_blanks(rows, spec):
        if all(row.get(c["column"]) == c["value"] for c in spec.get("where") or []):
            out.append(row)
    return out


def distinct(rows, column):
    return sorted({row.get(column) for row in rows}, key=sort_key)


def axis_positions(values):
    """Numbers for the cells of an axis: themselves when numeric, else 0, 1, 2 (with labels)."""
    if all(number(v) is not None for v in values):
        return {v: number(v) for v in values}, None
    return {v: float(i) for i, v in enumerate(values)}, values


def where_text(ctx, spec):
    """"sampling method = crude": the figure's "where" conditions, labelled from the dictionary."""
    return ", ".join(ctx.value(c, c["value"]) for c in spec.get("where") or [])


def line_figure(ctx, spec, out_dir, formats):
    rows = rows_where(ctx.rows, spec)
    if not rows:
        print("plot_figures: %s: no rows" % spec["name"], file=sys.stderr)
        return
    x, color, facet = spec["x"], spec.get("color"), spec.get("facet")
    metrics = spec.get("y") or ["p_collision", "expected_collisions", "severity"]
    facets = distinct(rows, facet["column"]) if facet else [None]
    colour_values = distinct(rows, color["column"]) if color else [None]
    xs_all = distinct(rows, x["column"])
    positions, tick_labels = axis_positions(xs_all)
    cs = colours(len(colour_values))
    ncols = len(facets)
    fig, axes = plt.subplots(len(metrics), ncols, figsize=(4.2 * ncols + 0.6, 3.1 * len(metrics) + 0.5),
                             squeeze=False, sharex=True)
    handles = {}
    for m_index, key in enumerate(metrics):
        for f_index, fv in enumerate(facets):
            ax = axes[m_index][f_index]
            in_panel = [r for r in rows if facet is None or r.get(facet["column"]) == fv]
            for c_index, cv in enumerate(colour_values):
                line = [r for r in in_panel if color is None or r.get(color["column"]) == cv]
                line.sort(key=lambda r: positions[r.get(x["column"])])
                label = cell_text(cv) if color else METRIC_SHORT[key]
                errorbar(ax, [positions[r.get(x["column"])] for r in line], line, key, label,
                         cs[c_index], MARKERS[c_index % len(MARKERS)])
            style_axes(ax, key, xlabel=ctx.label(x) if m_index == len(metrics) - 1 else "",
                       ylabel=f_index == 0, log=spec.get("log") or ())
            scale_metric_axis(ctx, ax, key, in_panel)
            if tick_labels:
                ax.set_xticks(range(len(tick_labels)))
                ax.set_xticklabels(tick_labels, rotation=30, fontsize=7)
            if facet and m_index == 0:
                ax.set_title(ctx.value(facet, fv), fontsize=9)
            for h, label in zip(*ax.get_legend_handles_labels()):
                handles.setdefault(label, h)
    title = "%s: %s against %s" % (spec["name"], ", ".join(METRIC_SHORT[m] for m in metrics),
                                   sweep_labels.strip_unit(ctx.label(x)))
    if where_text(ctx, spec):
        title += " (%s)" % where_text(ctx, spec)
    fig.suptitle(sweep_labels.wrap(title, fig.get_size_inches()[0] * 14), fontsize=10)
    fig.tight_layout()
    if color:
        legend_outside(fig, list(handles.values()), list(handles.keys()), title=ctx.label(color))
    shown = {x["column"]} | ({color["column"]} if color else set()) | ({facet["column"]} if facet else set())
    add_footnote(fig, footnote(ctx, rows, shown=shown))
    save(fig, out_dir, spec["name"], formats)


def cell_edges(values, log=False):
    """Edges of cells centred on sorted values (midpoints inside, half a step outside); on a log
    axis the same in log space (geometric midpoints)."""
    if log:
        return np.exp(cell_edges(np.log(np.asarray(values, dtype=float))))
    v = np.asarray(values, dtype=float)
    if len(v) == 1:
        return np.array([v[0] - 0.5, v[0] + 0.5])
    mid = (v[1:] + v[:-1]) / 2
    return np.concatenate([[v[0] - (mid[0] - v[0])], mid, [v[-1] + (v[-1] - mid[-1])]])


def map_figure(ctx, spec, out_dir, formats):
    rows = rows_where(ctx.rows, spec)
    if not rows:
        print("plot_figures: %s: no rows" % spec["name"], file=sys.stderr)
        return
    x, y, facet, z = spec["x"], spec["y"], spec.get("facet"), spec.get("z") or "p_collision"
    facets = distinct(rows, facet["column"]) if facet else [None]
    # The colour scale spans the data (P's 0.042..0.051 is not one colour of 0..1); a single value
    # gets a narrow band around it.
    values = [number(r.get(z)) for r in rows if number(r.get(z)) is not None]
    vmin, vmax = min(values or [0]), max(values or [1])
    if vmax <= vmin:
        vmin, vmax = vmin - max(0.05 * abs(vmin), 1e-3), vmax + max(0.05 * abs(vmax), 1e-3)
    regions = spec.get("regions") == "string_stability"
    if regions and not (ctx.has("stability_lhs1") and ctx.has("stability_lhs2")):
        print("plot_figures: %s: the table has no stability columns (no coordination): regions "
              "not drawn" % spec["name"], file=sys.stderr)
        regions = False
    ncols = min(3, len(facets))
    nrows = int(math.ceil(len(facets) / ncols))
    fig, axes = plt.subplots(nrows, ncols, figsize=(4.6 * ncols + 0.8, 4.0 * nrows + 0.4), squeeze=False)
    mesh = None
    region_handles = {}
    widest = 0.0
    for f_index, fv in enumerate(facets):
        ax = axes[f_index // ncols][f_index % ncols]
        panel = [r for r in rows if facet is None or r.get(facet["column"]) == fv]
        xs = sorted({number(r.get(x["column"])) for r in panel})
        ys = sorted({number(r.get(y["column"])) for r in panel})
        Z = np.full((len(ys), len(xs)), np.nan)
        L1 = np.full_like(Z, np.nan)
        L2 = np.full_like(Z, np.nan)
        inside = np.zeros_like(Z, dtype=bool)
        for r in panel:
            i, j = ys.index(number(r.get(y["column"]))), xs.index(number(r.get(x["column"])))
            zv = number(r.get(z))
            Z[i, j] = zv if zv is not None else np.nan
            lo, hi = number(r.get(z + "_lo")), number(r.get(z + "_hi"))
            if lo is not None and hi is not None:
                widest = max(widest, (hi - lo) / 2)
            if regions:
                L1[i, j] = number(r.get("stability_lhs1")) if number(r.get("stability_lhs1")) is not None else np.nan
                L2[i, j] = number(r.get("stability_lhs2")) if number(r.get("stability_lhs2")) is not None else np.nan
                inside[i, j] = r.get("gains_in_stability_region") == "true"
        log = spec.get("log") or ()
        mesh = ax.pcolormesh(cell_edges(xs, "x" in log), cell_edges(ys, "y" in log), Z, cmap="viridis",
                             vmin=vmin, vmax=vmax, shading="flat")
        if "x" in log:
            ax.set_xscale("log")
        if "y" in log:
            ax.set_yscale("log")
        if len(xs) * len(ys) <= 144:
            for i in range(len(ys)):
                for j in range(len(xs)):
                    if not np.isnan(Z[i, j]):
                        shade = (Z[i, j] - vmin) / (vmax - vmin)
                        ax.text(xs[j], ys[i], "%.2g" % Z[i, j], ha="center", va="center", fontsize=6,
                                color="black" if shade > 0.6 else "white")
        if regions:
            ex, ey = cell_edges(xs, "x" in log), cell_edges(ys, "y" in log)
            for i in range(len(ys)):
                for j in range(len(xs)):
                    if inside[i, j]:
                        rect = matplotlib.patches.Rectangle((ex[j], ey[i]), ex[j + 1] - ex[j], ey[i + 1] - ey[i],
                                                            fill=False, hatch="//", edgecolor="white",
                                                            linewidth=0)
                        ax.add_patch(rect)
                        region_handles["cells in the region"] = matplotlib.patches.Patch(
                            facecolor="0.5", hatch="//", edgecolor="white", label="cells in the region")
            if len(xs) >= 2 and len(ys) >= 2:
                for L, level_name, style in ((L1, "lhs1 = 1 (<= 1 needed)", "-"),
                                             (L2, "lhs2 = 1 (>= 1 needed)", "--")):
                    if np.isfinite(L).all() and L.min() < 1 < L.max():
                        ax.contour(xs, ys, L, levels=[1.0], colors="red", linestyles=style, linewidths=1.4)
                        region_handles[level_name] = matplotlib.lines.Line2D(
                            [], [], color="red", linestyle=style, label=level_name)
            names = (x["field"], y["field"])
            if names in (("kv", "kp"), ("kp", "kv")):
                px, py = PAPER_GAINS if names == ("kv", "kp") else PAPER_GAINS[::-1]
                ex, ey = cell_edges(xs, "x" in log), cell_edges(ys, "y" in log)
                if ex[0] <= px <= ex[-1] and ey[0] <= py <= ey[-1]:
                    ax.plot([px], [py], marker="*", color="red", markersize=12, markeredgecolor="white",
                            linestyle="none")
                    region_handles["the paper's gains (kv 0.92, kp 0.03)"] = matplotlib.lines.Line2D(
                        [], [], marker="*", color="red", markeredgecolor="white", linestyle="none",
                        markersize=10, label="the paper's gains (kv 0.92, kp 0.03)")
        ax.set_xlabel(ctx.label(x))
        ax.set_ylabel(ctx.label(y))
        if facet:
            ax.set_title(ctx.value(facet, fv), fontsize=9)
    for f_index in range(len(facets), nrows * ncols):
        axes[f_index // ncols][f_index % ncols].axis("off")
    title = "%s: %s over %s and %s" % (spec["name"], METRIC_SHORT[z],
                                       sweep_labels.strip_unit(ctx.label(x)),
                                       sweep_labels.strip_unit(ctx.label(y)))
    if where_text(ctx, spec):
        title += " (%s)" % where_text(ctx, spec)
    if regions:
        title += ";\nstring-stability region (the paper's Fig. 4)"
    fig.suptitle(sweep_labels.wrap(title, fig.get_size_inches()[0] * 14), fontsize=10)
    fig.tight_layout()
    bar = fig.colorbar(mesh, ax=axes.ravel().tolist(), location="right", shrink=0.85, pad=0.02)
    bar.set_label(METRIC_LABELS[z], fontsize=8)
    if region_handles:
        fig.legend(list(region_handles.values()), list(region_handles.keys()), loc="upper center",
                   bbox_to_anchor=(0.5, 0.0), ncol=min(3, len(region_handles)), fontsize=7, frameon=False)
    interval = ("colour: the estimate; its %s is at most -/+ %.3g wide here"
                % (interval_name(rows, z, ctx.summary.get("threshold") if ctx.threshold else None),
                   widest))
    shown = {x["column"], y["column"]} | ({facet["column"]} if facet else set())
    add_footnote(fig, footnote(ctx, rows, shown=shown, intervals=interval),
                 below_in=0.45 if region_handles else 0.0)
    save(fig, out_dir, spec["name"], formats)


def sweep_figures(ctx, out_dir, formats, Task):
    def draw(spec):
        try:
            if spec.get("kind") == "map":
                map_figure(ctx, spec, out_dir, formats)
            else:
                line_figure(ctx, spec, out_dir, formats)
        except (KeyError, ValueError) as e:
            print("plot_figures: figure %s: %s" % (spec.get("name"), e), file=sys.stderr)
            raise
    return [Task(spec.get("name"), lambda spec=spec: draw(spec))
            for spec in ctx.summary.get("figures") or []]


class SequentialTask:
    """A figure to draw (draw_sweep.py's Task, for this script run on its own)."""

    def __init__(self, name, draw, cost=1.0):
        self.name, self.draw, self.cost = name, draw, cost


def figure_tasks(sweep_dir, formats, Task=SequentialTask):
    """Every figure of the folder, one Task each (draw_sweep.py draws them in a pool); [] when the
    folder has no table (exits 2 on its own: see main)."""
    table_path = os.path.join(sweep_dir, "table.csv")
    if not os.path.exists(table_path):
        return []
    rows = read_table(table_path)
    if not rows:
        return []
    summary = read_json(os.path.join(sweep_dir, "summary.json"))
    for entry in summary.get("figure_fields") or []:
        FIELD_COLUMNS[entry.get("field")] = entry.get("column")
    outputs = summary.get("outputs")
    if not outputs and not summary.get("figures"):
        outputs = ["metrics_vs_D0"]
    outputs = outputs or []
    out_dir = figure_files.figures_dir(sweep_dir)
    ctx = Context(sweep_dir, rows, summary)
    jobs = jobs_of(rows)
    tasks = []
    if "paper_figs_5_13" in outputs:
        tasks += figs_5_13(ctx, jobs, out_dir, formats, Task)
    if "benefit_14_15" in outputs:
        tasks += benefit_14_15(ctx, jobs, out_dir, formats, Task)
    if "table1_comparison" in outputs:
        tasks += table1(ctx, jobs, out_dir, formats, Task)
    if "metrics_vs_D0" in outputs:
        tasks += metrics_vs_D0(ctx, jobs, out_dir, formats, Task)
    tasks += sweep_figures(ctx, out_dir, formats, Task)
    tasks += distributions(ctx, jobs, out_dir, formats, Task)
    return tasks


def main(argv):
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("sweep_dir", help="results/<sweep>, holding table.csv and summary.json")
    parser.add_argument("--formats", default="png,svg", help="comma-separated file types (png,svg)")
    args = parser.parse_args(argv)
    table_path = os.path.join(args.sweep_dir, "table.csv")
    if not os.path.exists(table_path):
        print("plot_figures: %s not found: run `platoon sweep` first" % table_path, file=sys.stderr)
        return 2
    if not read_table(table_path):
        print("plot_figures: %s has no rows" % table_path, file=sys.stderr)
        return 2
    formats = [f for f in args.formats.split(",") if f]
    figure_files.take_written()
    for task in figure_tasks(args.sweep_dir, formats):
        task.draw()
    written = figure_files.take_written()
    print("plot_figures: wrote %d files under %s" % (len(written), os.path.join(args.sweep_dir, "figures")),
          file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
