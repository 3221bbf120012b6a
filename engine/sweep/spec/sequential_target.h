#pragma once
//! What a precision target (precision_spec.h) and a threshold target (threshold_spec.h) share:
//! they sample block by block until a confidence sequence answers, at a confidence and under a
//! cap on n. One reading and one check of those two keys for both.

#include <cstdint>
#include <functional>
#include <string>

#include "io/json_fields.h"

namespace platoon {

//! How a target's keys are named where they were given: a sweep file's "precision." + key, or a
//! flag of `platoon run` ("halfwidth" -> "--halfwidth", "confidence" -> "--target-confidence").
//! Every spelling goes through the same check (check_precision, check_threshold), so a range
//! lives in one place and only the name in the message differs (issue 36).
using TargetKeyName = std::function<std::string(const std::string& key)>;

//! The sweep file's naming: `field_prefix` + key ("precision.halfwidth").
TargetKeyName prefixed_target_keys(const std::string& field_prefix);

//! Reads the optional keys "confidence" and "max_samples" (1..2^40) of a target object into
//! `confidence` and `max_samples` (left as they are when absent); throws FieldError naming
//! in.field(key) on a wrong type or range.
void read_sequential_keys(const JsonObjectReader& in, double& confidence,
                          std::int64_t& max_samples);

//! Throws FieldError naming name("confidence") unless 0 < confidence < 1, or name("max_samples")
//! unless 1 <= max_samples <= 2^40.
void check_sequential_keys(double confidence, std::int64_t max_samples, const std::string& where,
                           const TargetKeyName& name);

}  // namespace platoon
