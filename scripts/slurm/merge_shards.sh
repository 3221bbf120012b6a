#!/bin/bash
# After the job array (array_sweep.sh): gathers the shards' blocks (their .cache/blocks/) into
# results/ and writes results/<sweep>/table.csv and summary.json exactly as one run would. Fails,
# naming them, if a job's blocks are missing (a task that failed or timed out): rerun that task,
# then this.
#
#SBATCH --job-name=platoon-merge
#SBATCH --ntasks=1
#SBATCH --cpus-per-task=1
#SBATCH --time=00:15:00
#SBATCH --output=platoon-merge-%j.log
set -euo pipefail

SWEEP=${SWEEP:-sweeps/paper_fig5-13.json}
RESULTS=${RESULTS:-$PWD/results}
PLATOON=${PLATOON:-$PWD/build/platoon}
name=$(basename "$SWEEP" .json)  # the sweeps in sweeps/ are named after their files

"$PLATOON" merge "$RESULTS"/shards/* --into "$RESULTS/$name" --sweep "$SWEEP" --no-figures
