#include "sweep/run/threshold_target.h"

#include <algorithm>

#include "stats/confidence_sequence.h"
#include "sweep/cache/cache_layout.h"
#include "sweep/run/block_step.h"

namespace platoon {

bool ThresholdPoint::met(const ThresholdSpec& t) const {
  return verdict ==
         (t.side == ThresholdSide::at_most ? ThresholdVerdict::below : ThresholdVerdict::above);
}

bool ThresholdPoint::refuted(const ThresholdSpec& t) const {
  return verdict ==
         (t.side == ThresholdSide::at_most ? ThresholdVerdict::above : ThresholdVerdict::below);
}

std::string ThresholdPoint::stopped_by() const {
  if (verdict == ThresholdVerdict::within_zone) return "zone";
  if (verdict != ThresholdVerdict::undecided) return "decided";
  if (no_event) return "no event";
  if (capped) return "max_samples";
  return "";
}

namespace {

//! The verdict and the cap of a point whose samples, collided count and sequence are set.
ThresholdPoint decided(const ThresholdSpec& target, ThresholdPoint out) {
  out.verdict = out.samples > 0 ? threshold_verdict(out.cs, target.p0, target.zone)
                                : ThresholdVerdict::undecided;
  out.capped = out.samples >= target.max_samples;
  return out;
}

}  // namespace

ThresholdPoint threshold_point(const ThresholdSpec& target, std::int64_t successes,
                               std::int64_t n) {
  ThresholdPoint out;
  out.samples = n;
  out.collided = successes;
  out.estimate = n > 0 ? static_cast<double>(successes) / static_cast<double>(n) : 0.0;
  out.cs = bernoulli_cs(successes, n, target.confidence);
  return decided(target, out);
}

ThresholdPoint threshold_point(const ThresholdSpec& target, const std::vector<BlockSums>& blocks) {
  const BlockSums total = sum_blocks(blocks);
  const std::int64_t n = total.samples;
  const std::int64_t collided = total.p_successes();  // the event's (event.at_or_behind)
  if (p_sequence_of(blocks) == PSequence::beta_binomial)
    return threshold_point(target, collided, n);
  ThresholdPoint out;
  out.samples = n;
  out.collided = collided;
  out.sequence = PSequence::asymptotic_weighted;
  const WeightedSums sums = weighted_sums(blocks);
  out.estimate = n > 0 ? sums.event.value() / static_cast<double>(n) : 0.0;
  out.cs = weighted_p_cs(sums, target.confidence, target.max_samples);
  out = decided(target, out);
  // A probe whose proposal never reached the event says so, and the search samples it crude.
  out.no_event = target.crude_fallback && out.verdict == ThresholdVerdict::undecided &&
                 collided == 0 && n >= no_event_samples(target, kBlockSamples);
  return out;
}

ThresholdPoint threshold_stop(const ThresholdSpec& target, const std::vector<BlockSums>& blocks) {
  // Read through threshold_samples_wanted and threshold_point(target, blocks) only: what decides
  // a point of a threshold sweep decides a probe (a weighted estimate, say, once blocks carry one).
  std::int64_t n = 0;
  std::vector<BlockSums> prefix;
  for (const BlockSums& b : blocks) {
    if (threshold_samples_wanted(target, n, prefix) <= n) break;
    prefix.push_back(b);
    n += b.samples;
  }
  return threshold_point(target, prefix);
}

std::int64_t threshold_samples_wanted(const ThresholdSpec& target, std::int64_t done,
                                      const std::vector<BlockSums>& blocks) {
  return next_block_or_close(done, target.max_samples, [&] {
    const ThresholdPoint p = threshold_point(target, blocks);
    return p.verdict != ThresholdVerdict::undecided || p.no_event;
  });
}

std::int64_t ThresholdTarget::samples_wanted(const SweepJob& /*job*/, std::size_t /*point*/,
                                             const PointAssembly& so_far) const {
  return threshold_samples_wanted(target_, so_far.done(), so_far.blocks());
}

}  // namespace platoon
