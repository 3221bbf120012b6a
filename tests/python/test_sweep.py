"""platoon.sweep against `platoon sweep`: the same table, --seed and --set as a file saying so,
did-you-mean over field names, Ctrl-C (issue 35)."""

import json
import os
import signal
import threading
import time

import pytest

import platoon
from conftest import platoon_cli

SWEEP = {
    "name": "py",
    "description": "a small sweep for the package's tests",
    "base": {"coordination": "cacc", "followers": 3, "T": 10, "h": 0.01, "comms": {"beacon": 0.1}},
    "axes": [{"field": "r", "values": [1, 2]}, {"field": "D0", "values": [7.25, 8.25]}],
    "samples": 500,
    "seed": 4,
}


def write_sweep(folder, sweep=SWEEP, name="py.json"):
    path = os.path.join(folder, name)
    with open(path, "w") as f:
        json.dump(sweep, f)
    return path


def read(path):
    with open(path) as f:
        return f.read()


def test_sweep_writes_what_the_command_writes(work):
    path = write_sweep(work)
    platoon_cli("sweep", path, "--results", "cli", "--no-figures", cwd=work)
    s = platoon.sweep(path, results=str(work / "py"), figures=False)
    assert read(work / "cli" / "py" / "table.csv") == read(os.path.join(s.folder, "table.csv"))
    assert read(os.path.join(s.folder, "sweep.json")) == read(path)  # the file itself, copied
    assert len(s.table) == 4
    assert os.path.exists(s.page)


def test_seed_and_set_are_the_file_saying_so(work):
    edited = dict(SWEEP, seed=9, base=dict(SWEEP["base"], d=4, pmf={"sigma": 0.9}))
    platoon_cli("sweep", write_sweep(work, edited, "edited.json"), "--results", "a",
                "--no-figures", cwd=work)
    path = write_sweep(work)
    platoon_cli("sweep", path, "--results", "b", "--no-figures", "--seed", "9", "--set", "d=4",
                "--set", "pmf.sigma=0.9", cwd=work)
    s = platoon.sweep(path, results=str(work / "c"), figures=False, seed=9, d=4, pmf_sigma=0.9)
    want = read(work / "a" / "py" / "table.csv")
    assert read(work / "b" / "py" / "table.csv") == want
    assert read(os.path.join(s.folder, "table.csv")) == want
    ids = lambda folder: [j["id"] for j in json.load(open(os.path.join(folder, "summary.json")))["jobs"]]
    assert ids(work / "a" / "py") == ids(work / "b" / "py") == ids(s.folder)
    summary = json.load(open(work / "b" / "py" / "summary.json"))
    assert summary["overrides"] == ["--seed 9", "--set d=4", "--set pmf.sigma=0.9"]
    copy = json.load(open(work / "b" / "py" / "sweep.json"))
    assert copy["seed"] == 9 and copy["base"]["d"] == 4 and copy["base"]["pmf"]["sigma"] == 0.9


def test_set_refuses_what_names_nothing_or_an_axis(work):
    path = write_sweep(work)
    p = platoon_cli("sweep", path, "--dry-run", "--set", "sigma=1", cwd=work, check=False)
    assert p.returncode == 2 and "pmf.sigma" in p.stderr
    p = platoon_cli("sweep", path, "--dry-run", "--set", "r=3", cwd=work, check=False)
    assert p.returncode == 2 and "axes[0]" in p.stderr
    p = platoon_cli("sweep", path, "--dry-run", "--set", "d=-1", cwd=work, check=False)
    assert p.returncode == 2 and "--set d=-1" in p.stderr
    p = platoon_cli("sweep", path, "--dry-run", "--seed", "x", cwd=work, check=False)
    assert p.returncode == 2 and "--seed" in p.stderr
    with pytest.raises(platoon.InputError, match="pmf.sigma"):
        platoon.sweep(path, dry_run=True, sigma=1.0)


def test_suggestions_go_by_the_last_component(work):
    p = platoon_cli("run", "--sigma", "1", cwd=work, check=False)
    assert p.returncode == 2 and "did you mean --pmf-sigma" in p.stderr
    for sweep in ({"name": "s", "base": {"sigma": 0.4}, "samples": 10},
                  {"name": "s", "base": {}, "axes": [{"field": "sigma", "values": [0.4]}],
                   "samples": 10}):
        p = platoon_cli("sweep", write_sweep(work, sweep, "s.json"), "--dry-run", cwd=work,
                        check=False)
        assert p.returncode == 2 and 'did you mean "pmf.sigma"' in p.stderr, p.stderr


def test_ctrl_c_stops_a_sweep_within_a_second_and_it_resumes(work):
    limit = float(os.environ.get("PLATOON_STOP_LIMIT_S", "1.0"))
    big = dict(SWEEP, base=dict(SWEEP["base"], followers=8, T=40), samples=200000)
    path = write_sweep(work, big)
    sent = []

    def interrupt():
        sent.append(time.monotonic())
        os.kill(os.getpid(), signal.SIGINT)

    timer = threading.Timer(1.0, interrupt)
    timer.start()
    with pytest.raises(KeyboardInterrupt):
        platoon.sweep(path, results=str(work / "r"), figures=False, progress=False)
    stopped = time.monotonic()
    timer.join()
    assert sent and stopped - sent[0] <= limit, "stopped %.2f s after SIGINT" % (stopped - sent[0])
    blocks = [f for _, _, files in os.walk(work / "r" / ".cache") for f in files if f.endswith(".json")]
    assert blocks, "no block was kept for the rerun"


def test_sweep_progress_reaches_a_callback(work):
    reports = []
    platoon.sweep(write_sweep(work), results=str(work / "p"), figures=False,
                  progress=reports.append)
    assert reports and reports[-1].finished and reports[-1].label == "sweep"
    assert reports[-1].done == 4 * 500
