#pragma once
//! The importance-sampling proposal of every follower's D_l (docs/MODEL.md, "Rare events"): a
//! defensive mixture q_l = alpha p + (1 - alpha) g_l of the true pmf p and a pmf g_l over the same
//! support, sampled by inverse CDF from the same uniform as the crude draw. The likelihood ratio
//! p_j / q_lj of each point is kept, so a sample's weight is a product of table look-ups.
//!
//! A mixture (sampling.modes = links, kernel/cross_entropy.h) is K such product proposals q_k
//! with shares pi_k: a sample draws its component k from the uniform of (sample, vehicle 0,
//! Stream::component), then each D_l from q_k as above, and carries the weight of the mixture,
//! w = p(x) / sum_k pi_k q_k(x) (not a product over followers: draw() gives it whole to follower
//! 1 and 1 to the others, so the kernel's product of per-follower weights is w).
//!
//! The numerically valid domain (issue 36): a row of g is normalised by scaling it first by the
//! power of two of its largest entry, so rows whose sum would overflow (1e308 x 11) or whose
//! entries are subnormal give the pmf they describe; a tilt is computed relative to the value it
//! favours most, so no exp overflows. The largest weight a proposal can give, prod_l max_j
//! p_j / q_lj, is kept (max_log2_weight): validation refuses proposals beyond kMaxLog2Weight,
//! where the squares of the weights would leave the weighted sums' range (core/wide_sum.h).

#include <cstdint>
#include <vector>

#include "core/pmf.h"
#include "model/sampling.h"

namespace platoon {

//! The largest weight (as log2) a proposal may give: the squares of the weights must stay below
//! WideSum's 2^202, with room to spare.
inline constexpr double kMaxLog2Weight = 100;
//! The uniform share every tuned (cross-entropy) row of g keeps (kernel/cross_entropy.h), so the
//! tuned proposal's weights are bounded before the tuning runs (tuned_max_log2_weight).
inline constexpr double kTunedUniformShare = 0.05;

//! One follower's draw from a proposal: the support index and the follower's factor of the
//! sample's weight.
struct ProposalDraw {
  int index = 0;
  double weight = 1;
};

class Proposal {
 public:
  Proposal() = default;
  //! q_l = alpha p + (1 - alpha) g_l with g_l the rows of `g` (g.size() == followers, each row
  //! normalised here; one row is used for every follower). Throws std::invalid_argument on a
  //! row of the wrong length, a negative or non-finite weight, a zero row or alpha outside (0, 1].
  Proposal(const Pmf& p, const std::vector<std::vector<double>>& g, double alpha, int followers);
  //! The proposal a spec gives by hand (tilt or table), or exact enumeration's (uniform);
  //! cross_entropy is tuned elsewhere (kernel/cross_entropy.h) and throws std::logic_error here.
  static Proposal from_spec(const Pmf& p, const SamplingSpec& spec, int followers);
  //! The uniform pmf over the support for every follower: exact enumeration's proposal
  //! (model/enumeration.h), ratio p_j J.
  static Proposal uniform(const Pmf& p, int followers);
  //! g's row of a tilt: p_j exp(-tilt (D_j - mean of p)), scaled so that its largest entry is
  //! finite and positive whatever the tilt (the same row, up to a factor, for any tilt where the
  //! plain formula overflows nothing).
  static std::vector<double> tilt_row(const Pmf& p, double tilt_per_mps2);
  //! An upper bound (log2) on the weights of the cross-entropy proposal a spec will be tuned to:
  //! every tuned g_lj >= kTunedUniformShare / J.
  static double tuned_max_log2_weight(const Pmf& p, double alpha, int followers);
  //! g's rows of a table spec: one row repeated for every follower, or the N rows.
  static std::vector<std::vector<double>> table_rows(const std::vector<double>& table, int count,
                                                     int followers);
  //! The mixture sum_k shares[k] parts[k] (shares normalised here; every part one component of
  //! the same pmf and followers). One part is that part. Throws std::invalid_argument on
  //! mismatched parts or shares that are not positive and finite.
  static Proposal mixture(const std::vector<Proposal>& parts, const std::vector<double>& shares);

  //! Follower l's (1..N) draw in sample `sample` of seed `seed`: a pure function of them. One
  //! component: index(l, u) with u = uniform01(seed, sample, l, Stream::max_decel), weight
  //! ratio(l, j) (the draw as it always was). A mixture: the component from Stream::component,
  //! and follower 1 carries the mixture's weight of the whole platoon (the others 1).
  ProposalDraw draw(std::uint64_t seed, std::uint64_t sample, int l) const;
  //! The weight p(x) / q(x) of a platoon whose followers drew support indices j[0..N-1]
  //! (component-free: the mixture's density when there are several components).
  double platoon_weight(const int* j) const;
  //! Components: 1 for a product proposal.
  int components() const { return components_; }
  //! The component a uniform u in [0, 1) picks.
  int component(double u) const {
    int k = 0;
    while (k < components_ - 1 && !(u < share_cdf_[static_cast<std::size_t>(k)])) ++k;
    return k;
  }
  //! The support index follower l draws from component k for a uniform u.
  int index(int k, int l, double u) const {
    const double* c = cdf_.data() + (static_cast<std::size_t>(k) * followers_ + (l - 1)) * count_;
    int j = 0;
    while (j < count_ - 1 && !(u < c[j])) ++j;
    return j;
  }
  //! p_j / q_klj of component k.
  double ratio(int k, int l, int j) const {
    return ratio_[(static_cast<std::size_t>(k) * followers_ + (l - 1)) * count_ + j];
  }
  //! The shares pi_k (normalised).
  const std::vector<double>& shares() const { return shares_; }
  //! Component k's q as rows.
  std::vector<std::vector<double>> component_rows(int k) const;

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
  //! q as rows (follower l at [l - 1]): what the results report as the proposal (a mixture's
  //! marginal per follower, sum_k pi_k q_kl).
  std::vector<std::vector<double>> rows() const;
  //! log2 of the largest weight a sample can carry: sum over l of log2 max_j p_j / q_lj.
  double max_log2_weight() const { return max_log2_weight_; }

 private:
  Proposal(int count, int followers) : count_(count), followers_(followers) {}
  //! Appends follower rows' q, cdf and ratio from q_j (summing to 1 up to rounding).
  void add_row(const std::vector<double>& probs, const std::vector<double>& q);
  int count_ = 0, followers_ = 0, components_ = 1;
  double max_log2_weight_ = 0;
  //! Component-major, then follower-major, count_ per follower.
  std::vector<double> q_, cdf_, ratio_;
  std::vector<double> shares_{1.0}, share_cdf_{1.0};
};

}  // namespace platoon
