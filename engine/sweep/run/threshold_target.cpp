#include "sweep/run/threshold_target.h"

#include <algorithm>

#include "stats/confidence_sequence.h"
#include "sweep/cache/cache_layout.h"

namespace platoon {

bool ThresholdPoint::met(const ThresholdSpec& t) const {
  return verdict ==
         (t.side == ThresholdSide::at_most ? ThresholdVerdict::below : ThresholdVerdict::above);
}

std::string ThresholdPoint::stopped_by() const {
  if (verdict != ThresholdVerdict::undecided) return "decided";
  if (capped) return "max_samples";
  return "";
}

ThresholdPoint threshold_point(const ThresholdSpec& target, std::int64_t successes,
                               std::int64_t n) {
  ThresholdPoint out;
  out.samples = n;
  out.collided = successes;
  out.cs = bernoulli_cs(successes, n, target.confidence);
  out.verdict = n > 0 ? threshold_verdict(out.cs, target.p0) : ThresholdVerdict::undecided;
  out.capped = n >= target.max_samples;
  return out;
}

ThresholdPoint threshold_point(const ThresholdSpec& target, const std::vector<BlockSums>& blocks) {
  std::int64_t n = 0, collided = 0;
  for (const BlockSums& b : blocks) {
    n += b.samples;
    collided += b.collided;
  }
  return threshold_point(target, collided, n);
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
  if (done >= target.max_samples) return done;
  if (done > 0 && threshold_point(target, blocks).verdict != ThresholdVerdict::undecided)
    return done;
  // The end of the block `done` lies in: blocks come whole and in index order.
  return std::min(target.max_samples, block_first(done / kBlockSamples + 1));
}

std::int64_t ThresholdTarget::samples_wanted(const SweepJob& /*job*/, std::size_t /*point*/,
                                             const PointAssembly& so_far) const {
  return threshold_samples_wanted(target_, so_far.done(), so_far.blocks());
}

}  // namespace platoon
