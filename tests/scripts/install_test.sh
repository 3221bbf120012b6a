#!/usr/bin/env bash
# `cmake --install` puts the binary, its scripts and the Python package where they are found
# (issues 17 and 35):
#  1. install BUILD into a fresh temporary prefix: bin/platoon, share/platoon/scripts/ with every
#     scripts/*.py (every script a sweep runs: each "scripts/<name>.py" the engine's sources name)
#     and the modules they import, and the Python package under lib/python3.X/;
#  2. in an empty temporary folder outside the checkout, with a scrubbed environment (env -i:
#     PATH, HOME and MPLCONFIGDIR only; no PLATOON_SOURCE_DIR), the installed binary runs one sweep
#     of every kind: grid (a line figure on a log axis and a map), contrasts, precision, threshold,
#     search, stability, rare events (importance sampling); each must draw its figures (PNG and
#     SVG, figures/manifest.json "drawn"), write its index.html showing them and a copy of its
#     sweep file, and say nothing untrue for an installed copy ("make figures", "not found");
#     --no-figures gives a page that says so and names the installed script that draws them;
#  3. the Python package: imported by /usr/bin/python3 from the prefix (PYTHONPATH to the folder
#     the install names) in the scrubbed environment, it runs a sweep and draws its figures from
#     the installed scripts; installed with the Makefile's PREFIX (~/.local, HOME a temporary
#     folder), /usr/bin/python3 imports it with no PYTHONPATH at all (the user's site);
#  4. the control: the binary alone, copied to a prefix without share/, draws nothing and says
#     where it looked (so step 2 found the scripts from the binary's location, nothing else).
# Usage: install_test.sh BUILD_DIR
set -euo pipefail
build=$(cd "$1" && pwd)
source_dir=$(cd "$(dirname "$0")/../.." && pwd)
tmp=$(mktemp -d "${TMPDIR:-/tmp}/platoon-install-test.XXXXXX")
trap 'rm -rf "$tmp"' EXIT
fail() { echo "install_test: FAIL: $*" >&2; exit 1; }

cmake --install "$build" --prefix "$tmp/prefix" >"$tmp/install.log" || { cat "$tmp/install.log"; fail "cmake --install"; }
[ -x "$tmp/prefix/bin/platoon" ] || fail "no bin/platoon"
for s in "$source_dir"/scripts/*.py; do
  [ -f "$tmp/prefix/share/platoon/scripts/$(basename "$s")" ] || fail "scripts/$(basename "$s") is not installed"
done
# Every script the engine runs is installed (the class: plot_search.py once was not).
for s in $(grep -rhoE 'scripts/[a-z_0-9]+\.py' "$source_dir/engine" | sort -u); do
  [ -f "$tmp/prefix/share/platoon/$s" ] || fail "the engine runs $s, which is not installed"
done
# Every module a script imports from its own folder is installed beside it.
for s in "$tmp"/prefix/share/platoon/scripts/*.py; do
  for m in $(sed -n 's/^\(from\|import\) \([a-z_]*\).*/\2/p' "$s" | sort -u); do
    [ -f "$source_dir/scripts/$m.py" ] || continue  # not one of ours
    [ -f "$tmp/prefix/share/platoon/scripts/$m.py" ] || fail "$(basename "$s") imports $m, not installed"
  done
