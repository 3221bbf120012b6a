"""platoon.load: tidy frames of a results folder and of a run (issue 35)."""

import json
import math
import os
import subprocess
import sys

import pytest

import platoon
from conftest import platoon_cli

SWEEP = {
    "name": "tidy",
    "base": {"coordination": "cacc", "T": 10, "h": 0.01, "comms": {"beacon": 0.1}},
    "axes": [{"field": "followers", "values": [2, 3]}, {"field": "D0", "values": [7.25, 8.25]}],
    "samples": 500,
    "seed": 3,
}


@pytest.fixture
def folder(work):
    with open(work / "tidy.json", "w") as f:
        json.dump(SWEEP, f)
    platoon_cli("sweep", "tidy.json", "--results", "res", "--no-figures", cwd=work)
    return str(work / "res" / "tidy")


def test_one_row_per_job_and_D0_with_every_default(folder):
    f = platoon.load(folder)
    t = f.table
    assert len(t) == 4
    assert sorted(zip(t["followers"].tolist(), t["D0"].tolist())) == [
        (2, 7.25), (2, 8.25), (3, 7.25), (3, 8.25)]
    header = open(os.path.join(folder, "table.csv")).readline().strip().split(",")
    # Every field of the registry with a column is a column of the frame, its default filled in
    # where the table leaves the cell empty or drops the column (blank_at_default, no row sets it).
    defaults = {fd["column"]: fd for fd in platoon.fields() if fd["column"] and fd["key"]}
    derived = {fd["column"]: dict(fd, default=platoon.fields()[[g["key"] for g in platoon.fields()].index(fd["present_mode"])]["default"])
               for fd in platoon.fields()
               if fd["column"] and not fd["key"] and fd["blank_at_default"] and fd["present_mode"]}
    defaults.update(derived)
    for column, field in defaults.items():
        if field["default"] is None:
            continue  # not part of the default experiment (another mode's field)
        assert column in t.columns, column
        if column not in header:
            value = t[column].tolist()[0]
            want = field["default"]
            if isinstance(want, list):
                want = tuple(want)
            assert value == want, (column, value, want)
    assert t["sampling_method"].tolist() == ["crude"] * 4
    assert t["event_at_or_behind"].tolist() == [1] * 4
    assert t["comms_beacon"].tolist() == [0.1] * 4
    assert t["vehicles_connected_list"].tolist() == [()] * 4


def test_links_in_long_form(folder):
    f = platoon.load(folder)
    links = f.links
    assert len(links) == 2 * 2 + 3 * 2  # a row per (job, D0, link), only the platoon's links
    t = f.table
    for row in range(len(t)):
        jid, d0 = t["job_id"].tolist()[row], t["D0"].tolist()[row]
        mine = links[(links["job_id"] == jid) & (links["D0"] == d0)]
        n = t["followers"].tolist()[row]
        assert mine["link"].tolist() == list(range(1, n + 1))
        for l in range(1, n + 1):
            assert mine["link_collisions"].tolist()[l - 1] == t["link_collisions_%d" % l].tolist()[row]
    assert links.attrs["units"]["link_collisions"] == "1"
    assert "follower l" in links.attrs["descriptions"]["link_collisions"]


def test_interval_kinds_and_the_dictionary(folder):
    f = platoon.load(folder)
    t = f.table
    assert t["p_collision_interval"].tolist() == ["Wilson"] * 4
    assert t["expected_collisions_interval"].tolist() == ["normal"] * 4
    dictionary = {c["name"]: c for c in json.load(open(os.path.join(folder, "table.columns.json")))["columns"]}
    for name, c in dictionary.items():
        assert t.attrs["units"][name] == c["unit"], name
        assert t.attrs["descriptions"][name] == c["description"], name
    assert t.attrs["labels"]["comms_beacon"] == "time between V2V broadcasts (s)"
    assert f.columns["d"]["label"].startswith("d: standstill spacing")


def test_importance_rows_and_proposal_means(work):
    r = platoon.run(followers=3, T=10, D0=[8.25], samples=2000, seed=5, sampling="importance",
                    pmf_sigma=0.6, progress=False)
    t = r.table
    assert t["p_collision_interval"].tolist() == ["normal"]
    p = r.frames.proposal
    assert p["follower"].tolist() == [1, 2, 3]
    means = [float(x) for x in t["is_proposal_mean"].tolist()[0].split(";")]
    assert p["proposal_mean"].tolist() == means
    assert p.attrs["units"]["proposal_mean"] == "m/s^2"


def test_a_precision_target_names_its_confidence_sequence(work):
    r = platoon.run(followers=3, T=10, D0=[8.25], halfwidth=0.05, max_samples=5000, seed=5,
                    progress=False)
    assert r.table["p_collision_interval"].tolist() == ["confidence sequence"]


def test_frames_of_a_run_file_and_of_a_folder(work):
    platoon_cli("run", "--followers", "2", "--T", "10", "--D0", "7.25", "--samples", "200",
                "--out", "one", cwd=work)
    f = platoon.load(str(work / "one"))
    assert len(f.table) == 1 and f.table["followers"].tolist() == [2]
    assert f.table.attrs["units"]["p_collision"] == "1"


def test_plain_numpy_without_pandas(folder, work):
    code = (
        "import sys; sys.modules['pandas'] = None\n"
        "import numpy, platoon\n"
        "f = platoon.load(%r)\n"
        "t = f.table\n"
        "assert isinstance(t, platoon.Table), type(t)\n"
        "assert isinstance(t['p_collision'], numpy.ndarray) and t['p_collision'].dtype == float\n"
        "assert t['followers'].dtype.kind == 'i' and len(t) == 4\n"
        "assert t.units['d'] == 'm' and t.labels['comms_beacon'].startswith('time between')\n"
        "assert len(f.links) == 10 and list(f.links['link'][:2]) == [1, 2]\n"
        "assert len(t.where(followers=3)) == 2\n"
        "print('ok')\n" % folder)
    p = subprocess.run([sys.executable, "-c", code], stdout=subprocess.PIPE,
                       stderr=subprocess.STDOUT, text=True, env=os.environ)
    assert p.returncode == 0 and p.stdout.strip().endswith("ok"), p.stdout
