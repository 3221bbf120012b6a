#include "sweep/spec/sequential_target.h"

#include <fmt/format.h>

#include "model/validate.h"

namespace platoon {

void read_sequential_keys(const JsonObjectReader& in, double& confidence,
                          std::int64_t& max_samples) {
  if (in.has("confidence"))
    confidence = json_number(in.at("confidence"), in.where(), in.field("confidence"));
  if (in.has("max_samples"))
    max_samples =
        json_integer(in.at("max_samples"), in.where(), in.field("max_samples"), 1, kMaxSamples);
}

TargetKeyName prefixed_target_keys(const std::string& field_prefix) {
  return [field_prefix](const std::string& key) { return field_prefix + key; };
}

void check_sequential_keys(double confidence, std::int64_t max_samples, const std::string& where,
                           const TargetKeyName& name) {
  if (!(confidence > 0 && confidence < 1))
    throw FieldError(name("confidence"), where,
                     fmt::format("{} = {} is not allowed: a confidence must lie in (0, 1), e.g. "
                                 "0.95",
                                 name("confidence"), confidence));
  if (max_samples < 1 || max_samples > kMaxSamples)
    throw FieldError(name("max_samples"), where,
                     fmt::format("{} = {} is not allowed: expected a whole number in 1..2^40",
                                 name("max_samples"), max_samples));
}

}  // namespace platoon
