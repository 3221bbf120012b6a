#pragma once
//! Threshold targets (issue 20): each (job, D0) takes blocks of samples, in index order, until
//! the anytime-valid confidence sequence of P excludes the threshold p0, or max_samples are in;
//! the verdict is below, above or undecided (stats/threshold_verdict.h). Stopping on half-width
//! is the wrong rule for such a question: at 0 collisions in 1000 samples P <= 0.01 is already
//! decided, long before the interval is 0.01 wide.
//!
//! Under crude sampling the sequence is bernoulli_cs with the Jeffreys prior (tuned_n = 0): no
//! tuning to fix in advance, and tight near P = 0 where thresholds on collision probabilities
//! live. Being valid at every n at once, it makes the rate of wrong verdicts at most
//! 1 - confidence whatever the true P, the stopping rule included. Under importance sampling it
//! is the asymptotic-weighted sequence (p_sequence.h): the same bound holds only asymptotically,
//! and no verdict is given before the event's effective sample size reaches 30. Decisions are
//! made only at block boundaries on the blocks' exact sums, so the n a point stops at depends
//! only on (seed, experiment, target).

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "model/scenario.h"
#include "stats/interval.h"
#include "stats/threshold_verdict.h"
#include "sweep/cache/job_assembly.h"
#include "sweep/run/p_sequence.h"
#include "sweep/run/sample_policy.h"
#include "sweep/spec/threshold_spec.h"

namespace platoon {

//! Where a point's threshold test stands after some blocks.
struct ThresholdPoint {
  std::int64_t samples = 0;   //!< n the sequence has seen
  std::int64_t collided = 0;  //!< samples in the event among them (any collision by default)
  double estimate = 0;        //!< P's estimate at n (the weighted mean under importance sampling)
  Interval cs{0, 1};          //!< the confidence sequence of P at n
  PSequence sequence = PSequence::beta_binomial;  //!< which sequence cs is (p_sequence.h)
  ThresholdVerdict verdict = ThresholdVerdict::undecided;
  bool capped = false;  //!< n >= max_samples
  //! A search probe under importance sampling that saw no event by no_event_samples
  //! (ThresholdSpec::crude_fallback): it claims nothing, and the search samples the value crude.
  bool no_event = false;
  //! Whether the claim of the target holds: below for at_most, above for at_least.
  bool met(const ThresholdSpec& t) const;
  //! Whether the sequence showed the claim false: above for at_most, below for at_least.
  bool refuted(const ThresholdSpec& t) const;
  //! "decided" once the verdict is below or above, "zone" within the zone, "no event" (no_event),
  //! "max_samples" when capped first, "" before.
  std::string stopped_by() const;
};

//! The test of `target` after `blocks` (in sample order) of one point: on the weighted sums when
//! the blocks are importance-weighted (collided stays the unweighted count of colliding samples).
ThresholdPoint threshold_point(const ThresholdSpec& target, const std::vector<BlockSums>& blocks);

//! The test after `successes` in `n` samples (the same sequence, for callers without blocks).
ThresholdPoint threshold_point(const ThresholdSpec& target, std::int64_t successes, std::int64_t n);

//! The test of `target` where it stops on `blocks` (in sample order): at the first block boundary
//! at which threshold_samples_wanted closes the point, or after every block when none does. Blocks
//! beyond that point (taken for another target on the same samples, say) do not change it, so a
//! point tested for two targets at once gives each the verdict it would get alone.
ThresholdPoint threshold_stop(const ThresholdSpec& target, const std::vector<BlockSums>& blocks);

//! The next n a target asks for after `done` samples of a point: `done` (close) once decided or
//! capped, else the end of the next block, capped.
std::int64_t threshold_samples_wanted(const ThresholdSpec& target, std::int64_t done,
                                      const std::vector<BlockSums>& blocks);

//! The sample policy of a threshold target: one more block until decided or capped.
class ThresholdTarget final : public SamplePolicy {
 public:
  explicit ThresholdTarget(ThresholdSpec target) : target_(target) {}
  std::int64_t samples_wanted(const SweepJob& job, std::size_t point,
                              const PointAssembly& so_far) const override;
  const ThresholdSpec& target() const { return target_; }

 private:
  ThresholdSpec target_;
};

}  // namespace platoon
