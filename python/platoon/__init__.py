"""platoon: Monte Carlo safety of CACC / CACC+ platoons in emergency braking, from Python.

The engine of the `platoon` command, in this process (docs/PYTHON.md):

    import platoon
    r = platoon.run(followers=4, D0=[7, 8], samples=2000)       # as `platoon run`
    r.table                                                      # one row per D0
    s = platoon.sweep("sweeps/smoke.json", seed=2, d=4)          # as `platoon sweep --seed 2 --set d=4`
    f = platoon.load("results/smoke")                            # tidy frames of a results folder
    f.table, f.links, f.proposal, f.columns

run and sweep build the command line the binary would get and run it through the same code, so
their results are the files the command writes; they release the GIL, report progress (tqdm's bar
when tqdm is installed, or a callback: progress=callable), stop within a second on Ctrl-C
(KeyboardInterrupt) and raise InputError (a ValueError) for bad input, naming the field. The log
goes to Python's logging (logger "platoon"; warnings show by default).
"""

from ._engine import InputError, defaults, fields
from ._commands import RunResult, SweepResult, run, sweep
from ._frames import Frames, Table, load
from ._progress import ProgressReport
from . import _platoon

__version__ = _platoon.version
#: The git commit the engine was built from.
git_commit = _platoon.git_commit
#: The model version results record (core/version.h).
model_version = _platoon.model_version

__all__ = ["run", "sweep", "load", "fields", "defaults", "InputError", "RunResult", "SweepResult",
           "Frames", "Table", "ProgressReport", "__version__", "git_commit", "model_version"]
