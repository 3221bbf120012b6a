#!/usr/bin/env bash
# Runs tests/mpi/mpi_tiny.json through the real `platoon` and checks that every way of spreading it
# writes the same table.csv, byte for byte, as one plain process:
#   ranks:  mpirun with 1, 2 and 3 ranks; a rerun computes nothing (cache); a sweep half done by a
#           shard is finished by 3 ranks (resume with another K); a job that fails on a rank fails
#           alone, and the sweep exits 1 with the other jobs in the table
#   shards: --shard i/3 into three folders, then `platoon merge`; a missing shard is an error
#   interrupt: SIGTERM to mpirun -np 2 once a block is stored, then resumed by mpirun -np 3
#   importance: a cross-entropy sweep under mpirun -np 1, 2 and 3, two threads per rank, each
#           proposal tuned once over the ranks
# Usage: mpi_sweep_test.sh ranks|shards|interrupt|importance PLATOON SOURCE_DIR [MPIRUN]
set -euo pipefail

mode=$1
platoon=$2
src=$3
mpirun=${4:-mpirun}
sweep=$src/tests/mpi/mpi_tiny.json
name=mpi_tiny

work=$(mktemp -d "${TMPDIR:-/tmp}/platoon_mpi_test.XXXXXX")
trap 'rm -rf "$work"' EXIT

# One thread per process (2 shared cores): each rank computes one block at a time.
export OMP_NUM_THREADS=1
# Open MPI in containers: no ptrace-based single copy, no warnings about it.
export OMPI_MCA_btl_vader_single_copy_mechanism=none

fail() {
  echo "FAIL: $*" >&2
  exit 1
}

sweep_plain() { # results_dir [args...]
  local out=$1
  shift
  "$platoon" --log-level error sweep "$sweep" --results "$out" --no-figures "$@"
}

sweep_mpi() { # ranks results_dir [args...] (log on stderr kept in $work/log)
  local k=$1 out=$2
  shift 2
  "$mpirun" --allow-run-as-root --oversubscribe --bind-to none -np "$k" \
    "$platoon" sweep "$sweep" --results "$out" --no-figures "$@" 2>"$work/log" ||
    {
      cat "$work/log" >&2
      fail "mpirun -np $k exited with $?"
    }
}

same_table() { # results_dir label
  cmp -s "$work/plain/$name/table.csv" "$1/$name/table.csv" ||
    {
      diff "$work/plain/$name/table.csv" "$1/$name/table.csv" | head -20 >&2
      fail "$2: table.csv differs from the single-process run"
    }
  echo "ok: $2"
}

if [[ $mode == interrupt ]]; then
  sweep=$src/tests/mpi/mpi_interrupt.json
  name=mpi_interrupt
elif [[ $mode == importance ]]; then
  sweep=$src/tests/mpi/mpi_rare.json
  name=mpi_rare
fi

count_blocks() { # results_dir
  find "$1/.cache/blocks" -name '*.json' ! -name '*.tmp.*' 2>/dev/null | wc -l
}

sweep_plain "$work/plain"
[[ $mode == interrupt || $mode == importance || $(wc -l <"$work/plain/$name/table.csv") -eq 9 ]] ||
  fail "expected 4 jobs x 2 D0 rows"

case $mode in
ranks)
  for k in 1 2 3; do
    sweep_mpi "$k" "$work/np$k"
    same_table "$work/np$k" "mpirun -np $k"
  done
  grep -q "over 3 MPI ranks" "$work/log" || fail "-np 3 did not run distributed: $(cat "$work/log")"
  # a second run finds every job in the cache
  sweep_mpi 2 "$work/np2"
  grep -q "nothing to compute" "$work/log" || fail "rerun under MPI recomputed jobs: $(cat "$work/log")"
  same_table "$work/np2" "mpirun -np 2, rerun from the cache"
  # resume with another K: half the jobs done by one process, the rest by 3 ranks
  sweep_plain "$work/resume" --shard 0/2
  sweep_mpi 3 "$work/resume"
  grep -q "12 reused, 0 to extend, 12 to compute" "$work/log" ||
    fail "resume did not reuse the finished blocks: $(cat "$work/log")"
  same_table "$work/resume" "resumed by mpirun -np 3"
  # a job failing on whichever rank computes it: the others finish, the exit status says so
  bad=$("$platoon" sweep "$sweep" --dry-run 2>/dev/null | awk '$1 == 2 {print $2}')
  [[ -n $bad ]] || fail "no id for job 2 in the dry run"
  if PLATOON_TEST_FAIL_JOB=$bad "$mpirun" --allow-run-as-root --oversubscribe --bind-to none -np 3 \
    "$platoon" sweep "$sweep" --results "$work/failing" --no-figures 2>"$work/log"; then
    fail "a sweep with a failing job exited 0"
  fi
  grep -q "job 2 .* failed: .*injected fault" "$work/log" || fail "the failing job is not named: $(cat "$work/log")"
  [[ $(grep -c "^$bad," "$work/failing/$name/table.csv") -eq 0 ]] || fail "the failed job is in the table"
  [[ $(wc -l <"$work/failing/$name/table.csv") -eq 7 ]] || fail "the other 3 jobs are not all in the table"
  echo "ok: a job failing under MPI fails alone"
  ;;
