#pragma once
//! The unit of distributed work: a fixed-size range of one job's samples (all its D0 values), and
//! the bookkeeping that turns chunks finished in any order back into the job's tallies.
//!
//! Chunks are cut at fixed multiples of chunk_samples, whatever the number of ranks, and handed
//! out costliest job first (longest-processing-time order), so the tail of a sweep is made of
//! small pieces and no rank waits long for the last one. Because tallies are exact (stats/tally.h)
//! any split gives the same bits; ChunkAssembler still merges in sample order, so the result does
//! not even rely on that.

#include <cstddef>
#include <cstdint>
#include <map>
#include <optional>
#include <vector>

#include "stats/tally.h"
#include "sweep/sweep_plan.h"

namespace platoon {

//! Samples per chunk when nobody asks otherwise: about 0.3 s of one core for the paper's
//! 10-vehicle, 50 s jobs over 11 D0 values (4 chunks per job of n = 2000), so a paper sweep has
//! tens of chunks and the messages cost nothing against the computing.
inline constexpr std::int64_t kDefaultChunkSamples = 500;

//! The chunk size to use: `requested` when >= 1, else $PLATOON_CHUNK_SAMPLES when set, else
//! kDefaultChunkSamples. Throws std::invalid_argument on a variable that is not a whole number
//! >= 1.
std::int64_t resolve_chunk_samples(std::int64_t requested);

struct WorkChunk {
  std::size_t job = 0;     //!< index into SweepPlan::jobs
  std::size_t part = 0;    //!< position of the chunk within its job (0, 1, ...)
  std::int64_t first = 0;  //!< first sample
  std::int64_t count = 0;  //!< samples (of every D0 value)
};

//! Relative cost of a job: samples x D0 values x followers x steps x (terms per follower + 1).
double job_cost(const Experiment& e);

//! The chunks of the given jobs: each job cut into ceil(n / chunk_samples) pieces in sample order;
//! jobs ordered by job_cost, costliest first (ties in plan order). chunk_samples must be >= 1.
std::vector<WorkChunk> plan_chunks(const SweepPlan& plan, const std::vector<std::size_t>& jobs,
                                   std::int64_t chunk_samples);

//! Number of chunks job `job` has in plan_chunks (ceil(samples / chunk_samples)).
std::size_t chunk_count(const Experiment& e, std::int64_t chunk_samples);

//! Collects one job's chunk tallies, arriving in any order, and merges them in part order
//! (buffering early arrivals), so memory stays bounded and the merge order is fixed.
class ChunkAssembler {
 public:
  ChunkAssembler(std::size_t parts, std::size_t D0_count, int followers);
  //! Adds part `part`; throws std::logic_error if it came before or has the wrong shape.
  void add(std::size_t part, std::vector<Tally> tallies);
  bool complete() const { return next_ == parts_; }
  //! The merged tallies, one per D0 (only when complete()).
  const std::vector<Tally>& tallies() const;

 private:
  std::size_t parts_, next_ = 0;
  std::vector<Tally> merged_;
  std::map<std::size_t, std::vector<Tally>> early_;
};

}  // namespace platoon
