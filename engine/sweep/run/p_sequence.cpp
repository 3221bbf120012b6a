#include "sweep/run/p_sequence.h"

#include <algorithm>
#include <cmath>

#include "stats/asymptotic_cs.h"
#include "stats/metrics.h"
#include "sweep/cache/cache_layout.h"

namespace platoon {

const char* p_sequence_name(PSequence s) {
  return s == PSequence::asymptotic_weighted ? "asymptotic-weighted" : "beta-binomial";
}

PSequence p_sequence_of(const std::vector<BlockSums>& blocks) {
  for (const BlockSums& b : blocks)
    if (b.weighted) return PSequence::asymptotic_weighted;
  return PSequence::beta_binomial;
}

double weighted_tuned_n(std::int64_t max_samples) {
  const double block = static_cast<double>(kBlockSamples);
  const double cap = std::max(block, static_cast<double>(max_samples));
  return block * std::pow(cap / block, 0.25);
}

WeightedSums weighted_sums(const std::vector<BlockSums>& blocks) {
  const BlockSums total = sum_blocks(blocks);
  WeightedSums s;
  s.samples = total.samples;
  s.event_samples = total.event_samples;
  BlockSums::each_weighted_sum([&](auto member, auto of) { *of(s) = total.*member; });
  return s;
}

Interval weighted_p_cs(const WeightedSums& s, double confidence, std::int64_t max_samples) {
  return weighted_probability_cs(s.samples, s.event.value(), s.event_sq.value(), confidence,
                                 weighted_tuned_n(max_samples), kMinEffectiveSamples);
}

}  // namespace platoon
