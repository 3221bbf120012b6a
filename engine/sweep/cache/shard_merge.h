#pragma once
//! Gathering the blocks written by shards (`platoon sweep FILE --shard i/K`, one per job-array
//! task, each perhaps with its own --results folder) into one results folder's cache, so the job
//! life cycle (work_list.h) finds every block there and the aggregator writes the same table.csv
//! and summary.json as a single run. Block files are checked as the cache checks them
//! (block_store.h) and copied unchanged (never hard-linked: damage to one copy must not reach the
//! other), never rewritten.

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "sweep/cache/block_store.h"
#include "sweep/output/result_layout.h"
#include "sweep/plan/sweep_plan.h"
#include "sweep/run/work_list.h"

namespace platoon {

//! Blocks of one (job, D0) that no folder holds.
struct MissingBlocks {
  std::size_t job = 0;  //!< into SweepPlan::jobs
  double D0_mps2 = 0;
  std::int64_t blocks = 0;  //!< how many
};

struct ShardMergeResult {
  SweepRunSummary summary;             //!< every job of the plan (when nothing is missing)
  std::vector<MissingBlocks> missing;  //!< per (job, D0), in plan order
  std::size_t already_there = 0;       //!< blocks the target's cache held already
  std::size_t imported = 0;            //!< blocks copied from a shard folder
};

//! The block store in a shard folder: a results folder (dir/.cache/blocks), a cache folder
//! (dir/blocks) or a blocks folder itself (dir), whichever exists first.
BlockStore shard_block_store(const std::filesystem::path& dir);

//! Finds every block of the plan in `target`'s cache, else in the shard folders (in the order
//! given), and imports it. Two trustworthy copies of one block with the same samples but different
//! tallies are an error (std::runtime_error naming both files): they cannot both be right. Missing
//! blocks are listed, not an error: the caller decides. Costs O(block files), whatever n is; when
//! `cancel` is set it stops between blocks with Cancelled.
ShardMergeResult merge_shard_outputs(const SweepPlan& plan,
                                     const std::vector<std::filesystem::path>& dirs,
                                     const ResultLayout& target,
                                     const std::atomic<bool>* cancel = nullptr);

//! The layout whose sweep_dir() is `into` (e.g. "results/smoke" -> {"results", "smoke"}).
ResultLayout layout_for_sweep_dir(const std::filesystem::path& into);

}  // namespace platoon
