#pragma once
//! A sweep spread over the processes of an MPI launch (`mpirun -np K platoon sweep FILE`): the
//! entry point. It starts MPI only when a launcher started this process with more than one rank
//! (mpi_launch.h), then rank 0 runs the coordinator (mpi_coordinator.h) and the others a worker
//! (mpi_worker.h); the messages are in mpi_transport.h. The unit of work is a block of one
//! (job, D0), as in a local run (work_list.h), and rank 0 stores every block through the same work
//! list, so tables are bit-identical whatever K, an interrupted run keeps every block stored, and
//! it resumes with any K (or without MPI).

#include <optional>

#include "sweep/run/sweep_runner.h"

namespace platoon {

struct DistributedOptions {
  bool root_computes = true;  //!< rank 0 computes blocks too (false: a pure coordinator)
};

//! The options the environment asks for: $PLATOON_MPI_ROOT_COMPUTES ("0": rank 0 only
//! coordinates).
DistributedOptions distributed_options_from_env();

//! True when this build can distribute (compiled with MPI).
bool mpi_available();

//! Runs the sweep: distributed when launched by MPI with more than one process, otherwise exactly
//! run_sweep(plan, options). Returns the summary on rank 0 (and in a plain run); nullopt on the
//! other ranks, which must then write nothing and exit 0. MPI is initialised and finalised inside.
//! Throws Cancelled when interrupted (the blocks stored are kept), and on rank 0 rethrows the
//! first error that stopped the run after the other ranks have stopped.
std::optional<SweepRunSummary> run_sweep_distributed(
    const SweepPlan& plan, const SweepRunOptions& options,
    const DistributedOptions& distributed = distributed_options_from_env());

}  // namespace platoon
