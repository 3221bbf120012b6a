#!/usr/bin/env bash
# Copies the small outputs of finished sweeps (table with its dictionary and provenance,
# comparison, contrasts, PNG figures; region.csv and checks.csv of a stability sweep; probes and
# search.json of a search sweep) from
# results/<sweep>/ to results/published/<sweep>/, the committed reproduction the README points to,
# and writes its index.html there (scripts/write_page.py: the page of what was copied, with
# relative links only, so it works wherever the folder is).
# Usage: scripts/publish_results.sh [--figures-only] SWEEP...
#          (default: paper_table1 paper_fig5-13 paper_fig14-15)
#   --figures-only  replace only the figures and the page, keeping the published data files as
#                   they are (after a change to the figures: the tables must stay byte-identical)
set -euo pipefail
cd "$(dirname "$0")/.."
figures_only=0
if [ "${1:-}" = --figures-only ]; then
  figures_only=1
  shift
fi
sweeps=("$@")
[ ${#sweeps[@]} -gt 0 ] || sweeps=(paper_table1 paper_fig5-13 paper_fig14-15)
for s in "${sweeps[@]}"; do
  src="results/$s"
  dst="results/published/$s"
  if [ ! -f "$src/table.csv" ] && [ ! -f "$src/region.csv" ]; then
    echo "publish_results.sh: $src/table.csv not found: run 'make sweep SWEEP=$s' first" >&2
    exit 2
  fi
  if [ "$figures_only" = 1 ]; then
    [ -d "$dst" ] || { echo "publish_results.sh: --figures-only: $dst does not exist" >&2; exit 2; }
    rm -rf "$dst/figures"
  else
    rm -rf "$dst"
    mkdir -p "$dst"
    for f in table.csv table.columns.json table.provenance.json comparison.md comparison.csv \
             contrasts.csv region.csv checks.csv probes.csv probes.columns.json search.json; do
      if [ -f "$src/$f" ]; then cp "$src/$f" "$dst/"; fi
    done
  fi
  mkdir -p "$dst/figures"
  # Every PNG but the continuation pages of the generic figures (metrics_P_2, distributions_2, ...:
  # a gain map of 975 jobs has dozens), which `make sweep SWEEP=...` draws again in seconds.
  for f in "$src"/figures/*.png; do
    [ -e "$f" ] || continue
    case $(basename "$f") in
    metrics_*_[0-9].png | metrics_*_[0-9][0-9].png | distributions_[2-9].png | distributions_[0-9][0-9].png) ;;
    *) cp "$f" "$dst/figures/" ;;
    esac
  done
  /usr/bin/python3 scripts/write_page.py "$dst"
  echo "published $dst" >&2
done
