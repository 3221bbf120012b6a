#pragma once
//! A worker rank (1..K-1) of a distributed sweep (mpi_sweep.h): says hello with its plan's
//! fingerprint and its threads, then computes the tasks rank 0 sends, as many at once as it has
//! threads (task_pool.h), and sends each outcome back, until rank 0 says stop. It stores nothing:
//! rank 0 does, through the same work list as a local run.

#ifdef PLATOON_HAVE_MPI

#include <mpi.h>

#include "sweep/run/sweep_runner.h"

namespace platoon {

//! Runs the worker until rank 0 stops it; throws Cancelled when interrupted.
void run_mpi_worker(const SweepPlan& plan, const SweepRunOptions& options, MPI_Comm comm);

}  // namespace platoon

#endif  // PLATOON_HAVE_MPI
