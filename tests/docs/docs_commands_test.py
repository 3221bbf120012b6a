#!/usr/bin/python3
"""Every command line of README.md and docs/*.md, run or checked, so that the docs cannot rot.

Usage: /usr/bin/python3 tests/docs/docs_commands_test.py SOURCE_DIR PLATOON_BINARY
                                                         [--python-path DIR] [-v]
(ctest: `ctest --test-dir build -R docs_commands --output-on-failure`)

The rule: a command line is a line of a fenced block marked ```sh (blocks with no language or
another one are output, JSON or layout, and are not read; inline `code` is not read either). A
line ending in a backslash continues on the next. Comments (# ...) are dropped. Each block's
lines run in order, in one temporary folder per block (so `platoon run --dump-default > my.json`
feeds the next line), through bash, the folder laid out as a checkout: `platoon` (on PATH) and
`build/platoon` the build's binary, sweeps/ and scripts/ the checkout's, an empty results/. What happens to a line, by its first word:

  run      platoon, build/platoon, mkdir, for ... platoon ...: run, and must exit 0. A small n
           where the line allows it: --samples N becomes --samples 200; `platoon run` without
           --samples gets --samples 200; a line with a target (--halfwidth, --at-most,
           --at-least) gets --max-samples 1000 (a cap) instead
  checked  lines that cannot run in a test (they build the project, run the paper's full sweeps,
           need MPI, Slurm, a container engine or a network): what they name must exist:
             make TARGET [SWEEP=name]   the Makefile has TARGET; sweeps/<name>.json exists
             mpirun ..., VAR=... mpirun  the binary and sweep file it names exist; --map-by kept
             sbatch FILE ..., scripts/...  the script exists and `bash -n` accepts it, and the
                                        sweep file it names exists
             docker/podman build|run    the Dockerfile exists; a `run` names a platoon command
                                        whose subcommand exists (`platoon <cmd> --help` exits 0)
             git clone, cd              nothing to check (the repository is this one)
  placeholder  a line with <...>, FILE, i/K, out/i or a trailing "...": a template, not a
           command; its subcommand must exist (platoon <cmd> --help exits 0)

The ```python blocks of a file are a notebook: its cells, run in order by one /usr/bin/python3 in
one temporary folder laid out as above (a cell sees what the cells before it made), with the
build's Python package importable (--python-path, build/python; without it the cells are only
compiled). A cell's failure names its file and line.

Every line is listed with what was done to it (-v, or on failure), and the lines not run at the
end. Exit 1 when any line fails, naming its file and line.
"""

import os
import re
import shlex
import subprocess
import sys
import tempfile
import time

SMALL_N = "200"
CAP_N = "1000"


def python_cells(path):
    """[(first line number, source)] of the ```python blocks of a Markdown file."""
    out, current, start, in_block = [], None, 0, False
    for number, line in enumerate(open(path, encoding="utf-8").read().split("\n"), 1):
        if line.startswith("```"):
            if not in_block:
                in_block, start = True, number + 1
                current = [] if line[3:].strip() == "python" else None
            else:
                if current is not None:
                    out.append((start, "\n".join(current) + "\n"))
                in_block, current = False, None
            continue
        if current is not None:
            current.append(line)
    return out


#: Runs the cells of one file as a notebook: the source of each comes on stdin as JSON.
NOTEBOOK_RUNNER = r"""
import json, sys, traceback
cells = json.load(sys.stdin)
scope = {"__name__": "__main__"}
for path, line, source in cells:
    try:
        exec(compile("\n" * (line - 1) + source, path, "exec"), scope)
    except BaseException:
        traceback.print_exc()
        print("NOTEBOOK-CELL-FAILED %s:%d" % (path, line))
        sys.exit(1)
    print("NOTEBOOK-CELL-OK %s:%d" % (path, line), flush=True)
"""


def blocks_of(path):
    """[(first line number, [(line number, command)])] of the ```sh blocks of a Markdown file."""
    out, current, lang, pending, start = [], None, None, "", 0
    for number, line in enumerate(open(path, encoding="utf-8").read().split("\n"), 1):
        if line.startswith("```"):
            if current is None:
                lang, current = line[3:].strip(), []
            else:
                if lang == "sh" and current:
                    out.append((current[0][0], current))
                current = None
            continue
        if current is None or lang != "sh":
            continue
        if pending:
            line = pending + " " + line.strip()
        else:
            start = number
        if line.rstrip().endswith("\\"):
            pending = line.rstrip()[:-1]
            continue
        pending = ""
        text = strip_comment(line).strip()
        if text:
            current.append((start, text))
    return out


