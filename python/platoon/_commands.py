"""platoon.run and platoon.sweep: `platoon run` and `platoon sweep` in this process.

Both build the command line the binary would get and run it through the same code (the module's
command(): cli/command_line.h), so a result is the one the command writes, byte for byte, and an
input error is the same message (InputError).
"""

import json
import os
import tempfile

from . import _engine
from ._engine import InputError
from ._progress import Reporter


def _run_command(args, progress):
    reporter = Reporter(progress)
    try:
        status, out = _engine.command(args, reporter.callback())
    finally:
        reporter.close()
    return status, out


def _run_flag(name, run_flags):
    """The `platoon run` flag a keyword names: the flag in Python spelling (pmf_sigma,
    max_samples), a field's key (comms.mean_loss; pmf__sigma for pmf.sigma), or None."""
    flag = name.replace("_", "-")
    if flag in run_flags:
        return flag
    key = _engine.key_of(name)
    if key is None:
        return None
    f = _engine.field_of(key)
    if f is not None and f["flag"]:
        return f["flag"]
    for s in _engine.registry()["spellings"]:
        if s["key"] == key:
            return s["flag"]
    return None


class RunResult:
    """What `platoon run ... --out PREFIX` writes, read back.

    json      the result document (PREFIX.json) as a dict
    csv       the table (PREFIX.csv) as text, exactly as the command writes it
    text      what the command prints (the table of P, N and S per D0)
    frames    the tidy frames of the result (platoon.load): .table one row per D0 (and per
              combination of lists), .links ...
    """

    def __init__(self, doc, csv_text, text, prefix=None):
        self.json = doc
        self.csv = csv_text
        self.text = text
        self.prefix = prefix
        self._frames = None

    @property
    def frames(self):
        if self._frames is None:
            from ._frames import frames_of_run
            self._frames = frames_of_run(self.json, self.csv)
        return self._frames

    @property
    def table(self):
        """The tidy table: one row per D0 (per combination and D0 for lists)."""
        return self.frames.table

    def save(self, prefix):
        """Writes PREFIX.json and PREFIX.csv as the command would have."""
        with open(prefix + ".json", "w") as f:
            f.write(json.dumps(self.json, indent=2) + "\n")
        with open(prefix + ".csv", "w") as f:
            f.write(self.csv)

    def __repr__(self):
        return "RunResult(%d row(s))" % max(0, self.csv.count("\n") - 1)


def run(config=None, *, out=None, progress=True, threads=None, pmf=None, **fields):
    """Runs one experiment as `platoon run` does, in this process; returns a RunResult.

    config    an experiment (a dict, as `platoon run --dump-default` prints it) or the path of one
    out       keep the result files: PREFIX.json and PREFIX.csv (or DIR/result.* in a folder)
    progress  True: tqdm's bar when tqdm is installed, else a line on stderr every few seconds;
              False: none; a callable: called with each ProgressReport
    threads   threads (0 or None: all cores)
    pmf       a deceleration pmf file (as --pmf)
    **fields  any field of `platoon run --list-fields`, by its flag in Python spelling (d=4,
              followers=3, pmf_sigma=1.0, mean_loss=0.1) or by its key (**{"comms.mean_loss":
              0.1}); and the run's own flags (samples, seed, D0=[7, 8], halfwidth=0.01,
              at_most=0.05, max_samples=..., search="d", search_values=[...]). A list on a numeric
              field runs every combination, a row each (d=[2, 4, 6]).

    Bad input raises InputError (ValueError) naming the field, as the command exits with 2;
    Ctrl-C stops the run within a second and raises KeyboardInterrupt.
    """
    run_flags = _engine.command_flags("run")
    args = ["run"]
    config_file = None
    tmp = tempfile.TemporaryDirectory(prefix="platoon-run.")
    try:
        if config is not None:
            if isinstance(config, dict):
                config_file = os.path.join(tmp.name, "config.json")
                with open(config_file, "w") as f:
                    json.dump(_engine.json_value(config), f)
            else:
                config_file = os.fspath(config)
            args += ["--config", config_file]
        if pmf is not None:
            args += ["--pmf", os.fspath(pmf)]
        if threads is not None:
            args += ["--threads", _engine.flag_text(threads)]
        extra_config = {}
        for name, value in fields.items():
            if value is None:
                continue
            flag = _run_flag(name, run_flags)
            if flag is None:
                raise _engine.unknown_name(name, _engine.python_names() + [
                    f.replace("-", "_") for f in run_flags], "field or flag")
            if isinstance(value, bool):
                if value:
                    args.append("--" + flag)
                else:
                    key = _engine.key_of(name)
                    if key:  # false: the default of every switch, or the config's value replaced
                        extra_config[key] = False
                continue
            args += ["--" + flag, _engine.flag_text(value)]
        if extra_config:
            merged = {}
            if config_file:
                with open(config_file) as f:
                    merged = json.load(f)
            for key, value in extra_config.items():
                node = merged
                parts = key.split(".")
                for p in parts[:-1]:
                    node = node.setdefault(p, {})
                node[parts[-1]] = value
            config_file = os.path.join(tmp.name, "config.json")
            with open(config_file, "w") as f:
                json.dump(merged, f)
            if "--config" in args:
                args[args.index("--config") + 1] = config_file
            else:
                args += ["--config", config_file]
        prefix = os.fspath(out) if out is not None else os.path.join(tmp.name, "result")
        args += ["--out", prefix]
        status, text = _run_command(args, progress)
        if status != 0:
            raise RuntimeError("platoon run ended with status %d" % status)
        if os.path.isdir(prefix):
            prefix = os.path.join(prefix, "result")
        with open(prefix + ".json") as f:
            doc = json.load(f)
        with open(prefix + ".csv", newline="") as f:
            csv_text = f.read()
        return RunResult(doc, csv_text, text, prefix if out is not None else None)
    finally:
        tmp.cleanup()


