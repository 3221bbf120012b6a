#!/usr/bin/python3
"""What the figures' footnotes say about their error bars (scripts/plot_figures.py).

Usage: /usr/bin/python3 tests/scripts/plot_intervals_test.py

P's interval is Wilson's for crude Monte Carlo rows and a normal one (weighted mean -/+ 1.96 se)
for importance-sampled rows (docs/SWEEPS.md); a footnote over rows of both must name both, over
importance rows only it must not say Wilson, and with a precision target it names the confidence
sequence. Exits 77 (ctest: skipped) without matplotlib, which plot_figures imports.
"""

import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "scripts"))
try:
    import plot_figures as pf
except SystemExit:
    print("plot_intervals_test: matplotlib is missing, skipped")
    sys.exit(77)

failures = []


def check(condition, what):
    if not condition:
        failures.append(what)


crude = [{"sampling_method": ""}, {"sampling_method": "crude"}]
weighted = [{"sampling_method": "importance"}, {"sampling_method": "importance"}]

check(pf.importance_share(crude) == "none", "blank and crude cells are crude")
check(pf.importance_share(weighted) == "all", "every row importance")
check(pf.importance_share(crude + weighted) == "some", "a mixture")

check(pf.interval_name(crude, "p_collision") == "95% Wilson interval", "crude P: Wilson")
name = pf.interval_name(weighted, "p_collision")
check("Wilson" not in name and "normal" in name, "importance P: normal, not Wilson: " + name)
name = pf.interval_name(crude + weighted, "p_collision")
check("Wilson" in name and "normal" in name, "mixed P names both: " + name)
for rows in (crude, weighted, crude + weighted):
    check(pf.interval_name(rows, "severity") == "95% normal interval", "S is always normal")

check(pf.default_intervals(crude) is pf.INTERVALS, "crude rows keep the standard sentence")
text = pf.default_intervals(weighted)
check("Wilson" not in text and "importance" in text, "importance rows: " + text)
text = pf.default_intervals(crude + weighted)
check("Wilson" in text and "importance" in text, "mixed rows: " + text)

target = [dict(r, precision_metric="p_collision", precision_halfwidth="0.01",
               precision_confidence="0.9", precision_max_samples="100000", samples="5000")
          for r in weighted]
check(pf.precision_target(target) is not None, "the target is read from its columns")
check("confidence sequence" in pf.interval_name(target, "p_collision"),
      "a precision target names its sequence")

if failures:
    for f in failures:
        print("FAIL:", f)
    sys.exit(1)
print("plot_intervals_test: all checks passed")
