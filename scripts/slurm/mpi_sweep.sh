#!/bin/bash
# One MPI job: rank 0 hands out the sweep's blocks (500 samples of one job and D0, the units of the
# block cache, costliest job first) to every rank, each rank computing on all the cores Slurm
# gives it (OpenMP), and stores each block as it comes back. Results on a shared file system; an
# interrupted (or timed-out) run keeps every block it stored: submit it again, with any node
# count, and it computes only what is left.
#
#   sbatch scripts/slurm/mpi_sweep.sh                         # sweeps/paper_fig5-13.json
#   sbatch --nodes=8 scripts/slurm/mpi_sweep.sh sweeps/my_map.json   # or SWEEP=... in the environment
#
#SBATCH --job-name=platoon-mpi
#SBATCH --nodes=4
#SBATCH --ntasks-per-node=1
#SBATCH --cpus-per-task=32
#SBATCH --time=02:00:00
#SBATCH --output=platoon-mpi-%j.log
set -euo pipefail

SWEEP=${1:-${SWEEP:-sweeps/paper_fig5-13.json}}
RESULTS=${RESULTS:-$PWD/results}
PLATOON=${PLATOON:-$PWD/build/platoon}

# One rank per node (or per socket: --ntasks-per-node=2 and half the cpus), OpenMP inside it.
export OMP_NUM_THREADS=${SLURM_CPUS_PER_TASK:-1}
export OMP_PLACES=cores OMP_PROC_BIND=close
# Blocks are 500 samples, fixed (the cache's unit, so any rank count gives the same blocks and
# the same bits): a sweep keeps at most (its samples / 500 per job and D0) ranks busy.

# srun starts the ranks through the site's MpiDefault (PMIx for Debian's Open MPI: see
# `srun --mpi=list`); SRUN_MPI=pmix (or pmi2) chooses it where MpiDefault is none, since without
# PMI every rank would run the whole sweep alone. With a module-provided Open MPI,
# `mpirun --map-by ppr:1:node:pe=$OMP_NUM_THREADS` does the same.
srun ${SRUN_MPI:+--mpi="$SRUN_MPI"} --cpus-per-task="$OMP_NUM_THREADS" \
  "$PLATOON" sweep "$SWEEP" --results "$RESULTS" --no-figures

# The figures need matplotlib, often missing on compute nodes: draw them where it is installed.
#   make figures SWEEP=$(basename "$SWEEP" .json)
