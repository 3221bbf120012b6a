#pragma once
//! The paper's three metrics (Algorithm 1's last line) with their sampling statistics.

#include <cstdint>
#include <string>
#include <vector>

#include "stats/tally.h"

namespace platoon {

//! A mean with its standard error and a two-sided interval at the chosen confidence.
struct Estimate {
  double mean = 0, se = 0, lo = 0, hi = 0;
};

//! Importance sampling's diagnostics (docs/MODEL.md, "Rare events"); on = false under crude.
struct WeightDiagnostics {
  bool on = false;
  double effective_samples = 0;  //!< ESS of the event's weights: (sum w I)^2 / sum (w I)^2
  double max_weight_share = 0;   //!< the largest w I over sum w I (1: one sample is all of P)
  double relative_error = 0;     //!< se(P) / P (NaN when P = 0)
  std::int64_t event_samples = 0;  //!< samples in the event, unweighted
  std::int64_t pilot_samples = 0;  //!< cross-entropy pilot platoons (not in `samples`)
  std::vector<double> proposal;    //!< q_lj, N rows of the pmf's count
};

//! How a Metrics' intervals were made: "wilson" (P) and "normal" (N, S) from sampled
//! platoons, "weighted-normal" under importance sampling, "exact" for an exact enumeration
//! (se = 0, lo = hi = the mean).
const char* interval_kind_name(const struct Metrics& m);

struct Metrics {
  std::int64_t samples = 0;
  std::int64_t colliding_samples = 0;
  Estimate p_collision;               //!< P = CN / n, Wilson interval
  Estimate expected_collisions;       //!< N = sum CS(i) / n, normal interval
  Estimate severity;                  //!< S = sum severity(i) / n, non-colliding samples as 0
  Estimate severity_given_collision;  //!< mean severity over colliding samples only
  double hoeffding_epsilon = 0;       //!< eps with 2 exp(-2 n eps^2) = 1 - confidence, for P
  //! Under importance sampling: each link's P (follower l hit l - 1) at [l - 1], and the
  //! diagnostics. P, N, S and these are then weighted means with normal intervals.
  std::vector<Estimate> link_p;
  WeightDiagnostics importance;
  //! The samples were an exact enumeration (model/enumeration.h): every estimate is exact, its se
  //! 0 and its interval the point.
  bool exact = false;
};

//! Two-sided standard normal quantile for a confidence level, e.g. 1.95996 for 0.95.
double normal_quantile_two_sided(double confidence);
//! Wilson score interval of a proportion `successes / n`.
Estimate wilson(std::int64_t successes, std::int64_t n, double confidence = 0.95);
//! Metrics of a tally at the given confidence. With Tally::weighted kept, P is the event's
//! (EventSpec): Wilson on the event's count under crude sampling; under importance sampling P, N,
//! S and each link's P are weighted means sum(w x) / n with normal intervals (P's clamped to
//! [0, 1]), and severity_given_collision is S / P where the event is any collision (NaN
//! otherwise: the weighted count of colliding samples is not kept). For an exact enumeration
//! (WeightedTally::exact) the same weighted means are exact: se 0 and lo = hi = mean, relative
//! error 0, and the effective sample size and largest weight's share not applicable (NaN).
Metrics summarize(const Tally& t, double confidence = 0.95);
//! Thresholds of importance_warning: the effective sample size below which the standard error
//! is not to be trusted, and the share of P one sample may carry.
inline constexpr double kMinEffectiveSamples = 30;
inline constexpr double kMaxWeightShare = 0.5;
//! Under importance sampling, a sentence when the estimate rests on too few effective samples
//! (ESS < kMinEffectiveSamples, the event never seen included) or one sample carries more than
//! kMaxWeightShare of P; empty otherwise (and always under crude sampling).
std::string importance_warning(const Metrics& m);
//! Samples Hoeffding's bound (the paper's eq. 12) needs for P{|X_n - X| > eps} <= delta, for a
//! quantity with values in an interval of the given width (1 for P, N for the collision count).
std::int64_t hoeffding_samples(double epsilon, double delta, double range = 1.0);

}  // namespace platoon
