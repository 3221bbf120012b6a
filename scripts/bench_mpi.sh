#!/usr/bin/env bash
# Wall times of one sweep spread in different ways (docs/CLUSTER.md): one process with 1 and with
# all threads, mpirun with K ranks of one thread each (rank 0 handing out the 500-sample blocks of
# the cache and computing too, or only coordinating),
# and a static split (K shards run at once, as a job array would). Every run starts from an empty
# results folder; each is repeated and the best wall time kept; every table is checked identical
# to the first.
# Usage: scripts/bench_mpi.sh PLATOON SWEEP_FILE [K=2] [REPEATS=3]
set -euo pipefail
platoon=$1
sweep=$2
k=${3:-2}
repeats=${4:-3}
name=$(python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["name"])' "$sweep")
work=$(mktemp -d "${TMPDIR:-/tmp}/platoon_bench.XXXXXX")
trap 'rm -rf "$work"' EXIT
export OMPI_MCA_btl_vader_single_copy_mechanism=none
mpirun=(mpirun --allow-run-as-root --oversubscribe --bind-to none)
cores=$(nproc)

now() { date +%s.%N; }

# seconds in bash's `times` format (0m3.870s)
secs() { echo "$1" | sed -E 's/([0-9]+)m([0-9.]+)s/\1*60+\2/' | bc -l; }

# run LABEL COMMAND...: best wall time of $repeats runs, each into a fresh folder $work/out, with
# the CPU seconds (user + system, all processes) of that run
run() {
  local label=$1 best="" cpu="" t0 t1 dt u s
  shift
  for _ in $(seq "$repeats"); do
    rm -rf "$work/out"
    t0=$(now)
    (
      "$@" >/dev/null 2>"$work/log" || exit 1
      times >"$work/times"
    ) || {
      cat "$work/log" >&2
      echo "bench_mpi.sh: $label failed" >&2
      exit 1
    }
    t1=$(now)
    dt=$(echo "$t1 - $t0" | bc -l)
    read -r u s < <(sed -n 2p "$work/times")
    if [[ -z $best ]] || (($(echo "$dt < $best" | bc -l))); then
      best=$dt
      cpu=$(echo "$(secs "$u") + $(secs "$s")" | bc -l)
    fi
  done
  if [[ -f $work/out/$name/table.csv ]]; then
    if [[ -f $work/ref.csv ]]; then
      cmp -s "$work/ref.csv" "$work/out/$name/table.csv" || {
        echo "bench_mpi.sh: $label wrote another table" >&2
        exit 1
      }
    else
      cp "$work/out/$name/table.csv" "$work/ref.csv"
    fi
  fi
  printf '| %-46s | %7.2f | %7.2f |\n' "$label" "$best" "$cpu"
}

plain() { OMP_NUM_THREADS=$1 "$platoon" sweep "$sweep" --results "$work/out" --no-figures --threads "$1"; }
ranks() { OMP_NUM_THREADS=1 "${mpirun[@]}" -np "$1" "$platoon" sweep "$sweep" --results "$work/out" --no-figures; }
coordinator() { PLATOON_MPI_ROOT_COMPUTES=0 ranks "$1"; }
static_split() {
  local pids=() i
  for ((i = 0; i < $1; ++i)); do
    OMP_NUM_THREADS=1 "$platoon" sweep "$sweep" --results "$work/out" --no-figures --threads 1 --shard "$i/$1" &
    pids+=($!)
  done
  for p in "${pids[@]}"; do wait "$p"; done
  OMP_NUM_THREADS=1 "$platoon" sweep "$sweep" --results "$work/out" --no-figures --threads 1 # the table
}

echo "sweep $name on $(nproc) cores ($(uname -n)), best of $repeats, load before: $(cut -d' ' -f1-3 /proc/loadavg)"
echo
echo "| how | wall s | CPU s |"
echo "|---|---|---|"
run "1 process, 1 thread" plain 1
run "1 process, $cores threads" plain "$cores"
run "mpirun -np $k, 1 thread each (dynamic, 500-sample blocks)" ranks "$k"
run "mpirun -np $k, rank 0 only coordinates" coordinator "$k"
run "$k shards at once, 1 thread each (static)" static_split "$k"
