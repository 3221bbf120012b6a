"""matplotlib for the figure scripts: the Agg backend and reproducible SVG ids, or a clear exit.

`from plot_setup import matplotlib, plt` in plot_figures.py, plot_contrasts.py and plot_fig4.py.
Without matplotlib (Debian's python3-matplotlib) the script prints one line and exits with
status 3, which `platoon` reports as a warning (no figures drawn) while the sweep and its page
(write_page.py, which needs no matplotlib) carry on.
"""

import os
import sys

#: The exit status that means "matplotlib is missing" (kScriptLacksMatplotlib in
#: engine/sweep/output/figure_script.h).
EXIT_NO_MATPLOTLIB = 3

try:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt  # noqa: F401
except ImportError as e:
    print("%s: matplotlib not found (%s): no figures drawn; install python3-matplotlib"
          % (os.path.basename(sys.argv[0]), e), file=sys.stderr)
    sys.exit(EXIT_NO_MATPLOTLIB)

matplotlib.rcParams["svg.hashsalt"] = "platoon"  # reproducible SVG ids
