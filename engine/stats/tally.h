#pragma once
//! Running sums of one grid point's per-sample outcomes: counts exact in integers, severities in
//! ExactSum, so tallies merged in any order (threads, batches, ranks, shards) give the same bits.

#include <cstdint>
#include <vector>

#include "core/exact_sum.h"

namespace platoon {

struct Tally {
  std::int64_t samples = 0;        //!< n
  std::int64_t collided = 0;       //!< samples with at least one collision (sum of C(j))
  std::int64_t collisions = 0;     //!< sum over samples of the number of collisions N(j)
  std::int64_t collisions_sq = 0;  //!< sum of N(j)^2
  ExactSum severity;               //!< sum of severity(j) = (sum of RV) / N(j), 0 without collision
  ExactSum severity_sq;            //!< sum of severity(j)^2
  std::vector<std::int64_t> link_collisions;  //!< [l - 1]: samples in which follower l hit l - 1

  explicit Tally(int followers = 0) : link_collisions(followers, 0) {}
  //! Adds one sample: its number of collisions and its mean relative velocity at impact.
  void add_sample(int sample_collisions, double sample_severity) {
    ++samples;
    if (sample_collisions > 0) ++collided;
    collisions += sample_collisions;
    collisions_sq += static_cast<std::int64_t>(sample_collisions) * sample_collisions;
    severity.add(sample_severity);
    severity_sq.add(sample_severity * sample_severity);
  }
  //! Adds another tally of the same grid point (the link vectors must have the same length).
  void merge(const Tally& o);
  bool operator==(const Tally& o) const = default;
};

}  // namespace platoon
