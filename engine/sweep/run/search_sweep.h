#pragma once
//! A sweep's design searches run (search_spec.h): for every search, every job of the plan (a
//! combination of the sweep's axes) and every D0, one bisection (grid_search.h: GridBisection).
//!
//! A probe is a threshold test of an experiment: the combination's experiment, whatever fields it
//! carries, with the searched field set to the grid value, at one D0, sampled block by block by
//! the threshold target (threshold_target.h) until decided or capped. A probe is thus an
//! ordinary job of the block cache (its id is unit_id of that experiment, the id a sweep with the
//! field as an axis would give it), so a rerun finds every block and computes nothing, and an
//! interrupted search resumes where it stopped. Probes at the same grid value share samples (the
//! same seed: common random numbers).
//!
//! The searches advance in rounds: each round runs the next probe of every unfinished bisection
//! as one run of the local runner (sweep_runner.h), with the probes of one experiment gathered
//! into one job over their D0 values. Two targets on one (experiment, D0) (two thresholds of one
//! field, say) share its blocks: the point runs until both are closed and each is read where it
//! alone would have stopped (threshold_stop). The probes of a round, and so the answers, depend
//! only on the verdicts before it: the same for any number of threads.

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "sweep/output/grid_search.h"
#include "sweep/cache/job_assembly.h"
#include "sweep/spec/search_spec.h"
#include "sweep/plan/sweep_plan.h"
#include "sweep/run/sweep_runner.h"

namespace platoon {

//! One bisection of a search sweep: search `search`, combination `job` (a plan index), D0 index.
struct SearchCase {
  std::size_t search = 0, job = 0, D0_index = 0;
  double D0 = 0;
  SearchResult result;                 //!< once the search has run
  std::vector<std::string> probe_ids;  //!< the job id of each probe, as result.probes
};

//! The probe of `value` of `search`'s field in combination `combo` over the D0 list `D0`, with
//! n capped by `samples`: a job of its own (index 0; id, canonical and unit as plan_sweep makes
//! them; varying: the combination's and the field). Throws FieldError naming the search, the
//! value and the combination when the experiment is not valid. `crude`: sampled by crude Monte
//! Carlo whatever the combination's sampling (the fall-back of an importance probe that saw no
//! event, grid_search.h).
SweepJob search_probe_job(const SweepSpec& spec, const SearchSpec& search, const SweepJob& combo,
                          double value, const std::vector<double>& D0, std::int64_t samples,
                          bool crude = false);

//! Every case of the plan's searches (search-major, then combination, then D0), each probe
//! experiment checked: every grid value is valid in every combination, before any work.
std::vector<SearchCase> plan_search_cases(const SweepPlan& plan);

//! What a search sweep did.
struct SearchSweepRun {
  std::vector<SearchCase> cases;
  int rounds = 0;                 //!< runner calls
  std::size_t probe_jobs = 0;     //!< jobs over all rounds
  std::int64_t samples_used = 0;  //!< the n of every probe, summed (blocks.samples_computed: new)
  //! The cross-entropy pilot platoons of the probes' proposals (one pilot per probe experiment
  //! and D0, counted once), beside samples_used in every cost line.
  std::int64_t pilot_platoons = 0;
  BlockCounts blocks;             //!< over all rounds
  double wall_s = 0;
};

//! Runs every case of `cases` (plan_search_cases) to its answer with `options` (its policy and
//! `only` are replaced; results_dir, threads, force, cancel, progress kept). Throws Cancelled
//! when interrupted (the blocks done are on disk) and std::runtime_error naming the probe when a
//! probe job fails.
SearchSweepRun run_search_sweep(const SweepPlan& plan, std::vector<SearchCase> cases,
                                const SweepRunOptions& options);

}  // namespace platoon
