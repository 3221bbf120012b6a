#pragma once
//! How the samples of an experiment are drawn (docs/MODEL.md, "Rare events"): plain Monte Carlo
//! from the true pmf (crude, the default and the paper's); importance sampling, where follower
//! l's D_l comes from a proposal q_l = alpha p + (1 - alpha) g_l and every sample carries its
//! likelihood ratio w = prod_l p(D_l) / q_l(D_l) (model/proposal.h); or exact enumeration, where
//! sample i is the i-th combination of the followers' support values (model/enumeration.h) and
//! carries w = p(combination) x the number of combinations: importance sampling from the uniform
//! pmf over the combinations, each drawn exactly once, so the weighted means are exact.

#include <cstdint>
#include <vector>

namespace platoon {

//! crude: D_l ~ p; importance: D_l ~ q_l, every sample weighted by its likelihood ratio; exact:
//! every combination of the D_l once, weighted by its probability times their count.
enum class SamplingMethod { crude, importance, exact };
//! Where the importance proposal's g_l comes from.
enum class ProposalKind {
  cross_entropy,  //!< tuned per (job, D0) by cross-entropy pilot rounds (kernel/cross_entropy.h)
  tilt,           //!< g(D_j) proportional to p_j exp(-tilt (D_j - mean of p)), every follower
  table           //!< given by hand: one pmf over the support (every follower) or one per follower
};

//! cross_entropy: one product-form proposal for the whole event (single), or a mixture of one
//! per way the event happens, each link of the event that collides in the pilot (links).
enum class ProposalModes { single, links };

struct SamplingSpec {
  SamplingMethod method = SamplingMethod::crude;
  ProposalKind proposal = ProposalKind::cross_entropy;
  //! The defensive share of the true pmf in q_l, in (0, 1]: w <= alpha^-N.
  double alpha = 0.1;
  double tilt_per_mps2 = 1.0;  //!< tilt: > 0 favours weak brakes (small D)
  //! table: `count` weights (every follower) or N x count weights, row l - 1 for follower l; each
  //! row is normalised (it need not sum to 1, but must have a positive sum).
  std::vector<double> table;
  std::int64_t pilot_samples = 1000;  //!< cross_entropy: samples per pilot round
  int pilot_rounds = 8;               //!< cross_entropy: the most rounds
  double rho = 0.1;                   //!< cross_entropy: the elite fraction of a round
  ProposalModes modes = ProposalModes::single;  //!< cross_entropy: one proposal or a mixture
  //! Set by a tuning with modes = links, not an input: the mixture's shares pi_k; the table then
  //! holds shares.size() components of N rows each (component-major). Empty: one component.
  std::vector<double> shares;
  //! Set by the tuning (kernel/cross_entropy.h), not an input: the pilot's platoons, reported
  //! with the results and counted in their cost.
  std::int64_t pilot_samples_used = 0;

  //! Whether the samples carry likelihood ratios: importance sampling, or exact enumeration (the
  //! uniform proposal over the combinations; the kernel and the tallies treat both alike).
  bool importance() const { return method != SamplingMethod::crude; }
  //! Importance sampling from a proposal (tilt, table or cross_entropy): not exact enumeration.
  bool draws_proposal() const { return method == SamplingMethod::importance; }
  //! Exact enumeration (model/enumeration.h).
  bool exact() const { return method == SamplingMethod::exact; }
  //! Importance sampling whose proposal is still to be tuned by cross-entropy pilot rounds
  //! (kernel/cross_entropy.h): a tuned scenario's proposal is a table.
  bool tunes_proposal() const {
    return draws_proposal() && proposal == ProposalKind::cross_entropy;
  }
  bool operator==(const SamplingSpec&) const = default;
};

//! What counts as the event whose probability P is: a collision of follower at_or_behind or of any
//! follower behind it (links at_or_behind .. N). 1 (the default) is any collision.
struct EventSpec {
  int at_or_behind = 1;
  bool operator==(const EventSpec&) const = default;
};

const char* sampling_method_name(SamplingMethod m);
const char* proposal_kind_name(ProposalKind k);
const char* proposal_modes_name(ProposalModes m);

}  // namespace platoon
