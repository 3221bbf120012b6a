#pragma once
//! A threshold target, as a sweep file's "threshold" key or `platoon run --at-most / --at-least`
//! states it: sample each (job, D0) block by block until the anytime-valid confidence sequence of
//! P excludes p0, or `max_samples` are in (threshold_target.h), and say on which side P lies.
//!
//!   "threshold": {"at_most": 0.01, "confidence": 0.95, "max_samples": 100000}
//!
//! Exactly one of at_most / at_least names p0 and the claim: at_most asks "is P <= p0?" (met when
//! the verdict is below), at_least "is P >= p0?" (met when above). Optional "zone": an
//! indifference zone [p0 - zone, p0 + zone] (issue 34): a point whose sequence lies inside it
//! stops there with the verdict within_zone, rather than sampling to the cap to decide a P too
//! close to p0 to matter (a search counts it as passing and says so).

#include <cstdint>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>

namespace platoon {

//! Which claim a threshold target tests.
enum class ThresholdSide { at_most, at_least };

//! "at_most" or "at_least".
const char* threshold_side_name(ThresholdSide s);

struct ThresholdSpec {
  ThresholdSide side = ThresholdSide::at_most;
  double p0 = 0.01;                   //!< the threshold of P, in (0, 1)
  double confidence = 0.95;           //!< of the sequence: P(wrong verdict) <= 1 - confidence
  std::int64_t max_samples = 100000;  //!< cap on n per (job, D0), 1..2^40
  double zone = 0;                    //!< the indifference zone's half-width around p0; 0: none
  //! Set for a search's probes (probe_target), not an input: under importance sampling a probe
  //! that has seen no event by no_event_samples closes (ThresholdPoint::no_event), and the search
  //! runs the value again by crude sampling (grid_search.h).
  bool crude_fallback = false;
};

//! The samples after which a probe with no event seen under importance sampling gives up on
//! its proposal: the n at which a crude sequence with no event would exclude p0 (for at_most;
//! 0 events in n samples put P below p0), rounded up to whole blocks of `block` samples; the
//! probe's max_samples when that is larger (then it never gives up).
std::int64_t no_event_samples(const ThresholdSpec& t, std::int64_t block);

//! Checks a target (p0 in (0, 1), confidence in (0, 1), max_samples in 1..2^40, zone in
//! [0, min(p0, 1 - p0))); throws FieldError naming name("at_most") (or the key at fault; name:
//! how the keys were spelled, sequential_target.h's TargetKeyName) and `where`. The one check of a
//! threshold target, whether a sweep file or run's flags give it.
void check_threshold(const ThresholdSpec& t, const std::string& where,
                     const std::function<std::string(const std::string&)>& name);

//! Reads a sweep's "threshold" object (exactly one of at_most / at_least; confidence and
//! max_samples optional); throws FieldError naming "threshold.<key>" and `where`.
ThresholdSpec threshold_from_json(const nlohmann::json& j, const std::string& where);

//! The target as JSON ({"at_most": p0, "confidence": ..., "max_samples": ...}, "zone" when set).
nlohmann::json threshold_to_json(const ThresholdSpec& t);

}  // namespace platoon
