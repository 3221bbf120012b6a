#pragma once
//! What a sweep has left to compute once the cache is looked up, and about how long it takes:
//! `platoon sweep --dry-run`'s closing lines. The cache is read as a run would (the first round of
//! the job life cycle, work_list.h, blocks checked as every read is; nothing is written), and
//! each job's kernel rate, in samples per second on one thread, is measured for that job's own
//! mode (its channel, platoon and horizon):
//!  - from its blocks already in the cache: their provenance records the wall time each took;
//!  - else by a short timed calibration: the job's first D0 simulated on this machine, up to one
//!    block of samples in one call (as a run computes it), at most about a second for the sweep;
//!  - else (past that budget) scaled from a calibrated job of the same kind by sample_cost.
//! The time is the single-thread seconds over the threads a run would use. Under a precision
//! target only the first round is known (one block per open point); the most it can take is
//! every point at max_samples.

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "sweep/plan/sweep_plan.h"

namespace platoon {

//! Where a job's rate came from.
enum class RateSource { cache, calibration, scaled, none };

//! One job with samples left.
struct JobWork {
  std::size_t job = 0;            //!< plan index
  std::int64_t samples_left = 0;  //!< in the first round
  double samples_per_s = 0;       //!< one thread, this job's mode
  RateSource source = RateSource::none;
};

struct WorkEstimate {
  std::size_t blocks_reused = 0, blocks_to_compute = 0, blocks_to_extend = 0;
  std::int64_t samples_cached = 0;  //!< merged from the cache
  std::int64_t samples_left = 0;    //!< to compute (the first round under a precision target)
  //! Under a precision target, the most that may be left: every point at max_samples (else
  //! samples_left).
  std::int64_t samples_at_most = 0;
  double seconds_left = 0, seconds_at_most = 0;  //!< at `threads`
  int threads = 1;
  bool precision_target = false;
  double calibration_s = 0;   //!< time spent timing the kernel
  //! Cross-entropy proposals the queued blocks need and the cache lacks: each is tuned by pilot
  //! rounds on the scalar reference before the blocks, which the time above leaves out.
  std::size_t proposals_to_tune = 0;
  std::int64_t pilot_platoons_at_most = 0;  //!< their pilot_samples x pilot_rounds, summed
  std::vector<JobWork> jobs;  //!< the jobs with samples left, in plan order
};

//! The work left of jobs `selected` (plan indices) of `plan` against the cache under
//! `results_dir` (`force`: nothing is reused, as --force computes everything again), at `threads`
//! (0: all cores). `cancel` stops a calibration (Cancelled).
WorkEstimate estimate_work(const SweepPlan& plan, const std::vector<std::size_t>& selected,
                           const std::filesystem::path& results_dir, bool force, int threads,
                           const std::atomic<bool>* cancel = nullptr);

//! The estimate in words, a few lines ending in '\n': the blocks and samples the cache holds and
//! what is left, then the time and where the rates came from.
std::string describe_work(const WorkEstimate& w);

}  // namespace platoon
