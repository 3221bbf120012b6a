#!/usr/bin/python3
"""Finishes a sweep's results folder: its figures, in parallel, and its page. What `platoon sweep`,
`platoon merge` and a stability sweep run when they end, in one Python process.

Usage: /usr/bin/python3 scripts/draw_sweep.py results/<sweep> [--no-figures] [--jobs N]
                                              [--formats png,svg]

  1. the figures of every kind of sweep, one task per figure, drawn by a pool of processes (one
     per core, at most --jobs; forked after matplotlib is imported, so each figure costs only its
     drawing): plot_figures.py's and plot_contrasts.py's for a Monte Carlo sweep, plot_search.py's
     for a search; a stability sweep's Fig. 4 is drawn by the sweep itself (summary.json lists
     it). A figure is the same file whichever process draws it.
  2. figures/manifest.json: what this run drew (figure_files.py); the last run's figures that
     this one did not draw again are removed, so the page shows only this run's figures;
  3. index.html (write_page.py), which says what happened to the figures: drawn, --no-figures,
     no matplotlib, a figure that failed, or nothing to draw; and how to draw them with this copy.

Exit status: 0, or 3 without matplotlib (the page is written and says so), 1 when a figure
failed (the others and the page are written), 2 for a folder it cannot use.
"""

import argparse
import importlib
import multiprocessing
import os
import signal
import sys
import time
import traceback

import figure_files
import write_page

#: The figures a task list holds, set before the pool forks (the workers inherit it).
TASKS = []
#: plot_setup.EXIT_NO_MATPLOTLIB: how plot_setup ends a process without matplotlib.
EXIT_NO_MATPLOTLIB = 3


class Task:
    """One figure (or a script's whole set): `draw()` writes its files through figure_files;
    `cost` orders the work, the longest first."""

    def __init__(self, name, draw, cost=1.0):
        self.name, self.draw, self.cost = name, draw, cost


def _draw_one(index):
    """Runs TASKS[index] in a worker; returns (index, files written, error text or None)."""
    figure_files.take_written()
    try:
        TASKS[index].draw()
        return index, figure_files.take_written(), None
    except Exception:  # reported with the figure's name; the other figures go on
        return index, figure_files.take_written(), traceback.format_exc(limit=6)


def _worker_init():
    # The command stops the whole process group (SIGTERM); a terminal's Ctrl-C is the parent's.
    signal.signal(signal.SIGINT, signal.SIG_IGN)


def sweep_kind(sweep_dir):
    summary = write_page.read_json(os.path.join(sweep_dir, "summary.json")) or {}
    if summary.get("kind") == "stability":
        return "stability", summary
    if os.path.exists(os.path.join(sweep_dir, "search.json")):
        return "search", summary
    return "monte_carlo", summary


def figure_tasks(sweep_dir, kind, formats):
    """Every figure of the folder as a Task (the scripts' own lists)."""
    tasks = []
    if kind == "monte_carlo":
        for module in ("plot_figures", "plot_contrasts"):
            tasks += importlib.import_module(module).figure_tasks(sweep_dir, formats, Task)
    elif kind == "search":
        plot_search = importlib.import_module("plot_search")
        tasks.append(Task("search", lambda: plot_search.draw_sweep(sweep_dir, formats)))
    return tasks


def run_tasks(tasks, jobs):
    """Draws the tasks, in a pool of `jobs` processes when more than one; returns (files,
    failures [(name, error)])."""
    TASKS[:] = sorted(tasks, key=lambda t: -t.cost)
    files, failures = [], []
    if jobs <= 1 or len(TASKS) <= 1:
        results = (_draw_one(i) for i in range(len(TASKS)))
        for index, written, error in results:
            files += written
            if error:
                failures.append((TASKS[index].name, error))
        return files, failures
    context = multiprocessing.get_context("fork")
    pool = context.Pool(min(jobs, len(TASKS)), initializer=_worker_init)

    def stop(signum, frame):  # the command stops the group: take the workers along
        pool.terminate()
        os._exit(128 + signum)

    previous = signal.signal(signal.SIGTERM, stop)
    try:
        for index, written, error in pool.imap_unordered(_draw_one, range(len(TASKS)), chunksize=1):
            files += written
            if error:
                failures.append((TASKS[index].name, error))
        pool.close()
    finally:
        pool.terminate()
        pool.join()
        signal.signal(signal.SIGTERM, previous)
    return files, failures


def default_jobs():
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except (AttributeError, OSError):
        return max(1, os.cpu_count() or 1)


