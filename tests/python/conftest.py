"""What the package's tests share: the build's binary, the checkout, a clean working folder."""

import os
import subprocess

import pytest

BINARY = os.environ.get("PLATOON_BINARY", "")
SOURCE = os.environ.get("PLATOON_SOURCE_DIR_FOR_TESTS",
                        os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))


@pytest.fixture
def work(tmp_path, monkeypatch):
    """An empty working folder, made the current one."""
    monkeypatch.chdir(tmp_path)
    return tmp_path


def platoon_cli(*args, cwd=None, check=True):
    """Runs the build's binary; returns the CompletedProcess (text)."""
    assert BINARY, "PLATOON_BINARY is not set (run through ctest)"
    p = subprocess.run([BINARY] + [str(a) for a in args], cwd=cwd, stdout=subprocess.PIPE,
                       stderr=subprocess.PIPE, text=True, timeout=600)
    if check and p.returncode != 0:
        raise AssertionError("platoon %s: exit %d\n%s" % (" ".join(map(str, args)), p.returncode,
                                                           p.stderr))
    return p


def without_provenance(doc):
    """A result document without what differs from run to run (times, host)."""
    if isinstance(doc, dict):
        return {k: without_provenance(v) for k, v in doc.items() if k != "provenance"}
    if isinstance(doc, list):
        return [without_provenance(v) for v in doc]
    return doc
