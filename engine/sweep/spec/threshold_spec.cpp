#include "sweep/spec/threshold_spec.h"

#include <fmt/format.h>

#include <cmath>

#include "io/json_fields.h"
#include "model/validate.h"
#include "sweep/spec/sequential_target.h"

namespace platoon {

const char* threshold_side_name(ThresholdSide s) {
  return s == ThresholdSide::at_most ? "at_most" : "at_least";
}

void check_threshold(const ThresholdSpec& t, const std::string& where, const TargetKeyName& name) {
  const std::string side = name(threshold_side_name(t.side));
  if (!(t.p0 > 0 && t.p0 < 1))
    throw FieldError(side, where,
                     fmt::format("{} = {} is not allowed: a threshold of P must lie in (0, 1) (P = "
                                 "0 or 1 can never be excluded by a sequence that contains it)",
                                 side, t.p0));
  check_sequential_keys(t.confidence, t.max_samples, where, name);
}

ThresholdSpec threshold_from_json(const nlohmann::json& j, const std::string& where) {
  JsonObjectReader in(j, where, "threshold");
  in.reject_unknown({"at_most", "at_least", "confidence", "max_samples"});
  ThresholdSpec t;
  if (in.has("at_most") == in.has("at_least"))
    throw FieldError("threshold.at_most", where,
                     in.has("at_most")
                         ? "threshold.at_most and threshold.at_least are both given: a threshold "
                           "target tests one claim, P <= p0 or P >= p0"
                         : "threshold needs at_most or at_least: the p0 that P is tested against "
                           "(e.g. {\"at_most\": 0.01})");
  t.side = in.has("at_most") ? ThresholdSide::at_most : ThresholdSide::at_least;
  const char* key = threshold_side_name(t.side);
  t.p0 = json_number(in.at(key), where, in.field(key));
  read_sequential_keys(in, t.confidence, t.max_samples);
  check_threshold(t, where, prefixed_target_keys("threshold."));
  return t;
}

nlohmann::json threshold_to_json(const ThresholdSpec& t) {
  return {{threshold_side_name(t.side), t.p0},
          {"confidence", t.confidence},
          {"max_samples", t.max_samples}};
}

}  // namespace platoon
