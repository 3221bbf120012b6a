#pragma once
//! A job put back together from its blocks: per D0, the tallies of consecutive sample ranges
//! (reused blocks, computed blocks, ends of blocks) merged in sample order into the tally of
//! samples [0, n); and, for paired contrasts, the per-sample records of a D0 read back from the
//! cache. Tallies are exact (stats/tally.h), so the order does not change a bit; merging in sample
//! order keeps even that out of the argument.

#include <cstddef>
#include <cstdint>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "stats/sample_record.h"
#include "stats/tally.h"
#include "sweep/cache/block_store.h"
#include "sweep/plan/job_stability.h"
#include "sweep/plan/sweep_plan.h"

namespace platoon {

//! The sums of one block of samples that a precision or threshold target (precision_target.h,
//! threshold_target.h) needs, exact as the tally's: the confidence sequences of N and S are fed
//! block by block, in sample order. Under importance sampling also the weighted sums (as
//! WeightedTally's), so that a weighted point's n depends only on (seed, experiment, target).
struct BlockSums {
  std::int64_t samples = 0, collided = 0, collisions = 0, collisions_sq = 0;
  ExactSum severity, severity_sq;  //!< m/s and (m/s)^2, as in Tally
  bool weighted = false;           //!< the samples came from an importance-sampling proposal
  //! Crude sampling of an event other than any collision (event.at_or_behind > 1): P is the
  //! event's, so its sequence counts event_samples, not collided.
  bool narrow_event = false;
  std::int64_t event_samples = 0;  //!< samples in the event, unweighted (weighted or narrow_event)
  WideSum event, event_sq;         //!< sum of w I and (w I)^2 (weighted only)
  WideSum weighted_collisions, weighted_collisions_sq;  //!< sum of w N(j) and its square
  WideSum weighted_severity, weighted_severity_sq;      //!< sum of w severity(j) and its square
  //! Adds a tally of samples inside this block.
  void add(const Tally& t);
  //! Adds the sums of another block of the same grid point (the same event and sampling method),
  //! so that p_successes() of the sum is the blocks' summed.
  void add(const BlockSums& o);
  //! Calls f(member, of) for each of the six weighted sums above: `member` points to it in a
  //! BlockSums, `of(w)` points to the same sum of a WeightedTally or a WeightedSums (p_sequence.h),
  //! which name them alike. The one list of them, for add and weighted_sums.
  template <class F>
  static void each_weighted_sum(F&& f) {
    f(&BlockSums::event, [](auto& w) { return &w.event; });
    f(&BlockSums::event_sq, [](auto& w) { return &w.event_sq; });
    f(&BlockSums::weighted_collisions, [](auto& w) { return &w.collisions; });
    f(&BlockSums::weighted_collisions_sq, [](auto& w) { return &w.collisions_sq; });
    f(&BlockSums::weighted_severity, [](auto& w) { return &w.severity; });
    f(&BlockSums::weighted_severity_sq, [](auto& w) { return &w.severity_sq; });
  }
  //! The samples in P's event: event_samples wherever it is counted (importance sampling, or a
  //! narrower event), else collided (crude sampling of any collision). A Bernoulli sequence's
  //! successes, and the `collided` a threshold point reports.
  std::int64_t p_successes() const { return narrow_event || weighted ? event_samples : collided; }
  bool operator==(const BlockSums& o) const = default;
};

//! The sums of one grid point's `blocks`, merged exactly in sample order: what its P, N and S and
//! their sequences' sample counts are read from.
BlockSums sum_blocks(const std::vector<BlockSums>& blocks);

//! One (job, D0)'s tally, from ranges arriving in any order: each merged once the ranges before it
//! are in (early ones wait), so memory holds only what is out of order. It also keeps the sums of
//! each block (ranges never cross a block boundary), for sample policies that decide on them.
class PointAssembly {
 public:
  explicit PointAssembly(int followers = 0) : merged_(followers) {}
  //! Adds the tally of samples [begin, end); throws std::logic_error if it overlaps what is in.
  void add(std::int64_t begin, std::int64_t end, Tally tally);
  //! Samples [0, done()) are merged.
  std::int64_t done() const { return done_; }
  //! Ranges waiting for an earlier one.
  std::size_t waiting() const { return early_.size(); }
  //! The tally of samples [0, done()).
  const Tally& tally() const { return merged_; }
  //! The sums of blocks 0 .. blocks_for(done()) - 1, each over every range of it that arrived
  //! (exactly samples [0, done()) when waiting() is 0).
  std::vector<BlockSums> blocks() const;

 private:
  Tally merged_;
  std::vector<BlockSums> block_sums_;  //!< [b]: every range of block b that arrived
  std::int64_t done_ = 0;
  std::map<std::int64_t, std::pair<std::int64_t, Tally>> early_;  //!< begin -> (end, tally)
};

//! Blocks reused from the cache and computed in one run.
struct BlockCounts {
  std::int64_t reused = 0;    //!< found whole in the cache
  std::int64_t computed = 0;  //!< computed whole
  std::int64_t extended = 0;  //!< found with fewer samples than needed, completed and rewritten
  std::int64_t samples_computed = 0;
  BlockCounts& operator+=(const BlockCounts& o);
};

//! One job's outcome in a run: computed now or assembled from the cache.
struct JobRecord {
  std::size_t index = 0;       //!< into SweepPlan::jobs
  std::vector<Tally> tallies;  //!< one per D0, in the experiment's order
  //! Per D0, the sums of its blocks in sample order (PointAssembly::blocks()): what a precision
  //! target's confidence sequences are computed from.
  std::vector<std::vector<BlockSums>> block_sums;
  JobStability stability;
  bool reused = false;  //!< nothing of it was computed in this run
  BlockCounts blocks;
  nlohmann::json provenance = nlohmann::json::object();  //!< the run that assembled it
};

//! A job that could not be computed: the sweep finishes the others and says so at the end.
struct JobFailure {
  std::size_t index = 0;  //!< into SweepPlan::jobs
  std::string message;    //!< what went wrong, with the D0 and samples it happened at
};

//! The records of samples [0, samples) of one D0 of a job, in sample order, from its blocks in
//! the store (checked as every read is): what paired contrasts compare sample by sample. Throws
//! std::runtime_error naming the block when one is missing or cannot be trusted.
std::vector<SampleRecord> load_sample_records(const BlockStore& store, const SweepJob& job,
                                              std::size_t point, std::int64_t samples);

}  // namespace platoon
