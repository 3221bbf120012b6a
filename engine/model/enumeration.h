#pragma once
//! Exact enumeration of the followers' decelerations (docs/MODEL.md, "Exact enumeration"): where
//! the D_l are a platoon's only random inputs, every one of the J^N combinations of the pmf's J
//! support values over N followers is simulated once and weighted by its probability, so P, N, S
//! and every link's P are exact (no sampling error).
//!
//! Sample i is the combination whose mixed-radix digits (base J, follower 1 the lowest) are the
//! support indices: follower l's index is (i / J^(l - 1)) mod J, i = 0 .. J^N - 1. A sample's
//! weight is p(combination) J^N = prod_l (p_(j_l) J), the likelihood ratio of the true pmf against
//! the uniform pmf over the combinations: the kernel's importance-sampling tally then gives
//! sum_i w_i x_i / J^N = sum over combinations of p x, the exact expectation.

#include <cstdint>
#include <string>
#include <vector>

#include "core/pmf.h"
#include "model/scenario.h"

namespace platoon {

//! The most combinations exact enumeration runs (sampling.method = exact refuses more).
inline constexpr std::int64_t kMaxEnumeratedPlatoons = 10000000;

//! J^N, saturated at kMaxEnumeratedPlatoons + 1 (so "more than the limit" stays representable).
std::int64_t enumeration_count(int support, int followers);

//! The mixed-radix map between sample indices and combinations of one pmf over N followers.
class Enumeration {
 public:
  Enumeration() = default;
  //! Throws std::invalid_argument when J^N exceeds kMaxEnumeratedPlatoons.
  Enumeration(const Pmf& pmf, int followers);
  //! J^N: the samples an enumeration runs.
  std::int64_t count() const { return count_; }
  //! Follower l's (1..N) support index in sample i (0 <= i < count()).
  int index(std::uint64_t sample, int l) const {
    return static_cast<int>((sample / place_[static_cast<std::size_t>(l - 1)]) % support_);
  }
  //! Follower l's factor of the sample weight for support index j: p_j J.
  double factor(int j) const { return factor_[static_cast<std::size_t>(j)]; }
  //! The probability of combination i: prod_l p(D_l), in follower order.
  double probability(std::uint64_t sample) const;

 private:
  std::uint64_t support_ = 1;
  std::int64_t count_ = 1;
  std::vector<std::uint64_t> place_;  //!< [l - 1] = J^(l - 1)
  std::vector<double> probability_, factor_;
};

//! Under sampling.method exact, sets n (e.samples) to the number of combinations, which is what
//! such an experiment runs whatever n was given (left as it is when beyond the limit: validation
//! then refuses the method with the count). Any other experiment is unchanged.
void resolve_enumeration(Experiment& e);

//! The sentence that refuses a sequential target (precision, threshold, search) under exact
//! enumeration: there is nothing to decide when to stop on.
inline constexpr const char* kExactTargetRefusal =
    "sampling.method exact computes P exactly from every combination (no sampling error), so "
    "there is no target to sample towards: drop the precision or threshold target, or sample "
    "(crude or importance)";

}  // namespace platoon
