#include "sweep/spec/precision_spec.h"

#include <fmt/format.h>

#include <cmath>

#include "io/json_fields.h"
#include "model/validate.h"

namespace platoon {

const std::vector<std::string>& precision_metric_names() {
  static const std::vector<std::string> names = {"p_collision", "expected_collisions", "severity"};
  return names;
}

const std::string& precision_metric_name(PrecisionMetric m) {
  return precision_metric_names().at(static_cast<std::size_t>(m));
}

void check_precision(const PrecisionSpec& p, const std::string& where,
                     const std::string& field_prefix) {
  const auto field = [&](const char* k) { return field_prefix + k; };
  if (!(std::isfinite(p.halfwidth) && p.halfwidth > 0))
    throw FieldError(field("halfwidth"), where,
                     fmt::format("{} = {} is not allowed: a half-width must be > 0 and finite (in "
                                 "the metric's unit)",
                                 field("halfwidth"), p.halfwidth));
  if (p.metric == PrecisionMetric::p_collision && !(p.halfwidth < 0.5))
    throw FieldError(field("halfwidth"), where,
                     fmt::format("{} = {} is not allowed: a half-width of P must be below 0.5 "
                                 "(P lies in [0, 1])",
                                 field("halfwidth"), p.halfwidth));
  if (!(p.confidence > 0 && p.confidence < 1))
    throw FieldError(field("confidence"), where,
                     fmt::format("{} = {} is not allowed: a confidence must lie in (0, 1), e.g. "
                                 "0.95",
                                 field("confidence"), p.confidence));
  if (p.max_samples < 1 || p.max_samples > kMaxSamples)
    throw FieldError(field("max_samples"), where,
                     fmt::format("{} = {} is not allowed: expected a whole number in 1..2^40",
                                 field("max_samples"), p.max_samples));
}

PrecisionSpec precision_from_json(const nlohmann::json& j, const std::string& where) {
  JsonObjectReader in(j, where, "precision");
  in.reject_unknown({"metric", "halfwidth", "confidence", "max_samples"});
  PrecisionSpec p;
  const int m = in.read_choice("metric", precision_metric_names());
  if (m >= 0) p.metric = static_cast<PrecisionMetric>(m);
  if (!in.has("halfwidth"))
    throw FieldError("precision.halfwidth", where,
                     "precision.halfwidth is missing: expected the half-width to reach (e.g. "
                     "0.01 for P)");
  p.halfwidth = json_number(in.at("halfwidth"), where, "precision.halfwidth");
  if (in.has("confidence"))
    p.confidence = json_number(in.at("confidence"), where, "precision.confidence");
  if (in.has("max_samples"))
    p.max_samples =
        json_integer(in.at("max_samples"), where, "precision.max_samples", 1, kMaxSamples);
  check_precision(p, where, "precision.");
  return p;
}

nlohmann::json precision_to_json(const PrecisionSpec& p) {
  return {{"metric", precision_metric_name(p.metric)},
          {"halfwidth", p.halfwidth},
          {"confidence", p.confidence},
          {"max_samples", p.max_samples}};
}

}  // namespace platoon
