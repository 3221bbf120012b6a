#!/bin/bash
# A job array without MPI: task i of K runs every K-th job of the sweep (`--shard i/K`) into its
# own folder; merge_shards.sh then writes the table. Use it where MPI jobs queue long or are not
# allowed; a sweep of few, huge jobs balances better as one MPI job (mpi_sweep.sh), which also
# splits single jobs.
#
#   scripts/slurm/submit_array.sh sweeps/paper_fig5-13.json 16    # the array and the merge
#
#SBATCH --job-name=platoon-shard
#SBATCH --array=0-15
#SBATCH --ntasks=1
#SBATCH --cpus-per-task=16
#SBATCH --time=01:00:00
#SBATCH --output=platoon-shard-%A_%a.log
set -euo pipefail

SWEEP=${SWEEP:-sweeps/paper_fig5-13.json}
RESULTS=${RESULTS:-$PWD/results}
PLATOON=${PLATOON:-$PWD/build/platoon}
# Task i of the array (--array=0-(K-1)) is shard i/K. SHARDS (set by submit_array.sh) keeps K
# when a single failed task is run again: SHARDS=16 sbatch --array=5 array_sweep.sh
i=${SLURM_ARRAY_TASK_ID:?run as a job array}
K=${SHARDS:-${SLURM_ARRAY_TASK_COUNT:?run as a job array}}

export OMP_NUM_THREADS=${SLURM_CPUS_PER_TASK:-1}
# One folder per task (it may also be node-local scratch, copied back afterwards); a shared
# --results for all tasks works too, since blocks are written atomically under their own names.
"$PLATOON" sweep "$SWEEP" --shard "$i/$K" --results "$RESULTS/shards/$i" --threads "$OMP_NUM_THREADS" \
  --no-figures
