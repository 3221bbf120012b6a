#pragma once
//! The runner: a plan's jobs one after another, each on all cores through the kernel's own pool
//! (simulate), each written as soon as it is done (job_store.h), jobs with a trustworthy file
//! skipped. Cancellation (SIGINT/SIGTERM via RunControl::cancel) stops it promptly with every
//! finished job kept; the Cancelled exception then propagates to the command.
//!
//! The unit of work is (job, sample range): run_job_range computes any range of a job's samples
//! and tallies of disjoint ranges merge exactly (stats/tally.h), so ranks or shards can split one
//! job in fixed chunks and finish it with store_job_result; `only` restricts a run to some jobs
//! (shard_jobs in sweep_plan.h).

#include <atomic>
#include <cstdint>
#include <filesystem>
#include <vector>

#include "kernel/simulate.h"
#include "sweep/job_store.h"
#include "sweep/sweep_plan.h"

namespace platoon {

//! What a runner reports while it works; every method may be left as is. samples_done is called
//! from worker threads, serialised by the kernel.
struct SweepProgress {
  virtual ~SweepProgress() = default;
  //! Before the first job: how many jobs and samples will be computed (reused ones excluded).
  virtual void begin(std::size_t /*jobs_to_run*/, std::int64_t /*samples_to_run*/) {}
  virtual void job_begin(const SweepJob& /*job*/, std::size_t /*k*/, std::size_t /*jobs_to_run*/) {}
  virtual void samples_done(std::int64_t /*samples*/) {}
  virtual void job_end(const SweepJob& /*job*/, std::size_t /*k*/, std::size_t /*jobs_to_run*/,
                       double /*wall_s*/) {}
  virtual void end() {}
};

struct SweepRunOptions {
  std::filesystem::path results_dir = "results";
  bool force = false;  //!< recompute jobs even when a trustworthy file exists
  int threads = 0;     //!< 0 = all cores
  const std::atomic<bool>* cancel = nullptr;
  SweepProgress* progress = nullptr;
  std::vector<std::size_t> only;  //!< job indices to run, in plan order; empty = all
};

struct SweepRunSummary {
  std::vector<JobRecord> records;  //!< of the jobs run or reused, in plan order
  std::size_t computed = 0, reused = 0;
  std::int64_t samples_computed = 0;
  double wall_s = 0;
};

//! Logs, once, the legal-but-unwise choices of the selected jobs (validate.h's warnings, counted)
//! and every job whose gains lie outside the string-stability region for its r.
void log_sweep_warnings(const SweepPlan& plan, const std::vector<std::size_t>& selected);

//! Tallies of samples [first, first + count) of every D0 of a job.
std::vector<Tally> run_job_range(const SweepJob& job, std::int64_t first, std::int64_t count,
                                 const RunControl& control);

//! Runs (or reuses) the selected jobs; throws Cancelled when interrupted (finished jobs are on
//! disk).
SweepRunSummary run_sweep(const SweepPlan& plan, const SweepRunOptions& options);

}  // namespace platoon
