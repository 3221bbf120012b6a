#!/usr/bin/env bash
# Progress under a precision target, in one process and under mpirun -np 2 (issue 17, issue 21):
# each job is logged done exactly once ("job k/n done"), k <= n on every line and the k are
# 1..n, although the target takes several rounds; both runs write the same table.
# Usage: mpi_progress_test.sh PLATOON SOURCE_DIR [MPIRUN]
set -euo pipefail

platoon=$1
src=$2
mpirun=${3:-}
sweep=$src/tests/mpi/mpi_precision.json
work=$(mktemp -d "${TMPDIR:-/tmp}/platoon_mpi_progress.XXXXXX")
trap 'rm -rf "$work"' EXIT
export OMP_NUM_THREADS=1
export OMPI_MCA_btl_vader_single_copy_mechanism=none

fail() {
  echo "FAIL: $*" >&2
  exit 1
}

check_log() { # log label
  local lines
  lines=$(grep -o 'job [0-9]*/[0-9]* done' "$1" | sed 's/job \([0-9]*\)\/\([0-9]*\) done/\1 \2/') ||
    fail "$2: no job lines: $(cat "$1")"
  [[ $(wc -l <<<"$lines") -eq 3 ]] || fail "$2: expected 3 job lines, got: $lines"
  local i=1
  while read -r k n; do
    [[ $k -le $n ]] || fail "$2: job $k/$n done: the counter passed its total"
    [[ $n -eq 3 && $k -eq $i ]] || fail "$2: job $k/$n done, expected $i/3"
    i=$((i + 1))
  done <<<"$lines"
  echo "ok: $2"
}

"$platoon" sweep "$sweep" --results "$work/plain" --no-figures --threads 2 2>"$work/plain.log"
check_log "$work/plain.log" "one process"
if [[ -n $mpirun ]]; then
  "$mpirun" --allow-run-as-root --oversubscribe --bind-to none -np 2 \
    "$platoon" sweep "$sweep" --results "$work/np2" --no-figures 2>"$work/np2.log" ||
    fail "mpirun -np 2 exited with $?: $(cat "$work/np2.log")"
  grep -q "MPI ranks" "$work/np2.log" || fail "-np 2 did not run distributed: $(cat "$work/np2.log")"
  check_log "$work/np2.log" "mpirun -np 2"
  cmp -s "$work/plain/mpi_precision/table.csv" "$work/np2/mpi_precision/table.csv" ||
    fail "mpirun -np 2 wrote another table"
fi
