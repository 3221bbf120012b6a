#include "sweep/spec/threshold_spec.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "io/json_fields.h"
#include "model/validate.h"
#include "stats/confidence_sequence.h"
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
  if (!(t.zone >= 0 && t.zone < std::min(t.p0, 1 - t.p0)))
    throw FieldError(
        name("zone"), where,
        fmt::format("{} = {} is not allowed: the indifference zone is the half-width "
                    "of [p0 - zone, p0 + zone] around p0 = {}, in [0, {}) (inside (0, "
                    "1); 0: none)",
                    name("zone"), t.zone, t.p0, std::min(t.p0, 1 - t.p0)));
}

std::int64_t no_event_samples(const ThresholdSpec& t, std::int64_t block) {
  // bernoulli_cs(0, n).hi < p0 with the Jeffreys prior: hi ~ (ln(1/alpha) + ln(n) / 2 + 1) / n; a
  // bisection over n on the sequence itself keeps it exact.
  std::int64_t lo = 0, hi = std::max<std::int64_t>(1, t.max_samples);
  if (!(bernoulli_cs(0, hi, t.confidence).hi < t.p0)) return t.max_samples;
  while (hi - lo > 1) {
    const std::int64_t mid = lo + (hi - lo) / 2;
    (bernoulli_cs(0, mid, t.confidence).hi < t.p0 ? hi : lo) = mid;
  }
  const std::int64_t b = std::max<std::int64_t>(1, block);
  return std::min(t.max_samples, (hi + b - 1) / b * b);
}

ThresholdSpec threshold_from_json(const nlohmann::json& j, const std::string& where) {
  JsonObjectReader in(j, where, "threshold");
  in.reject_unknown({"at_most", "at_least", "confidence", "max_samples", "zone"});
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
  if (in.has("zone")) t.zone = json_number(in.at("zone"), where, in.field("zone"));
  check_threshold(t, where, prefixed_target_keys("threshold."));
  return t;
}

nlohmann::json threshold_to_json(const ThresholdSpec& t) {
  nlohmann::json j = {{threshold_side_name(t.side), t.p0},
                      {"confidence", t.confidence},
                      {"max_samples", t.max_samples}};
  if (t.zone > 0) j["zone"] = t.zone;  // only when set: files without a zone keep their bytes
  return j;
}

}  // namespace platoon
