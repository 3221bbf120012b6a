#pragma once
//! A threshold target, as a sweep file's "threshold" key or `platoon run --at-most / --at-least`
//! states it: sample each (job, D0) block by block until the anytime-valid confidence sequence of
//! P excludes p0, or `max_samples` are in (threshold_target.h), and say on which side P lies.
//!
//!   "threshold": {"at_most": 0.01, "confidence": 0.95, "max_samples": 100000}
//!
//! Exactly one of at_most / at_least names p0 and the claim: at_most asks "is P <= p0?" (met when
//! the verdict is below), at_least "is P >= p0?" (met when above).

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
};

//! Checks a target (p0 in (0, 1), confidence in (0, 1), max_samples in 1..2^40); throws
//! FieldError naming name("at_most") (or the key at fault; name: how the keys were spelled,
//! sequential_target.h's TargetKeyName) and `where`. The one check of a threshold target,
//! whether a sweep file or run's flags give it.
void check_threshold(const ThresholdSpec& t, const std::string& where,
                     const std::function<std::string(const std::string&)>& name);

//! Reads a sweep's "threshold" object (exactly one of at_most / at_least; confidence and
//! max_samples optional); throws FieldError naming "threshold.<key>" and `where`.
ThresholdSpec threshold_from_json(const nlohmann::json& j, const std::string& where);

//! The target as JSON ({"at_most": p0, "confidence": ..., "max_samples": ...}).
nlohmann::json threshold_to_json(const ThresholdSpec& t);

}  // namespace platoon