shards)
  for i in 0 1 2; do sweep_plain "$work/shard$i" --shard "$i/3"; done
  [[ ! -e $work/shard0/$name ]] || fail "a shard wrote a sweep folder"
  "$platoon" --log-level error merge "$work/shard0" "$work/shard1/.cache" "$work/shard2/.cache/blocks" \
    --into "$work/merged/$name" --sweep "$sweep" --no-figures
  same_table "$work/merged" "3 shards merged"
  if "$platoon" --log-level off merge "$work/shard0" "$work/shard1" --into "$work/partial/$name" \
    --sweep "$sweep" --no-figures; then
    fail "merge without shard 2 succeeded"
  fi
  [[ ! -e $work/partial/$name/table.csv ]] || fail "merge without shard 2 wrote a table"
  echo "ok: merge without a shard fails"
  ;;
interrupt)
  "$mpirun" --allow-run-as-root --oversubscribe --bind-to none -np 2 \
    "$platoon" sweep "$sweep" --results "$work/cut" --no-figures 2>"$work/cut.log" &
  pid=$!
  for _ in $(seq 600); do # up to 60 s for the first blocks
    (($(count_blocks "$work/cut") >= 4)) && break
    sleep 0.1
  done
  kill -TERM "$pid"
  if wait "$pid"; then fail "mpirun finished before the signal: make the sweep longer"; fi
  [[ ${KEEP_LOG:-} ]] && cp "$work/cut.log" "$KEEP_LOG"
  done_blocks=$(count_blocks "$work/cut")
  ((done_blocks >= 1 && done_blocks < 108)) || fail "expected some but not all of 108 blocks stored, found $done_blocks"
  [[ ! -e $work/cut/$name/table.csv ]] || fail "the interrupted run wrote a table"
  echo "ok: interrupted with $done_blocks of 108 blocks stored"
  sweep_mpi 3 "$work/cut"
  grep -q ": $done_blocks reused, 0 to extend, $((108 - done_blocks)) to compute" "$work/log" ||
    fail "the resumed run did not reuse the stored blocks: $(cat "$work/log")"
  if find "$work/cut" -name "*.tmp.*" | grep -q .; then fail "temporary files left behind: $(find "$work/cut" -name "*.tmp.*")"; fi
  same_table "$work/cut" "resumed by mpirun -np 3"
  ;;
importance)
  # Rank 0 tunes each cross-entropy proposal once, the pilot on its two threads, and sends it to
  # the ranks with their first block of that (job, D0): one tuning per (job, D0) whatever the
  # number of ranks (issue 36: every rank tuned the same proposal again), the same table as one
  # process.
  [[ $(wc -l <"$work/plain/$name/table.csv") -eq 3 ]] || fail "expected 2 jobs x 1 D0 rows"
  for k in 1 2 3; do
    sweep_mpi "$k" "$work/np$k" --threads 2
    same_table "$work/np$k" "importance sampling, mpirun -np $k, 2 threads per rank"
    [[ $(find "$work/np$k/.cache" -name proposal.json | wc -l) -eq 2 ]] ||
      fail "mpirun -np $k: expected 2 tuned proposals in the cache"
    tunings=$(grep -c "proposal tuned" "$work/log" || true)
    [[ $tunings -eq 2 ]] || fail "mpirun -np $k: $tunings tunings logged over the ranks, expected 2 (one per job and D0)"
    echo "ok: mpirun -np $k tuned each proposal once ($tunings tunings)"
  done
  ;;
*) fail "unknown mode $mode" ;;
esac