def strip_comment(line):
    """The line without a trailing # comment (a # inside quotes or a word is kept)."""
    quote = None
    for i, c in enumerate(line):
        if quote:
            if c == quote:
                quote = None
        elif c in "'\"":
            quote = c
        elif c == "#" and (i == 0 or line[i - 1].isspace()):
            return line[:i]
    return line


def is_placeholder(cmd):
    return bool(re.search(r"<[^>]*>|\bFILE\b|\bi/K\b|\bout/i\b|\.\.\.", cmd))


def small_n(cmd):
    """The line with a small n where it allows one."""
    words = cmd.split(" ")
    for i, w in enumerate(words[:-1]):
        if w == "--samples":
            words[i + 1] = SMALL_N
    cmd = " ".join(words)
    m = re.search(r"\b(build/)?platoon run\b", cmd)
    target = re.search(r"--(halfwidth|at-most|at-least)\b", cmd)  # n is chosen per D0
    if m and target:
        if "--max-samples" not in cmd:
            cmd += " --max-samples " + CAP_N
    elif m and "--samples" not in cmd and not re.search(r"--dump-default|--list-fields", cmd):
        cmd = cmd.replace(m.group(0), m.group(0) + " --samples " + SMALL_N, 1)
    return cmd


class Checker:
    def __init__(self, source, binary, verbose, python_path=None):
        self.source, self.binary, self.verbose = source, binary, verbose
        self.python_path = python_path
        self.counts = {}
        self.listed = []
        makefile = open(os.path.join(source, "Makefile")).read()
        self.targets = set(re.findall(r"^([A-Za-z0-9_-]+):", makefile, re.M))
        self.subcommands = {}

    def subcommand_exists(self, name):
        if name not in self.subcommands:
            p = subprocess.run([self.binary, name, "--help"], stdout=subprocess.DEVNULL,
                               stderr=subprocess.DEVNULL)
            self.subcommands[name] = p.returncode == 0
        return self.subcommands[name]

    def check_names(self, cmd):
        """Problems with the files, targets and subcommands a line names."""
        problems = []
        words = shlex.split(cmd)
        if words and words[0] in ("docker", "podman") and not os.path.exists(
                os.path.join(self.source, "Dockerfile")):
            problems.append("no Dockerfile")
        for w in words:
            for path in re.findall(r"((?:sweeps|scripts)/[A-Za-z0-9_./-]+)", w):
                if not os.path.exists(os.path.join(self.source, path)):
                    problems.append("%s does not exist" % path)
                elif path.endswith(".sh") and subprocess.run(
                        ["bash", "-n", os.path.join(self.source, path)]).returncode != 0:
                    problems.append("bash -n %s fails" % path)
        for i, w in enumerate(words):
            if w in ("platoon", "build/platoon") and i + 1 < len(words) \
                    and re.fullmatch(r"[a-z]+", words[i + 1]):
                if not self.subcommand_exists(words[i + 1]):
                    problems.append("platoon %s is not a subcommand" % words[i + 1])
        return problems

    def classify(self, cmd):
        words = cmd.split()
        first = next((w for w in words if "=" not in w), "")
        if is_placeholder(cmd):
            return "placeholder"
        if first == "make":
            return "make"
        if first in ("mpirun", "sbatch", "docker", "podman", "git", "cd") or \
                first.startswith("scripts/"):
            return "checked"
        return "run"

    def check_make(self, cmd):
        problems = []
        for w in cmd.split()[1:]:
            if "=" in w:
                var, value = w.split("=", 1)
                if var == "SWEEP" and not os.path.exists(
                        os.path.join(self.source, "sweeps", value + ".json")):
                    problems.append("sweeps/%s.json does not exist" % value)
            elif w not in self.targets:
                problems.append("the Makefile has no target %s" % w)
        return problems

    def checkout_folder(self):
        """A temporary folder laid out as a checkout (module comment) and the environment."""
        work = tempfile.mkdtemp(prefix="platoon-docs.")
        os.makedirs(os.path.join(work, "build"))
        os.makedirs(os.path.join(work, "bin"))
        os.symlink(self.binary, os.path.join(work, "build", "platoon"))
        os.symlink(self.binary, os.path.join(work, "bin", "platoon"))
        os.symlink(os.path.join(self.source, "sweeps"), os.path.join(work, "sweeps"))
        os.symlink(os.path.join(self.source, "scripts"), os.path.join(work, "scripts"))
        os.makedirs(os.path.join(work, "results"))
        env = {"PATH": os.path.join(work, "bin") + ":/usr/bin:/bin", "HOME": work,
               "MPLCONFIGDIR": os.path.join(work, "mpl"), "OMP_NUM_THREADS": "2"}
        return work, env

    def run_notebook(self, path, cells):
        """The file's ```python cells, in order, in one interpreter (module comment)."""
        rel = os.path.relpath(path, self.source)
        if not self.python_path:
            ok = True
            for line, source in cells:
                try:
                    compile("\n" * (line - 1) + source, rel, "exec")
                except SyntaxError as e:
                    print("%s:%d  python      FAIL: %s" % (rel, line, e))
                    ok = False
                self.counts["python (compiled)"] = self.counts.get("python (compiled)", 0) + 1
            return ok
        work, env = self.checkout_folder()
        env["PYTHONPATH"] = self.python_path
        try:
            import json as _json
            t0 = time.time()
            p = subprocess.run(["/usr/bin/python3", "-c", NOTEBOOK_RUNNER], cwd=work, env=env,
                               input=_json.dumps([(rel, line, src) for line, src in cells]),
                               stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                               timeout=900)
            self.counts["python"] = self.counts.get("python", 0) + len(cells)
            if self.verbose or p.returncode != 0:
                print("%s  python      %d cell(s) run as a notebook (%.1f s)"
                      % (rel, len(cells), time.time() - t0))
            if p.returncode != 0:
                print("    FAIL: exit %d:\n%s" % (p.returncode, p.stdout[-4000:]))
                return False
            return True
        finally:
            subprocess.run(["rm", "-rf", work])

    def run_block(self, path, block):
        rel = os.path.relpath(path, self.source)
        work, env = self.checkout_folder()
        ok = True
        try:
            for number, cmd in block:
                kind = self.classify(cmd)
                where = "%s:%d" % (rel, number)
                problems, note = [], ""
                if kind == "run":
                    line = small_n(cmd)
                    t0 = time.time()
                    p = subprocess.run(["bash", "-c", "set -eo pipefail; " + line], cwd=work, env=env,
                                       stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                                       timeout=600)
                    note = "ran %s(%.1f s)" % ("as `%s` " % line if line != cmd else "",
                                                time.time() - t0)
                    if p.returncode != 0:
                        problems.append("exit %d:\n%s" % (p.returncode, p.stdout[-3000:]))
                elif kind == "make":
                    problems = self.check_make(cmd)
                    note = "checked (make target and sweep file exist)"
                    self.listed.append("%s: %s" % (where, cmd))
                else:
                    problems = self.check_names(cmd)
                    note = "checked (%s: names exist)" % kind
                    self.listed.append("%s: %s" % (where, cmd))
                self.counts[kind] = self.counts.get(kind, 0) + 1
                if problems or self.verbose:
                    print("%s  %-11s %s\n    %s" % (where, kind, cmd, note))
                for problem in problems:
                    print("    FAIL: %s" % problem)
                    ok = False
        finally:
            subprocess.run(["rm", "-rf", work])
        return ok