def redraw_hint(sweep_dir):
    """How this copy of the scripts draws the figures again, said as it is true here: in a
    checkout (a Makefile with a `figures` target above scripts/) `make figures SWEEP=<name>` for
    results/<name> of that checkout, else this script's own path."""
    here = os.path.dirname(os.path.abspath(__file__))
    root = os.path.dirname(here)
    sweep_abs = os.path.abspath(sweep_dir)
    makefile = os.path.join(root, "Makefile")
    try:
        has_target = os.path.basename(here) == "scripts" and "\nfigures:" in open(makefile).read()
    except OSError:
        has_target = False
    if has_target and os.path.dirname(sweep_abs) == os.path.join(root, "results"):
        return "make figures SWEEP=%s" % os.path.basename(sweep_abs)
    return "/usr/bin/python3 %s %s" % (os.path.join(here, "draw_sweep.py"), sweep_dir)


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("sweep_dir")
    ap.add_argument("--no-figures", action="store_true", help="write the page only (it says so)")
    ap.add_argument("--jobs", type=int, default=0, help="processes drawing figures (all cores)")
    ap.add_argument("--formats", default="png,svg")
    args = ap.parse_args(argv)
    sweep_dir = args.sweep_dir
    if not os.path.isdir(sweep_dir):
        print("draw_sweep: %s is not a folder" % sweep_dir, file=sys.stderr)
        return 2
    t0 = time.monotonic()
    formats = [f for f in args.formats.split(",") if f]
    kind, summary = sweep_kind(sweep_dir)
    try:
        fig_dir = figure_files.figures_dir(sweep_dir)
    except figure_files.UnsafeFolder as e:
        print("draw_sweep: %s" % e, file=sys.stderr)
        write_page.write(sweep_dir, {"status": "failed", "message": str(e), "files": []})
        return 2
    figure_files.remove_stale_temporaries(fig_dir)  # a killed run's (the sweep folder's: prepare)
    previous = figure_files.read_manifest(fig_dir)
    status, message, drawn, failures, code = "drawn", "", [], [], 0
    hint = redraw_hint(sweep_dir)
    if args.no_figures:
        status, message = "no_figures", "the sweep ran with --no-figures; %s draws them" % hint
    elif kind == "stability":
        entry = summary.get("figures") or {}
        drawn = [os.path.join(sweep_dir, f) for f in entry.get("files") or []]
        status = {"written": "drawn", "skipped": "none"}.get(entry.get("status"), "failed")
        if entry.get("message") == "no matplotlib":
            status = "no_matplotlib"
        message = entry.get("message", "")
    else:
        try:
            import plot_setup  # noqa: F401  (matplotlib, or exit 3)
            tasks = figure_tasks(sweep_dir, kind, formats)
        except SystemExit as e:
            if e.code != EXIT_NO_MATPLOTLIB:
                raise
            tasks = None
        if tasks is None:
            status, code = "no_matplotlib", EXIT_NO_MATPLOTLIB
            message = ("matplotlib was not found by %s (install Debian's python3-matplotlib), so "
                       "no figures were drawn; then %s draws them" % (sys.executable, hint))
        else:
            jobs = args.jobs if args.jobs > 0 else default_jobs()
            drawn, failures = run_tasks(tasks, jobs)
            if failures:
                status, code = "failed", 1
                message = "; ".join("%s failed: %s" % (name, err.strip().splitlines()[-1])
                                    for name, err in failures)
                for name, err in failures:
                    print("draw_sweep: figure %s failed:\n%s" % (name, err), file=sys.stderr)
            elif not tasks:
                status = "none"
            print("draw_sweep: %d files of %d figures in %.1f s (%d process%s)"
                  % (len(drawn), len(tasks), time.monotonic() - t0, min(jobs, max(1, len(tasks))),
                     "" if min(jobs, max(1, len(tasks))) == 1 else "es"), file=sys.stderr)
    kept = sorted({os.path.basename(p) for p in drawn
                   if os.path.dirname(os.path.abspath(p)) == os.path.abspath(fig_dir)})
    removed = figure_files.remove_stale(fig_dir, previous, set(kept))
    if removed:
        print("draw_sweep: removed %d figure file(s) of the last run that this one did not draw: %s"
              % (len(removed), ", ".join(removed)), file=sys.stderr)
    manifest = figure_files.write_manifest(fig_dir, kept, status, message)
    write_page.write(sweep_dir, manifest)
    return code


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
