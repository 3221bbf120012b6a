#pragma once
//! The importance-sampling proposal of every follower's D_l (docs/MODEL.md, "Rare events"): a
//! defensive mixture q_l = alpha p + (1 - alpha) g_l of the true pmf p and a pmf g_l over the same
//! support, sampled by inverse CDF from the same uniform as the crude draw. The likelihood ratio
//! p_j / q_lj of each point is kept, so a sample's weight is a product of table look-ups.

#include <vector>

#include "core/pmf.h"
#include "model/sampling.h"

namespace platoon {

class Proposal {
 public:
  Proposal() = default;
  //! q_l = alpha p + (1 - alpha) g_l with g_l the rows of `g` (g.size() == followers, each row
  //! normalised here; one row is used for every follower). Throws std::invalid_argument on a
  //! row of the wrong length, a negative or non-finite weight, a zero row or alpha outside (0, 1].
  Proposal(const Pmf& p, const std::vector<std::vector<double>>& g, double alpha, int followers);
  //! The proposal a spec gives by hand (tilt or table); cross_entropy is tuned elsewhere
  //! (kernel/cross_entropy.h) and throws std::logic_error here.
  static Proposal from_spec(const Pmf& p, const SamplingSpec& spec, int followers);
  //! g's rows of a table spec: one row repeated for every follower, or the N rows.
  static std::vector<std::vector<double>> table_rows(const std::vector<double>& table, int count,
                                                     int followers);

  //! The support index follower l (1..N) draws for a uniform u in [0, 1).
  int index(int l, double u) const {
    const double* c = cdf_.data() + static_cast<std::size_t>(l - 1) * count_;
    int j = 0;
    while (j < count_ - 1 && !(u < c[j])) ++j;
    return j;
  }
  //! p_j / q_lj.
  double ratio(int l, int j) const { return ratio_[static_cast<std::size_t>(l - 1) * count_ + j]; }
  //! q_lj.
  double probability(int l, int j) const {
    return q_[static_cast<std::size_t>(l - 1) * count_ + j];
  }
  int count() const { return count_; }
  int followers() const { return followers_; }
  //! q as rows (follower l at [l - 1]): what the results report as the proposal.
  std::vector<std::vector<double>> rows() const;

 private:
  int count_ = 0, followers_ = 0;
  std::vector<double> q_, cdf_, ratio_;  //!< follower-major, count_ per follower
};

}  // namespace platoon
