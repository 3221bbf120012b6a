"""Progress of a command: to a callback of the caller's, to tqdm's bar when tqdm is installed,
or to a line on standard error every few seconds.

The engine reports (label, done, total, kind, unit, finished) as its bar on a terminal would show
it: `kind` says what the total is, "exact", "at_least" (a precision target learns more work as it
goes) or "at_most" (a cap the work may end before).
"""

import collections
import sys
import time

#: One report of the engine's progress (what the callback of platoon.run / platoon.sweep gets).
ProgressReport = collections.namedtuple("ProgressReport",
                                        "label done total kind unit finished")


class _Tqdm:
    """One tqdm bar per label, its total updated as the engine learns more work."""

    def __init__(self, tqdm):
        self.tqdm = tqdm
        self.bars = {}

    def __call__(self, report):
        bar = self.bars.get(report.label)
        if bar is None:
            bar = self.tqdm(total=report.total, desc=report.label, unit=report.unit.rstrip("s") or "it",
                            unit_scale=True, leave=False)
            self.bars[report.label] = bar
        if report.total != bar.total:
            bar.total = report.total
            bar.refresh()
        bar.update(report.done - bar.n)
        if report.finished:
            bar.close()
            del self.bars[report.label]

    def close(self):
        for bar in self.bars.values():
            bar.close()
        self.bars.clear()


class _Lines:
    """A line on standard error every `interval` seconds (and none for work that ends sooner)."""

    def __init__(self, stream=None, interval=5.0):
        self.stream = stream or sys.stderr
        self.interval = interval
        self.start = time.monotonic()
        self.last = self.start

    def __call__(self, report):
        now = time.monotonic()
        if report.finished or now - self.last < self.interval:
            return
        self.last = now
        if report.kind == "exact" and report.total:
            share = " (%.0f%%)" % (100.0 * report.done / report.total)
            total = "%d" % report.total
        else:
            share = ""
            total = "%d%s" % (report.total, "+" if report.kind == "at_least" else " max")
        print("%s: %d/%s %s%s" % (report.label, report.done, total, report.unit, share),
              file=self.stream, flush=True)

    def close(self):
        pass


class Reporter:
    """What the module calls: turns its arguments into a ProgressReport for the sink chosen."""

    def __init__(self, progress):
        self.sink = None
        if progress is None or progress is True:
            try:
                import tqdm  # noqa: F401  (optional: the bar when it is installed)
                from tqdm.auto import tqdm as bar
                self.sink = _Tqdm(bar)
            except ImportError:
                self.sink = _Lines()
        elif callable(progress):
            self.sink = progress
        elif progress is not False:
            raise TypeError("progress must be True, False, None or a callable, not %r" % (progress,))

    def __call__(self, label, done, total, kind, unit, finished):
        self.sink(ProgressReport(label, done, total, kind, unit, finished))

    def callback(self):
        """The callable the module takes (None: no progress)."""
        return self if self.sink is not None else None

    def close(self):
        if hasattr(self.sink, "close"):
            self.sink.close()
