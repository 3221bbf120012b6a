#pragma once
//! The local runner: the job life cycle of work_list.h on the cores of one process. Blocks are
//! spread over threads (core/parallel.h), each computed on one thread and stored the moment it is
//! done, so an interrupt (SIGINT/SIGTERM via RunControl::cancel, seen inside the step loop) or
//! even kill -9 loses only the blocks in flight; the same command resumes with the rest. A job
//! that fails while computing is reported at the end and the others finish.

#include <atomic>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "io/provenance.h"
#include "kernel/simulate.h"
#include "sweep/plan/sweep_plan.h"
#include "sweep/run/sample_policy.h"
#include "sweep/run/sweep_progress.h"
#include "sweep/run/work_list.h"

namespace platoon {

//! How a task is computed; compute_block_task unless a test injects a fault.
using BlockCompute =
    std::function<ComputedBlock(const SweepPlan&, const BlockTask&, const RunControl&)>;

struct SweepRunOptions {
  std::filesystem::path results_dir = "results";
  bool force = false;  //!< compute every block again, even when the cache holds it
  int threads = 0;     //!< 0 = all cores
  const std::atomic<bool>* cancel = nullptr;
  SweepProgress* progress = nullptr;
  std::vector<std::size_t> only;  //!< job indices to run, in plan order; empty = all
  //! null: the sweep's own (sample_policy_for: its precision target, else FixedSamples)
  const SamplePolicy* policy = nullptr;
  BlockCompute compute;  //!< null: compute_block_task
};

//! Logs, once, the legal-but-unwise choices of the selected jobs (validate.h's warnings, counted)
//! and every job whose gains lie outside the string-stability region for its r.
void log_sweep_warnings(const SweepPlan& plan, const std::vector<std::size_t>& selected);

//! The line that says what the cache held and what is left, after the first round:
//! "sweep NAME: J job(s) x D D0 value(s), blocks of 500 samples: R reused, E to extend, C to
//! compute (S samples)" and `suffix`.
void log_work_plan(const SweepPlan& plan, std::size_t jobs, const WorkList& work, bool force,
                   const std::string& suffix = "");

//! Stamps every record with the run's provenance and its block counts (what job files show).
void stamp_records(SweepRunSummary& summary, const RunInfo& info,
                   const nlohmann::json& extra = nlohmann::json::object());

//! Runs (or reuses) the selected jobs; throws Cancelled when interrupted (the blocks done are on
//! disk). Jobs that failed are in the summary's failures, not thrown.
SweepRunSummary run_sweep(const SweepPlan& plan, const SweepRunOptions& options);

}  // namespace platoon
