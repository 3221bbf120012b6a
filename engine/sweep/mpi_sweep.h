#pragma once
//! A sweep spread over the processes of an MPI launch (`mpirun -np K platoon sweep FILE`).
//!
//! Master/worker: rank 0 looks up the cache, cuts the jobs left into fixed-size sample chunks
//! (work_chunks.h) and hands them out on request, costliest job first; every rank computes its
//! chunks on all its cores (the kernel's OpenMP pool) and sends back the lossless tallies. Rank 0
//! is a worker too: a thread of its own computes chunks while its main thread answers requests
//! (it polls, sleeping between polls, so it costs no core), because on a cluster a rank owns its
//! cores and a pure coordinator would leave them idle. Rank 0 merges each job's chunks in sample
//! order and stores the job as soon as its last chunk is in (job_store.h), exactly as a
//! single-process run does, so tables are bit-identical whatever K, an interrupted run keeps
//! every finished job, and it resumes with any K (or without MPI).
//!
//! Only rank 0's main thread and the workers' main threads call MPI (MPI_THREAD_FUNNELED).
//! Waiting ranks poll with short sleeps rather than spin in MPI, so ranks that share cores (the
//! oversubscribed CI case) do not steal them from those computing.

#include <cstdint>
#include <optional>

#include "sweep/sweep_runner.h"
#include "sweep/work_chunks.h"

namespace platoon {

struct DistributedOptions {
  //! Samples (of every D0) per chunk; 0: $PLATOON_CHUNK_SAMPLES, else kDefaultChunkSamples.
  std::int64_t chunk_samples = 0;
  bool root_computes = true;  //!< rank 0 computes chunks too (false: a pure coordinator)
};

//! The options the environment asks for: $PLATOON_CHUNK_SAMPLES (samples per chunk, see
//! resolve_chunk_samples) and $PLATOON_MPI_ROOT_COMPUTES ("0": rank 0 only coordinates).
DistributedOptions distributed_options_from_env();

//! True when this build can distribute (compiled with MPI).
bool mpi_available();

//! Runs the sweep: distributed when launched by MPI with more than one process (mpi_launch.h),
//! otherwise exactly run_sweep(plan, options). Returns the summary on rank 0 (and in a plain run);
//! nullopt on the other ranks, which must then write nothing and exit 0. MPI is initialised and
//! finalised inside. Throws Cancelled when interrupted (finished jobs are on disk), and on rank 0
//! rethrows the first error of any rank after the others have stopped.
std::optional<SweepRunSummary> run_sweep_distributed(
    const SweepPlan& plan, const SweepRunOptions& options,
    const DistributedOptions& distributed = distributed_options_from_env());

}  // namespace platoon