done
# The Python package, when this build has it (PLATOON_PYTHON; off in a sanitizer build).
package=0
ls "$build"/python/platoon/_platoon*.so >/dev/null 2>&1 && package=1
site=$(ls -d "$tmp"/prefix/lib/python3*/*-packages 2>/dev/null | head -1 || true)  # none: no package
if [ $package = 1 ]; then
  [ -n "$site" ] && [ -f "$site/platoon/__init__.py" ] && ls "$site"/platoon/_platoon*.so >/dev/null \
    || { cat "$tmp/install.log"; fail "no Python package under $tmp/prefix/lib/python3*/"; }
  grep -q "add it to PYTHONPATH" "$tmp/install.log" || fail "the install does not say where the package went"
else
  echo "install_test: this build has no Python package (PLATOON_PYTHON off): not checked" >&2
fi

mkdir -p "$tmp/work" "$tmp/home"
scrubbed=(env -i PATH=/usr/bin:/bin HOME="$tmp/home" MPLCONFIGDIR="$tmp/home/mpl")
base='"coordination": "cacc", "followers": 3, "T": 10, "h": 0.01'
w() { cat >"$tmp/work/$1.json"; }
w grid <<JSON
{"name": "grid", "description": "a grid of beacon periods and predecessors",
 "base": {$base},
 "axes": [{"field": "comms.beacon", "values": [0.1, 0.5]}, {"field": "r", "values": [1, 2]},
          {"field": "D0", "values": [6.25, 8.25]}],
 "figures": [{"name": "beacon", "x": "comms.beacon", "color": "r", "facet": "D0", "log": ["x"]},
             {"name": "beacon_map", "kind": "map", "x": "comms.beacon", "y": "r", "facet": "D0"}],
 "samples": 32, "seed": 3}
JSON
w contrasts <<JSON
{"name": "contrasts", "base": {$base},
 "axes": [{"field": "r", "values": [1, 2]}, {"field": "D0", "values": [6.25, 8.25]}],
 "contrasts": [{"name": "r2_vs_r1", "a": {"r": 2}, "b": {"r": 1}}],
 "samples": 64, "seed": 3}
JSON
w precision <<JSON
{"name": "precision", "base": {$base}, "axes": [{"field": "D0", "values": [7.25, 8.25]}],
 "precision": {"metric": "p_collision", "halfwidth": 0.1, "max_samples": 2000}, "seed": 3}
JSON
w threshold <<JSON
{"name": "threshold", "base": {$base},
 "axes": [{"field": "d", "values": [2, 8]}, {"field": "D0", "values": [7.25]}],
 "threshold": {"at_most": 0.5, "max_samples": 2000}, "seed": 3}
JSON
w search <<JSON
{"name": "search", "base": {$base}, "axes": [{"field": "D0", "values": [7.25]}],
 "search": [{"field": "d", "values": [1, 2, 4, 8, 16], "want": "smallest",
             "threshold": {"at_most": 0.3, "max_samples": 2000}}], "seed": 3}
JSON
w stability <<'JSON'
{"name": "stability", "kind": "stability", "r": [1, 2], "ka": 0.2, "hw": 0.86, "tau0": 0.5,
 "point": {"kv": 0.92, "kp": 0.03},
 "check": {"grid": [3, 3], "boundary_offset": 0.02, "w_min": 1e-3, "w_max": 1e2, "n_w": 200, "n_tau": 5}}
JSON
w rare <<JSON
{"name": "rare", "base": {$base, "pmf": {"sigma": 0.6},
                          "sampling": {"method": "importance", "pilot_samples": 200, "pilot_rounds": 3}},
 "axes": [{"field": "d", "values": [6, 10]}, {"field": "D0", "values": [7.25]}],
 "samples": 500, "seed": 3}
JSON

kinds="grid contrasts precision threshold search stability rare"
for k in $kinds; do
  (cd "$tmp/work" && "${scrubbed[@]}" "$tmp/prefix/bin/platoon" sweep "$k.json" --results out) \
    >"$tmp/$k.log" 2>&1 || { cat "$tmp/$k.log"; fail "the installed binary's $k sweep failed"; }
  out="$tmp/work/out/$k"
  grep -q '"status": "drawn"' "$out/figures/manifest.json" 2>/dev/null \
    || { cat "$tmp/$k.log" "$out/figures/manifest.json"; fail "$k: figures/manifest.json does not say drawn"; }
  pngs=$(cd "$out/figures" && ls ./*.png 2>/dev/null | wc -l)
  [ "$pngs" -ge 1 ] || { cat "$tmp/$k.log"; fail "$k: no figure drawn"; }
  for p in "$out"/figures/*.png; do
    [ -s "${p%.png}.svg" ] || fail "$k: $(basename "$p") has no SVG beside it"
    grep -q "src=\"figures/$(basename "$p")\"" "$out/index.html" || fail "$k: index.html does not show $(basename "$p")"
  done
  cmp -s "$out/sweep.json" "$tmp/work/$k.json" || fail "$k: sweep.json is not the sweep file"
  grep -q 'make figures' "$out/index.html" && fail "$k: the installed copy's page suggests make figures"
  grep -q 'not found' "$tmp/$k.log" && { cat "$tmp/$k.log"; fail "$k: the installed run missed a script or matplotlib"; }
  echo "install_test: $k: $pngs figure(s), index.html" >&2
done
out="$tmp/work/out/grid"
grep -q 'time between V2V broadcasts (s)' "$out/figures/beacon.svg" || fail "beacon.svg: x not labelled from the dictionary"
grep -q 'mathdefault{10^{' "$out/figures/beacon.svg" || fail "beacon.svg: no log-scale ticks on x"
[ -s "$tmp/work/out/contrasts/figures/contrast_r2_vs_r1.png" ] || fail "no contrast figure"
[ -s "$tmp/work/out/search/figures/search_0.png" ] || fail "no search figure"
[ -s "$tmp/work/out/stability/figures/fig4_stability_region.png" ] || fail "no Fig. 4"
grep -q 'id="probes"' "$tmp/work/out/search/index.html" || fail "the search's page has no probes"

# --no-figures: the page says so, and names the installed script that draws them.
(cd "$tmp/work" && "${scrubbed[@]}" "$tmp/prefix/bin/platoon" sweep grid.json --results nofig --no-figures) \
  >"$tmp/nofig.log" 2>&1 || { cat "$tmp/nofig.log"; fail "--no-figures sweep failed"; }
grep -q 'ran with --no-figures' "$tmp/work/nofig/grid/index.html" || fail "the --no-figures page does not say why"
grep -q "$tmp/prefix/share/platoon/scripts/draw_sweep.py" "$tmp/work/nofig/grid/index.html" \
  || fail "the --no-figures page does not name the installed draw_sweep.py"

# The Python package from the prefix, in the scrubbed environment: a sweep with its figures.
if [ $package = 1 ]; then
(cd "$tmp/work" && "${scrubbed[@]}" PYTHONPATH="$site" /usr/bin/python3 -c '
import os, platoon
s = platoon.sweep("grid.json", results="py", progress=False)
assert len(s.table) == 8, len(s.table)
assert os.path.exists(os.path.join(s.folder, "figures", "beacon.png")), "no figure from the package"
print("package ok:", platoon.__file__)
') >"$tmp/py.log" 2>&1 || { cat "$tmp/py.log"; fail "the installed Python package"; }
grep -q "package ok: $site/platoon" "$tmp/py.log" || { cat "$tmp/py.log"; fail "imported another copy of the package"; }
# With the Makefile's PREFIX (~/.local), /usr/bin/python3 reads it with no PYTHONPATH.
mkdir -p "$tmp/home2"
env HOME="$tmp/home2" cmake --install "$build" --prefix "$tmp/home2/.local" >"$tmp/install2.log" \
  || { cat "$tmp/install2.log"; fail "cmake --install into ~/.local"; }
(cd "$tmp/work" && env -i PATH=/usr/bin:/bin HOME="$tmp/home2" /usr/bin/python3 -c \
  'import platoon; print(platoon.__file__)') >"$tmp/user.log" 2>&1 \
  || { cat "$tmp/install2.log" "$tmp/user.log"; fail "/usr/bin/python3 does not import the package from ~/.local"; }
grep -q "$tmp/home2/.local/lib/python3" "$tmp/user.log" || { cat "$tmp/user.log"; fail "not the ~/.local copy"; }
fi

# The control: the same binary without its share/ draws nothing, and says so.
mkdir -p "$tmp/bare/bin" "$tmp/work2"
cp "$tmp/prefix/bin/platoon" "$tmp/bare/bin/"
cp "$tmp/work/grid.json" "$tmp/work2/"
(cd "$tmp/work2" && "${scrubbed[@]}" "$tmp/bare/bin/platoon" sweep grid.json --results out) >"$tmp/bare.log" 2>&1 \
  || { cat "$tmp/bare.log"; fail "the bare binary's sweep failed"; }
[ ! -e "$tmp/work2/out/grid/figures/beacon.png" ] || fail "the bare binary drew figures: found scripts elsewhere"
grep -q 'draw_sweep.py not found beside the binary' "$tmp/bare.log" || { cat "$tmp/bare.log"; fail "no warning naming where the scripts were looked for"; }
echo "install_test: ok: every kind of sweep drew its figures from $tmp/prefix in an empty folder" >&2