class SweepResult:
    """A sweep's results folder (results/<name>/), read lazily.

    folder    its path
    frames    its tidy frames (platoon.load(folder)): .table, .links, .proposal, .probes, ...
    page      its index.html
    text      what the command printed (a dry run's job listing)
    """

    def __init__(self, folder, text=""):
        self.folder = folder
        self.text = text
        self._frames = None

    @property
    def frames(self):
        if self._frames is None:
            from ._frames import load
            self._frames = load(self.folder)
        return self._frames

    @property
    def table(self):
        return self.frames.table

    @property
    def page(self):
        return os.path.join(self.folder, "index.html")

    def __repr__(self):
        return "SweepResult(%r)" % self.folder


def _sweep_name(path, doc):
    if isinstance(doc, dict) and isinstance(doc.get("name"), str):
        return doc["name"]
    return os.path.splitext(os.path.basename(os.fspath(path)))[0]


def sweep(path, *, results="results", seed=None, set=None, force=False, figures=True,
          threads=None, dry_run=False, shard=None, progress=True, **overrides):
    """Runs a sweep file as `platoon sweep` does, in this process; returns a SweepResult.

    path       the sweep file (sweeps/<name>.json)
    results    the results folder (results/<name>/ is written, the block cache beside it)
    seed       the sweep's seed (as --seed: new job ids, as if the file said it)
    set        {key: value} of changes to the file (as --set key=value); any key of the base
               experiment (d, pmf.sigma, comms.mean_loss), samples, or a target's key
    **overrides  the same as `set`, as keywords: d=4, samples=500, pmf_sigma=1.0 (a field's flag in
               Python spelling) or **{"pmf.sigma": 1.0}
    figures    False: no figures (as --no-figures; the page says so)
    force, threads, dry_run, shard   as the flags of the same names
    progress   as platoon.run's

    Bad input raises InputError; Ctrl-C stops the sweep within a second (the blocks done stay in
    the cache, so the same call resumes) and raises KeyboardInterrupt.
    """
    args = ["sweep", os.fspath(path), "--results", os.fspath(results)]
    if seed is not None:
        args += ["--seed", _engine.flag_text(seed)]
    changes = dict(set or {})
    changes.update(overrides)
    for name, value in changes.items():
        key = name if name in ("samples", "seed") or name.startswith(("precision.", "threshold.")) \
            else _engine.key_of(name)
        if key is None:
            raise _engine.unknown_name(name, _engine.python_names() + ["samples", "seed"], "field")
        args += ["--set", "%s=%s" % (key, json.dumps(_engine.json_value(value)))]
    if force:
        args.append("--force")
    if not figures:
        args.append("--no-figures")
    if threads is not None:
        args += ["--threads", _engine.flag_text(threads)]
    if dry_run:
        args.append("--dry-run")
    if shard is not None:
        args += ["--shard", shard if isinstance(shard, str) else "%d/%d" % tuple(shard)]
    status, text = _run_command(args, progress)
    doc = None
    if os.fspath(path) != "-":
        try:
            with open(path) as f:
                doc = json.load(f)
        except (OSError, ValueError):
            doc = None
    name = _sweep_name(path, doc)
    result = SweepResult(os.path.join(os.fspath(results), name), text)
    if status != 0:
        raise RuntimeError("platoon sweep ended with status %d (see the log above); the folder "
                           "%s holds what was written" % (status, result.folder))
    return result


__all__ = ["run", "sweep", "RunResult", "SweepResult", "InputError"]
