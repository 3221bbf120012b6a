#pragma once
//! What a runner (local or MPI) reports while it works (the command draws a bar and logs jobs).

#include <cstddef>
#include <cstdint>

#include "sweep/plan/sweep_plan.h"

namespace platoon {

//! Every method may be left as is. The work list calls them one at a time (under its lock), from
//! whichever thread finished a block.
struct SweepProgress {
  virtual ~SweepProgress() = default;
  //! Once the cache has been looked up: the blocks and samples left to compute (reused excluded).
  virtual void begin(std::size_t /*blocks_to_compute*/, std::int64_t /*samples_to_compute*/) {}
  //! A later round of a precision target: that many more blocks and samples to compute.
  virtual void more(std::size_t /*blocks_to_compute*/, std::int64_t /*samples_to_compute*/) {}
  //! `samples` more computed (a block, or the end of one).
  virtual void samples_done(std::int64_t /*samples*/) {}
  //! Every block a job needs is in (after its last round, under a precision target): once per
  //! job, the k-th job so finished (from 0) of `jobs_to_compute`, the jobs with work to compute so
  //! far (k < jobs_to_compute always), `wall_s` from its first block handed out to its last stored.
  virtual void job_end(const SweepJob& /*job*/, std::size_t /*k*/, std::size_t /*jobs_to_compute*/,
                       double /*wall_s*/) {}
  virtual void end() {}
};

}  // namespace platoon
