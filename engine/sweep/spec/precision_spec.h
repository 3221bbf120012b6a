#pragma once
//! A precision target, as a sweep file's "precision" key or `platoon run --halfwidth` states it:
//! sample each (job, D0) block by block until the anytime-valid confidence sequence of one metric
//! is at most `halfwidth` wide on each side, or `max_samples` are in (precision_target.h).
//!
//!   "precision": {"metric": "p_collision", "halfwidth": 0.01, "confidence": 0.95,
//!                 "max_samples": 100000}
//!
//! or, instead of "halfwidth", "relative_halfwidth": 0.1: stop once the half-width is at most
//! that fraction of the estimate (a half-width of 10% of P), the target for rare events.

#include <cstdint>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace platoon {

//! The metric whose interval a precision target narrows.
enum class PrecisionMetric { p_collision, expected_collisions, severity };

//! "p_collision", "expected_collisions", "severity", in the enum's order (the table's column
//! names).
const std::vector<std::string>& precision_metric_names();

struct PrecisionSpec {
  PrecisionMetric metric = PrecisionMetric::p_collision;
  double halfwidth = 0.01;  //!< in the metric's unit (1, collisions, m/s); > 0
  //! halfwidth is a fraction of the estimate, in (0, 1): reached when the sequence's half-width
  //! is at most halfwidth times the metric's estimate (never while the estimate is 0).
  bool relative = false;
  double confidence = 0.95;
  std::int64_t max_samples = 100000;  //!< cap on n per (job, D0), 1..2^40
};

//! "p_collision" etc.
const std::string& precision_metric_name(PrecisionMetric m);

//! The factor of a P target's tuning: bernoulli_cs is tuned at kPrecisionTuning times the Wilson
//! worst-case n, z^2 / (4 h^2) (precision_target.h, precision_tuned_n).
inline constexpr double kPrecisionTuning = 2.5;

//! The smallest half-width of P a target may ask for at `confidence`: the one whose tuning is
//! bernoulli_cs's kMaxTunedN (stats/confidence_sequence.h), z sqrt(2.5 / (4 kMaxTunedN)), about
//! 4.9e-8 at 95 %. Below it the sequence cannot be computed (it collapsed onto the estimate);
//! such a target would need more than 1e14 samples, beyond the 2^40 a run may take, anyway.
double smallest_precision_halfwidth(double confidence);

//! Why a target's half-width of P lies below smallest_precision_halfwidth (a sentence naming the
//! bound), or "" when it does not (or the target is relative, or not on P): the one
//! check of that bound, for the sweep file and the flags alike.
std::string halfwidth_below_floor(const PrecisionSpec& p);

//! Checks a target (halfwidth > 0 and finite, below 0.5 for p_collision; a relative one in
//! (0, 1), naming relative_halfwidth; confidence in (0, 1);
//! max_samples in 1..2^40); throws FieldError naming name("halfwidth") etc. (name: how the keys
//! were spelled, sequential_target.h's TargetKeyName) and `where`. The one check of a target,
//! whether a sweep file or run's flags give it.
void check_precision(const PrecisionSpec& p, const std::string& where,
                     const std::function<std::string(const std::string&)>& name);

//! Reads a sweep's "precision" object (keys metric, halfwidth or relative_halfwidth (exactly one),
//! confidence, max_samples); throws FieldError naming "precision.<key>" and `where`.
PrecisionSpec precision_from_json(const nlohmann::json& j, const std::string& where);

//! Why `target` cannot stop on importance-weighted samples, or "" when it can: only P has a
//! target there (a sentence naming precision.metric / --precision-metric for N and S).
std::string importance_precision_refusal(const PrecisionSpec& target);

//! The target as JSON (for summary.json and result files); a relative target writes
//! relative_halfwidth where an absolute one writes halfwidth.
nlohmann::json precision_to_json(const PrecisionSpec& p);

}  // namespace platoon
