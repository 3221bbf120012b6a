#!/bin/bash
# Submits array_sweep.sh as K tasks and merge_shards.sh to run once all of them succeeded. If a
# task fails, the merge never starts: run that task again with
# `SWEEP=FILE SHARDS=K sbatch --array=i scripts/slurm/array_sweep.sh`, then merge_shards.sh.
# Usage: scripts/slurm/submit_array.sh SWEEP_FILE K [SBATCH_OPTION...]
#   the options go to both sbatch calls and override the scripts' #SBATCH lines, e.g.
#   scripts/slurm/submit_array.sh sweeps/paper_fig5-13.json 8 --cpus-per-task=4 --partition=short
# PLATOON (build/platoon) and RESULTS (results) are passed on to the jobs, which run in the
# folder this is called from (the logs go there too).
set -euo pipefail
sweep=${1:?usage: submit_array.sh SWEEP_FILE K [SBATCH_OPTION...]}
k=${2:?usage: submit_array.sh SWEEP_FILE K [SBATCH_OPTION...]}
shift 2
here=$(cd "$(dirname "$0")" && pwd)
export SWEEP=$sweep SHARDS=$k
array=$(sbatch --parsable --export=ALL --array="0-$((k - 1))" "$@" "$here/array_sweep.sh")
array=${array%%;*}  # --parsable prints id or id;cluster
merge=$(sbatch --parsable --export=ALL --dependency="afterok:$array" "$@" "$here/merge_shards.sh")
merge=${merge%%;*}
echo "array job $array ($k tasks), merge job $merge after it"
