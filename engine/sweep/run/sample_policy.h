#pragma once
//! How many samples each (job, D0) takes: the hook where precision targets (precision_target.h)
//! plug into the job life cycle (work_list.h). The work list asks the policy at block boundaries:
//! first with nothing done, then each time the blocks it asked for are all in (nothing waits),
//! with the assembly of every sample so far (its tally and its per-block sums); it computes (or
//! finds in the cache) the blocks up to the answer, and stops when the answer is no more than what
//! is done. A precision target answers "one block more" until the interval of its metric is
//! narrow enough; FixedSamples answers the experiment's n at once.

#include <cstddef>
#include <cstdint>

#include "sweep/cache/job_assembly.h"
#include "sweep/plan/sweep_plan.h"

namespace platoon {

class SamplePolicy {
 public:
  virtual ~SamplePolicy() = default;
  //! Samples [0, answer) the point `point` (index into job.experiment.D0_mps2) should have, given
  //! that samples [0, so_far.done()) are in. An answer <= so_far.done() closes the point.
  //! Called from one thread at a time, between blocks; it must not depend on timing or on which
  //! blocks came from the cache, so that results stay the same however the work is spread.
  virtual std::int64_t samples_wanted(const SweepJob& job, std::size_t point,
                                      const PointAssembly& so_far) const = 0;
};

//! The experiment's own n for every D0: one round, the same samples as `platoon run`.
class FixedSamples final : public SamplePolicy {
 public:
  std::int64_t samples_wanted(const SweepJob& job, std::size_t /*point*/,
                              const PointAssembly& /*so_far*/) const override {
    return job.experiment.samples;
  }
};

}  // namespace platoon
