#!/usr/bin/env bash
# `cmake --install` puts the binary and its scripts where the binary finds them (issue 17):
#  1. install BUILD into a fresh temporary prefix: bin/platoon and share/platoon/scripts/ with
#     every plot_*.py, write_page.py and the modules they import;
#  2. in an empty temporary folder outside the checkout, with a scrubbed environment (env -i:
#     PATH, HOME and MPLCONFIGDIR only; no PLATOON_SOURCE_DIR), the installed binary runs a tiny
#     sweep: its figures (PNG and SVG), its contrast figure and its index.html must be written,
#     the x axis labelled from the data dictionary ("time between V2V broadcasts (s)", not
#     comms.beacon) on a log scale (the spec's "log": ["x"]: ticks 10^k);
#  3. the control: the binary alone, copied to a prefix without share/, draws nothing and says
#     where it looked (so step 2 found the scripts from the binary's location, nothing else).
# Usage: install_test.sh BUILD_DIR
set -euo pipefail
build=$(cd "$1" && pwd)
tmp=$(mktemp -d "${TMPDIR:-/tmp}/platoon-install-test.XXXXXX")
trap 'rm -rf "$tmp"' EXIT
fail() { echo "install_test: FAIL: $*" >&2; exit 1; }

cmake --install "$build" --prefix "$tmp/prefix" >"$tmp/install.log" || { cat "$tmp/install.log"; fail "cmake --install"; }
[ -x "$tmp/prefix/bin/platoon" ] || fail "no bin/platoon"
for s in plot_figures.py plot_contrasts.py plot_fig4.py write_page.py sweep_labels.py plot_setup.py; do
  [ -f "$tmp/prefix/share/platoon/scripts/$s" ] || fail "no share/platoon/scripts/$s"
done
# Every module a script imports from its own folder is installed beside it.
for s in "$tmp"/prefix/share/platoon/scripts/*.py; do
  for m in $(sed -n 's/^\(from\|import\) \([a-z_]*\).*/\2/p' "$s" | sort -u); do
    [ -f "$(dirname "$0")/../../scripts/$m.py" ] || continue  # not one of ours
    [ -f "$tmp/prefix/share/platoon/scripts/$m.py" ] || fail "$(basename "$s") imports $m, not installed"
  done
done

mkdir -p "$tmp/work" "$tmp/home"
cat >"$tmp/work/tiny.json" <<'JSON'
{"name": "tiny",
 "base": {"coordination": "cacc", "followers": 3, "T": 10, "h": 0.01},
 "axes": [{"field": "comms.beacon", "values": [0.1, 0.5]}, {"field": "r", "values": [1, 2]},
          {"field": "D0", "values": [6.25, 8.25]}],
 "figures": [{"name": "beacon", "x": "comms.beacon", "color": "r", "facet": "D0", "log": ["x"]}],
 "contrasts": [{"name": "r2_vs_r1", "a": {"r": 2, "comms.beacon": 0.1}, "b": {"r": 1, "comms.beacon": 0.5}}],
 "samples": 32, "seed": 3}
JSON
scrubbed=(env -i PATH=/usr/bin:/bin HOME="$tmp/home" MPLCONFIGDIR="$tmp/home/mpl")
(cd "$tmp/work" && "${scrubbed[@]}" "$tmp/prefix/bin/platoon" sweep tiny.json --results out) \
  >"$tmp/run.log" 2>&1 || { cat "$tmp/run.log"; fail "the installed binary's sweep failed"; }
out="$tmp/work/out/tiny"
for f in figures/beacon.png figures/beacon.svg figures/contrast_r2_vs_r1.png figures/distributions_1.png index.html; do
  [ -s "$out/$f" ] || { cat "$tmp/run.log"; fail "no $f from the installed binary"; }
done
grep -q 'time between V2V broadcasts (s)' "$out/figures/beacon.svg" || fail "beacon.svg: x not labelled from the dictionary"
grep -q 'mathdefault{10^{' "$out/figures/beacon.svg" || fail "beacon.svg: no log-scale ticks on x"
grep -q 'src="figures/beacon.png"' "$out/index.html" || fail "index.html does not show beacon.png"
grep -q 'not found' "$tmp/run.log" && { cat "$tmp/run.log"; fail "the installed run missed a script or matplotlib"; }

# The control: the same binary without its share/ draws nothing, and says so.
mkdir -p "$tmp/bare/bin" "$tmp/work2"
cp "$tmp/prefix/bin/platoon" "$tmp/bare/bin/"
cp "$tmp/work/tiny.json" "$tmp/work2/"
(cd "$tmp/work2" && "${scrubbed[@]}" "$tmp/bare/bin/platoon" sweep tiny.json --results out) >"$tmp/bare.log" 2>&1 \
  || { cat "$tmp/bare.log"; fail "the bare binary's sweep failed"; }
[ ! -e "$tmp/work2/out/tiny/figures/beacon.png" ] || fail "the bare binary drew figures: found scripts elsewhere"
grep -q 'plot_figures.py not found beside the binary' "$tmp/bare.log" || { cat "$tmp/bare.log"; fail "no warning naming where the scripts were looked for"; }
echo "install_test: ok: $(ls "$out/figures" | wc -l) figure files and index.html from $tmp/prefix/bin/platoon in an empty folder" >&2
