#!/usr/bin/python3
"""A results folder cannot be turned against the user by what is planted in it, and figures/
holds only what the last run drew (issue 36, the figure and page side).

Usage: /usr/bin/python3 tests/scripts/results_folder_test.py PLATOON_BINARY

Runs small sweeps with the real binary in a temporary folder (a scrubbed environment), then:

  links      a link planted at index.html, at figures/<figure>.png or .svg, at a temporary name
             the old scripts used (index.html.tmp), or figures/ itself as a link: nothing is
             written through any of them (the files they point to keep their bytes); the page
             and the figures are regular files in the folder; figures/ as a link is refused;
  stale      a figure the sweep no longer draws is removed by the next run, and its page does not
             show it; a file the tool did not write (not in figures/manifest.json) and a file of
             the record whose content was changed since are kept; --no-figures leaves no figure
             of an earlier run on the page;
  temporary  no temporary file is left; figure_files makes each temporary name with mkstemp
             (exclusive, unpredictable: two writes of one file use two names), in the engine's
             scheme (<name>.tmp.<host>.<pid>.<random>), and removes a killed writer's.
"""

import json
import os
import shutil
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "..", "scripts"))
import figure_files  # noqa: E402

BASE = {"coordination": "cacc", "followers": 3, "T": 10, "h": 0.01}


class Failed(Exception):
    pass


def check(cond, what):
    if not cond:
        raise Failed(what)


def sweep_file(work, figures, name="safe"):
    doc = {"name": name, "base": BASE,
           "axes": [{"field": "r", "values": [1, 2]}, {"field": "D0", "values": [7.25, 8.25]}],
           "figures": figures, "samples": 32, "seed": 1}
    with open(os.path.join(work, name + ".json"), "w") as f:
        json.dump(doc, f)
    return name + ".json"


def run(binary, work, *args, expect=0):
    env = {"PATH": "/usr/bin:/bin", "HOME": work, "MPLCONFIGDIR": os.path.join(work, "mpl")}
    p = subprocess.run([binary, "sweep"] + list(args) + ["--results", "out"], cwd=work, env=env,
                       stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, timeout=600)
    if expect is not None:
        check(p.returncode == expect, "sweep %s: exit %d, expected %d:\n%s"
              % (" ".join(args), p.returncode, expect, p.stdout))
    return p


def regular(path):
    return os.path.isfile(path) and not os.path.islink(path)


def test_links(binary, work):
    name = sweep_file(work, [{"name": "line", "x": "D0", "color": "r"}])
    run(binary, work, name)
    sweep = os.path.join(work, "out", "safe")
    outside = os.path.join(work, "outside")
    os.makedirs(outside)
    targets = {}
    for planted in ("index.html", "index.html.tmp", "figures/line.png", "figures/line.svg",
                    "figures/manifest.json"):
        target = os.path.join(outside, planted.replace("/", "_"))
        with open(target, "w") as f:
            f.write("the user's file\n")
        path = os.path.join(sweep, planted)
        if os.path.lexists(path):
            os.unlink(path)
        os.symlink(target, path)
        targets[planted] = target
    run(binary, work, name)
    for planted, target in targets.items():
        check(open(target).read() == "the user's file\n", "written through the link at %s" % planted)
    for planted in ("index.html", "figures/line.png", "figures/line.svg", "figures/manifest.json"):
        check(regular(os.path.join(sweep, planted)), "%s is not a regular file" % planted)
    # figures/ itself a link: refused, nothing written where it points.
    shutil.rmtree(os.path.join(sweep, "figures"))
    elsewhere = os.path.join(work, "elsewhere")
    os.makedirs(elsewhere)
    os.symlink(elsewhere, os.path.join(sweep, "figures"))
    p = run(binary, work, name, expect=None)
    check(p.returncode != 0, "a figures/ link was accepted")
    check(os.listdir(elsewhere) == [], "written through the figures/ link: %s" % os.listdir(elsewhere))
    check("symbolic link" in p.stdout, "the refusal does not say why:\n%s" % p.stdout)
    print("links: nothing written through 6 planted links")