def main(argv):
    verbose = "-v" in argv
    args = [a for a in argv if a != "-v"]
    python_path = None
    if "--python-path" in args:
        i = args.index("--python-path")
        python_path = os.path.abspath(args[i + 1])
        del args[i:i + 2]
    if len(args) != 2:
        print(__doc__.split("\n\n")[1], file=sys.stderr)
        return 2
    source, binary = os.path.abspath(args[0]), os.path.abspath(args[1])
    files = [os.path.join(source, "README.md")] + sorted(
        os.path.join(source, "docs", f) for f in os.listdir(os.path.join(source, "docs"))
        if f.endswith(".md"))
    checker = Checker(source, binary, verbose, python_path)
    failed = []
    for path in files:
        for start, block in blocks_of(path):
            if not checker.run_block(path, block):
                failed.append("%s:%d" % (os.path.relpath(path, source), start))
        cells = python_cells(path)
        if cells and not checker.run_notebook(path, cells):
            failed.append("%s:%d (its python cells)" % (os.path.relpath(path, source), cells[0][0]))
    print("docs_commands: %s; the lines not run (checked less deeply):\n  %s"
          % (", ".join("%d %s" % (v, k) for k, v in sorted(checker.counts.items())),
             "\n  ".join(checker.listed)))
    if failed:
        print("docs_commands: FAIL in the blocks at " + ", ".join(failed))
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
