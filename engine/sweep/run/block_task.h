#pragma once
//! One unit of work of a sweep: one block of one (job, D0), or the end of one, computed on one
//! thread. The work list (work_list.h) makes the tasks and stores what they compute; a local
//! thread, rank 0's task pool or a worker rank computes them with compute_block_task.

#include <cstddef>
#include <cstdint>
#include <exception>
#include <filesystem>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "kernel/simulate.h"
#include "sweep/cache/cache_layout.h"
#include "sweep/plan/sweep_plan.h"

namespace platoon {

//! Samples [block_first(block) + have, block_first(block) + count) of job `job` at its D0 `point`.
struct BlockTask {
  std::size_t id = 0;      //!< unique within its work list
  std::size_t job = 0;     //!< index into SweepPlan::jobs
  std::size_t point = 0;   //!< index into the job's D0 list
  std::int64_t block = 0;  //!< b
  std::int64_t have = 0;   //!< samples of the block that are not computed (already stored)
  std::int64_t count = 0;  //!< samples the block holds when done (1..kBlockSamples)
  bool store = true;       //!< false: the cache holds a longer block; this one is not written

  std::int64_t begin() const { return block_first(block) + have; }  //!< first sample to compute
  std::int64_t samples() const { return count - have; }             //!< samples to compute
};

//! A computed task: the outcome of its samples (records kept) and who computed it.
struct ComputedBlock {
  BlockOutcome outcome;
  nlohmann::json provenance = nlohmann::json::object();
  //! The tuned proposal its samples were drawn from (proposal_fingerprint); empty where the job
  //! tunes none. Recorded in the block (block_file.h).
  std::string proposal;
};

//! Relative cost of one sample of a job at one D0: followers x steps x (terms per follower + 1).
double sample_cost(const Experiment& e);

//! What a task's exception says in its job's failure: e.what(), except that std::bad_alloc (whose
//! what() is a bare "std::bad_alloc") says that memory ran out while computing the block.
std::string task_failure_text(const std::exception& e);

class ProposalStore;

//! Computes a task's samples on the calling thread (simulate_block with records), timing it for
//! the block's provenance; control.cancel is watched inside the step loop. A cross_entropy
//! proposal comes from `proposals` (read from the cache, or tuned once and stored there:
//! sweep/cache/proposal_store.h); without a store it is tuned once per (job, D0) in this process.
ComputedBlock compute_block_task(const SweepPlan& plan, const BlockTask& task,
                                 const RunControl& control, ProposalStore* proposals = nullptr);

//! What a runner, rank 0 or a worker rank computes its tasks with unless a test injects another:
//! compute_block_task with the proposals of `results_dir`'s cache (one store shared by every copy
//! of the function).
std::function<ComputedBlock(const SweepPlan&, const BlockTask&, const RunControl&)>
cached_block_compute(const std::filesystem::path& results_dir);
//! The same with a given store (shared with whoever tuned proposals into it beforehand).
std::function<ComputedBlock(const SweepPlan&, const BlockTask&, const RunControl&)>
cached_block_compute(std::shared_ptr<ProposalStore> store);

}  // namespace platoon