def test_stale(binary, work):
    two = [{"name": "kept", "x": "D0", "color": "r"}, {"name": "dropped", "x": "D0", "facet": "r"},
           {"name": "edited", "x": "r", "color": "D0"}]
    name = sweep_file(work, two, "stale")
    run(binary, work, name)
    fig = os.path.join(work, "out", "stale", "figures")
    for stem in ("kept", "dropped", "edited"):
        check(regular(os.path.join(fig, stem + ".png")), "%s.png not drawn" % stem)
    with open(os.path.join(fig, "notes.png"), "wb") as f:  # the user's, never listed
        f.write(b"not ours")
    with open(os.path.join(fig, "edited.svg"), "a") as f:  # ours, changed since
        f.write("<!-- the user's edit -->\n")
    name = sweep_file(work, two[:1], "stale")
    run(binary, work, name)
    present = set(os.listdir(fig))
    check("dropped.png" not in present and "dropped.svg" not in present,
          "a figure the sweep no longer draws stayed: %s" % sorted(present))
    check("edited.png" not in present, "edited.png (unchanged, ours) stayed")
    check("edited.svg" in present, "a changed file was removed")
    check("notes.png" in present, "a file the tool did not write was removed")
    page = open(os.path.join(work, "out", "stale", "index.html")).read()
    check("dropped.png" not in page and "notes.png" not in page and "kept.png" in page,
          "the page does not show exactly this run's figures")
    manifest = json.load(open(os.path.join(fig, "manifest.json")))
    check(sorted(f for f in manifest["files"] if not f.startswith("distributions_"))
          == ["kept.png", "kept.svg"] and manifest["status"] == "drawn", "manifest: %s" % manifest)
    run(binary, work, name, "--no-figures")
    present = set(os.listdir(fig))
    check("kept.png" not in present, "--no-figures left the last run's figures")
    page = open(os.path.join(work, "out", "stale", "index.html")).read()
    check("<img" not in page and "--no-figures" in page, "the --no-figures page")
    print("stale: 4 files of the last run removed, 2 files not ours kept")


def test_temporary(work):
    leftovers = []
    for root, _, files in os.walk(os.path.join(work, "out")):
        leftovers += [os.path.join(root, f) for f in files if ".tmp" in f
                      and not os.path.islink(os.path.join(root, f))]  # links: planted above
    check(not leftovers, "temporary files left: %s" % leftovers)
    folder = os.path.join(work, "names")
    os.makedirs(folder)
    seen = []
    real = tempfile.mkstemp

    def spy(*a, **k):
        fd, path = real(*a, **k)
        seen.append(path)
        return fd, path

    tempfile.mkstemp = spy
    try:
        figure_files.write_text(os.path.join(folder, "index.html"), "one")
        figure_files.write_text(os.path.join(folder, "index.html"), "two")
    finally:
        tempfile.mkstemp = real
    check(len(seen) == 2 and seen[0] != seen[1], "temporary names: %s" % seen)
    check(all(".tmp.%s.%d." % (figure_files.host_tag(), os.getpid()) in p for p in seen),
          "not the engine's temporary names (io/atomic_file.h): %s" % seen)
    # A killed writer's file (a pid that is not running) is removed by the next run; a running
    # writer's is kept.
    dead = os.path.join(folder, "x.png.tmp.%s.%d.abcdef" % (figure_files.host_tag(), 2 ** 22 + 7))
    alive = os.path.join(folder, "y.png.tmp.%s.%d.abcdef" % (figure_files.host_tag(), os.getpid()))
    for p in (dead, alive):
        open(p, "w").close()
    check(figure_files.remove_stale_temporaries(folder) == [os.path.basename(dead)],
          "stale temporaries: %s" % os.listdir(folder))
    check(os.path.exists(alive), "a running writer's temporary file was removed")
    check(all(os.path.dirname(p) == folder and not os.path.exists(p) for p in seen),
          "the temporary files were not renamed into place")
    check(open(os.path.join(folder, "index.html")).read() == "two", "the last write lost")
    print("temporary: none left; two writes used two unpredictable names")


def main(argv):
    if len(argv) != 1:
        print(__doc__.split("\n\n")[1], file=sys.stderr)
        return 2
    binary = os.path.abspath(argv[0])
    work = tempfile.mkdtemp(prefix="platoon-results-folder.")
    try:
        test_links(binary, work)
        test_stale(binary, work)
        test_temporary(work)
    except Failed as e:
        print("results_folder_test: FAIL: %s" % e, file=sys.stderr)
        return 1
    finally:
        shutil.rmtree(work, ignore_errors=True)
    print("results_folder_test: ok")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
