#pragma once
//! Rank 0 of a distributed sweep (mpi_sweep.h): the job life cycle of work_list.h, with the
//! blocks handed out to ranks instead of threads. It looks up the cache, sends each worker rank
//! up to as many tasks as it has threads (costliest job first), stores every block that comes
//! back at once (the same WorkList::complete a local run calls), and computes too, in a task pool
//! of its own, unless told to only coordinate. A job that fails on any rank fails alone; an error
//! that stops the run (a block that cannot be stored, a rank that planned another sweep) stops the
//! hand-out, waits for the tasks out, stops every rank and is rethrown.

#ifdef PLATOON_HAVE_MPI

#include <mpi.h>

#include "sweep/run/sweep_runner.h"

namespace platoon {

struct DistributedOptions;

//! Runs the sweep from rank 0 over `ranks` ranks of `comm`; throws Cancelled when interrupted
//! (the blocks stored are kept).
SweepRunSummary run_mpi_coordinator(const SweepPlan& plan, const SweepRunOptions& options,
                                    const DistributedOptions& distributed, MPI_Comm comm,
                                    int ranks);

}  // namespace platoon

#endif  // PLATOON_HAVE_MPI
