#!/usr/bin/env bash
# CI for the distributed sweep (issue 5): installs Open MPI, builds with -DPLATOON_MPI=ON and runs
# the tests/mpi suite (1, 2, 3 ranks and 3 shards merged give the single-process table); then
# checks that a build with -DPLATOON_MPI=OFF still builds and passes those tests that need no MPI.
# Usage: scripts/ci_mpi.sh [BUILD_PREFIX]   (default build-ci-mpi; JOBS=N for parallel builds)
set -euo pipefail
cd "$(dirname "$0")/.."
prefix=${1:-build-ci-mpi}
jobs=${JOBS:-$(nproc)}

bash scripts/install_deps.sh --with-mpi

cmake -S . -B "$prefix" -DCMAKE_BUILD_TYPE=Release -DPLATOON_MPI=ON >/dev/null
cmake --build "$prefix" -j"$jobs"
ctest --test-dir "$prefix" --output-on-failure -R '^mpi/'

cmake -S . -B "$prefix-off" -DCMAKE_BUILD_TYPE=Release -DPLATOON_MPI=OFF >/dev/null
cmake --build "$prefix-off" -j"$jobs"
ctest --test-dir "$prefix-off" --output-on-failure -R '^mpi/'
if ctest --test-dir "$prefix-off" -N | grep -q 'mpi/ranks'; then
  echo "ci_mpi.sh: the MPI test exists in a build without MPI" >&2
  exit 1
fi
echo "ci_mpi.sh: MPI on and off both pass"
