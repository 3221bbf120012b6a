#include "sweep/mpi/mpi_sweep.h"

#include <cstdlib>
#include <string>

#include "sweep/mpi/mpi_launch.h"
#include "sweep/sweep_log.h"

#ifdef PLATOON_HAVE_MPI
#include <mpi.h>

#include <exception>

#include "sweep/mpi/mpi_coordinator.h"
#include "sweep/mpi/mpi_transport.h"
#include "sweep/mpi/mpi_worker.h"
#endif

namespace platoon {

DistributedOptions distributed_options_from_env() {
  DistributedOptions o;
  if (const char* v = std::getenv("PLATOON_MPI_ROOT_COMPUTES"); v && std::string(v) == "0")
    o.root_computes = false;
  return o;
}

#ifndef PLATOON_HAVE_MPI

bool mpi_available() {
  return false;
}

std::optional<SweepRunSummary> run_sweep_distributed(const SweepPlan& plan,
                                                     const SweepRunOptions& options,
                                                     const DistributedOptions& /*distributed*/) {
  if (detect_mpi_launch().distributed()) {
    // Every rank would run the whole sweep; let rank 0 do it and the others step aside.
    if (is_secondary_mpi_rank()) return std::nullopt;
    sweep_log().warn(
        "launched by MPI, but this platoon was built without MPI: rank 0 runs the whole sweep");
  }
  return run_sweep(plan, options);
}

#else  // PLATOON_HAVE_MPI

bool mpi_available() {
  return true;
}

std::optional<SweepRunSummary> run_sweep_distributed(const SweepPlan& plan,
                                                     const SweepRunOptions& options,
                                                     const DistributedOptions& distributed) {
  if (!detect_mpi_launch().distributed()) return run_sweep(plan, options);
  int initialized = 0, finalized = 0;
  mpi::check(MPI_Initialized(&initialized), "MPI_Initialized");
  mpi::check(MPI_Finalized(&finalized), "MPI_Finalized");
  if (finalized) return run_sweep(plan, options);  // MPI cannot start twice in one process
  if (!initialized) {
    int provided = 0;
    mpi::check(MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided),
               "MPI_Init_thread");
  }
  MPI_Comm comm;
  mpi::check(MPI_Comm_dup(MPI_COMM_WORLD, &comm), "MPI_Comm_dup");
  int rank = 0, size = 1;
  MPI_Comm_rank(comm, &rank);
  MPI_Comm_size(comm, &size);
  const auto finalize = [&] {
    MPI_Comm_free(&comm);
    if (!initialized) MPI_Finalize();
  };
  if (size == 1) {
    finalize();
    return run_sweep(plan, options);
  }
  // On Cancelled the ranks leave without the closing barrier: the launcher is ending them all.
  if (rank != 0) {
    run_mpi_worker(plan, options, comm);
    mpi::barrier_polling(comm, options.cancel);
    finalize();
    return std::nullopt;
  }
  std::exception_ptr error;
  SweepRunSummary summary;
  try {
    summary = run_mpi_coordinator(plan, options, distributed, comm, size);
  } catch (const Cancelled&) {
    throw;
  } catch (...) {
    error = std::current_exception();  // the workers have all been stopped: leave together
  }
  mpi::barrier_polling(comm, options.cancel);
  finalize();
  if (error) std::rethrow_exception(error);
  return summary;
}

#endif  // PLATOON_HAVE_MPI

}  // namespace platoon
