#pragma once
//! Gathering the job files of shards (`platoon sweep FILE --shard i/K`, one per job-array task,
//! possibly each with its own --results folder) into one sweep folder, so the aggregator writes
//! the same table.csv and summary.json as a single run. Job files are checked as the cache checks
//! them (read_job_file) and copied (hard link, else copy) unchanged, never rewritten.

#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

#include "sweep/job_store.h"
#include "sweep/sweep_plan.h"

namespace platoon {

struct ShardMergeResult {
  std::vector<JobRecord> records;  //!< every job of the plan, in plan order (when none is missing)
  std::vector<std::size_t> missing;  //!< indices of the jobs no folder holds a trustworthy file for
  std::size_t already_there = 0;     //!< jobs the target (or its cache) held already
  std::size_t copied = 0;            //!< jobs copied from a shard folder
};

//! The files that may hold job `id` of sweep `sweep` in a shard folder `dir`, which may be a
//! results folder (dir/<sweep>/jobs/), a sweep folder (dir/jobs/) or a jobs folder (dir/).
std::vector<std::filesystem::path> shard_job_candidates(const std::filesystem::path& dir,
                                                        const std::string& sweep,
                                                        const std::string& id);

//! Finds every job of the plan in `target` (its own folder and cache), else in the shard folders
//! (in the order given) and publishes it into `target`. Two trustworthy copies of one job with
//! different tallies are an error (std::runtime_error naming both files): they cannot both be
//! right. Missing jobs are listed, not an error: the caller decides.
ShardMergeResult merge_shard_outputs(const SweepPlan& plan,
                                     const std::vector<std::filesystem::path>& dirs,
                                     const ResultLayout& target);

//! The layout whose sweep_dir() is `into` (e.g. "results/smoke" -> {"results", "smoke"}).
ResultLayout layout_for_sweep_dir(const std::filesystem::path& into);

}  // namespace platoon
