#!/bin/bash
# Submits array_sweep.sh as K tasks and merge_shards.sh to run once all of them succeeded.
# Usage: scripts/slurm/submit_array.sh SWEEP_FILE K   (other sbatch settings: edit the scripts)
set -euo pipefail
sweep=${1:?usage: submit_array.sh SWEEP_FILE K}
k=${2:?usage: submit_array.sh SWEEP_FILE K}
here=$(dirname "$0")
array=$(SWEEP=$sweep sbatch --parsable --export=ALL --array="0-$((k - 1))" "$here/array_sweep.sh")
merge=$(SWEEP=$sweep sbatch --parsable --export=ALL --dependency="afterok:${array%%;*}" "$here/merge_shards.sh")
echo "array job $array ($k tasks), merge job $merge after it"
