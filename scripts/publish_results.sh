#!/usr/bin/env bash
# Copies the small outputs of finished sweeps (table with its dictionary and provenance,
# comparison, contrasts, PNG figures) from
# results/<sweep>/ to results/published/<sweep>/, the committed reproduction the README points to.
# Usage: scripts/publish_results.sh SWEEP... (default: paper_table1 paper_fig5-13 paper_fig14-15)
set -euo pipefail
cd "$(dirname "$0")/.."
sweeps=("$@")
[ ${#sweeps[@]} -gt 0 ] || sweeps=(paper_table1 paper_fig5-13 paper_fig14-15)
for s in "${sweeps[@]}"; do
  src="results/$s"
  dst="results/published/$s"
  if [ ! -f "$src/table.csv" ]; then
    echo "publish_results.sh: $src/table.csv not found: run 'make sweep SWEEP=$s' first" >&2
    exit 2
  fi
  rm -rf "$dst"
  mkdir -p "$dst/figures"
  cp "$src/table.csv" "$dst/"
  for f in table.columns.json table.provenance.json comparison.md comparison.csv contrasts.csv; do
    [ -f "$src/$f" ] && cp "$src/$f" "$dst/"
  done
  # Every PNG but the continuation pages of the generic figures (metrics_P_2, distributions_2, ...:
  # a gain map of 975 jobs has dozens), which `make sweep SWEEP=...` draws again in seconds.
  for f in "$src"/figures/*.png; do
    [ -e "$f" ] || continue
    case $(basename "$f") in
    metrics_*_[0-9].png | metrics_*_[0-9][0-9].png | distributions_[2-9].png | distributions_[0-9][0-9].png) ;;
    *) cp "$f" "$dst/figures/" ;;
    esac
  done
  echo "published $dst" >&2
done
