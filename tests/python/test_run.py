"""platoon.run against `platoon run`: the same files, the same errors, lists, progress, the GIL
released, Ctrl-C (issue 35)."""

import json
import os
import signal
import sys
import threading
import time

import pytest

import platoon
from conftest import platoon_cli, without_provenance

SMALL = dict(followers=3, T=10, D0=[7.25, 8.25], samples=600, seed=11)
SMALL_FLAGS = ["--followers", "3", "--T", "10", "--D0", "7.25,8.25", "--samples", "600",
               "--seed", "11"]


def test_run_writes_what_the_command_writes(work):
    platoon_cli("run", *SMALL_FLAGS, "--d", "4", "--out", "cli", cwd=work)
    r = platoon.run(d=4, **SMALL)
    with open(work / "cli.csv") as f:
        assert r.csv == f.read()  # byte for byte
    with open(work / "cli.json") as f:
        assert without_provenance(r.json) == without_provenance(json.load(f))
    assert "p_collision" in r.csv.splitlines()[0]
    assert len(r.table) == 2
    r.save(str(work / "py"))
    with open(work / "py.csv") as f:
        assert f.read() == r.csv


def test_keys_and_flags_name_the_same_field(work):
    a = platoon.run(pmf_sigma=0.8, **SMALL)
    b = platoon.run(**{"pmf.sigma": 0.8}, **SMALL)
    c = platoon.run(pmf__sigma=0.8, **SMALL)
    assert a.csv == b.csv == c.csv
    assert "0.8" in a.csv


def test_bad_input_raises_input_error_naming_the_field(work):
    with pytest.raises(platoon.InputError, match="followers"):
        platoon.run(followers=0, samples=10)
    with pytest.raises(platoon.InputError) as e:
        platoon.run(sigma=1.0, samples=10)
    assert "pmf_sigma" in str(e.value) or "pmf.sigma" in str(e.value)
    assert issubclass(platoon.InputError, ValueError)
    # The command's own message for a value out of range, naming the flag.
    with pytest.raises(platoon.InputError, match="--h"):
        platoon.run(h=-1, samples=10)


def test_lists_run_every_combination(work):
    r = platoon.run(d=[3, 5], followers=[2, 3], T=10, D0=[7.25, 8.25], samples=300, seed=2)
    rows = r.table
    assert len(rows) == 2 * 2 * 2  # d x followers x D0
    combos = sorted({(float(d), int(n)) for d, n in zip(rows["d"], rows["followers"])})
    assert combos == [(3.0, 2), (3.0, 3), (5.0, 2), (5.0, 3)]
    # Each combination's rows are the rows of the run with those values alone.
    one = platoon.run(d=5, followers=2, T=10, D0=[7.25, 8.25], samples=300, seed=2)
    picked = rows[(rows["d"] == 5) & (rows["followers"] == 2)]
    for column in ("D0", "p_collision", "p_collision_lo", "expected_collisions", "severity"):
        assert picked[column].tolist() == one.table[column].tolist(), column
    assert len(r.json["runs"]) == 4 and r.json["lists"] == ["d", "followers"]
    assert r.json["combinations"][0] == "d = 3, followers = 2"
    assert "# d = 3, followers = 2" in r.text


def test_progress_reaches_a_callback(work):
    reports = []
    platoon.run(progress=reports.append, followers=3, T=10, D0=[8.25], samples=20000, seed=1)
    assert reports, "no progress reported"
    assert all(isinstance(p, platoon.ProgressReport) for p in reports)
    assert reports[-1].finished and reports[-1].done == 20000 and reports[-1].unit == "samples"
    assert [p.done for p in reports] == sorted(p.done for p in reports)


def test_progress_uses_tqdm_when_installed(work, tmp_path, monkeypatch):
    stub = tmp_path / "stub"
    (stub / "tqdm").mkdir(parents=True)
    (stub / "tqdm" / "__init__.py").write_text("")
    (stub / "tqdm" / "auto.py").write_text(
        "BARS = []\n"
        "class tqdm:\n"
        "    def __init__(self, total=None, **kw):\n"
        "        self.total, self.n, self.closed = total, 0, False\n"
        "        BARS.append(self)\n"
        "    def update(self, k): self.n += k\n"
        "    def refresh(self): pass\n"
        "    def close(self): self.closed = True\n")
    monkeypatch.syspath_prepend(str(stub))
    for name in [m for m in sys.modules if m == "tqdm" or m.startswith("tqdm.")]:
        monkeypatch.delitem(sys.modules, name)
    platoon.run(followers=3, T=10, D0=[8.25], samples=5000, seed=1)
    import tqdm.auto
    assert tqdm.auto.BARS and tqdm.auto.BARS[0].n == 5000 and tqdm.auto.BARS[0].closed


def test_the_gil_is_released_while_it_runs(work):
    ticks = []
    done = threading.Event()

    def count():
        while not done.is_set():
            ticks.append(time.monotonic())
            time.sleep(0.005)

    t = threading.Thread(target=count)
    t.start()
    t0 = time.monotonic()
    try:
        platoon.run(progress=False, followers=10, T=50, D0=[8.25], samples=300000, seed=1)
    finally:
        done.set()
        t.join()
    t1 = time.monotonic()
    during = [x for x in ticks if t0 + 0.1 < x < t1 - 0.05]
    assert t1 - t0 > 0.4, "the run was too short to tell (%.2f s)" % (t1 - t0)
    # Held, the GIL would stop the counter for the whole run; released, it ticks every ~5 ms
    # (at least 20 a second even on a loaded machine).
    rate = len(during) / (t1 - t0 - 0.15)
    assert rate > 20, "another thread could not run Python meanwhile (%.0f ticks/s)" % rate


def test_ctrl_c_stops_within_a_second(work):
    limit = float(os.environ.get("PLATOON_STOP_LIMIT_S", "1.0"))
    sent = []

    def interrupt():
        sent.append(time.monotonic())
        os.kill(os.getpid(), signal.SIGINT)

    timer = threading.Timer(0.8, interrupt)
    timer.start()
    t0 = time.monotonic()
    with pytest.raises(KeyboardInterrupt):
        platoon.run(progress=False, followers=10, T=50, D0=[8.25], samples=10 ** 8, seed=1)
    stopped = time.monotonic()
    timer.join()
    assert sent, "the run ended before the signal"
    assert stopped - sent[0] <= limit, "stopped %.2f s after SIGINT" % (stopped - sent[0])
    # The engine is usable again at once.
    r = platoon.run(progress=False, followers=3, T=10, D0=[8.25], samples=100, seed=1)
    assert len(r.table) == 1
    assert stopped - t0 < 60
