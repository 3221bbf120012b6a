#include "sweep/spec/precision_spec.h"

#include <fmt/format.h>

#include <cmath>

#include "io/json_fields.h"
#include "model/validate.h"
#include "stats/confidence_sequence.h"
#include "stats/metrics.h"
#include "sweep/spec/sequential_target.h"

namespace platoon {

const std::vector<std::string>& precision_metric_names() {
  static const std::vector<std::string> names = {"p_collision", "expected_collisions", "severity"};
  return names;
}

const std::string& precision_metric_name(PrecisionMetric m) {
  return precision_metric_names().at(static_cast<std::size_t>(m));
}

double smallest_precision_halfwidth(double confidence) {
  const double z = normal_quantile_two_sided(confidence);
  return z * std::sqrt(kPrecisionTuning / (4 * kMaxTunedN));
}

void check_precision(const PrecisionSpec& p, const std::string& where, const TargetKeyName& field) {
  if (p.relative) {
    if (!(p.halfwidth > 0 && p.halfwidth < 1))
      throw FieldError(field("relative_halfwidth"), where,
                       fmt::format("{} = {} is not allowed: a relative half-width is a fraction "
                                   "of the estimate, in (0, 1) (e.g. 0.1 for +-10%)",
                                   field("relative_halfwidth"), p.halfwidth));
  } else if (!(std::isfinite(p.halfwidth) && p.halfwidth > 0)) {
    throw FieldError(field("halfwidth"), where,
                     fmt::format("{} = {} is not allowed: a half-width must be > 0 and finite (in "
                                 "the metric's unit)",
                                 field("halfwidth"), p.halfwidth));
  }
  if (!p.relative && p.metric == PrecisionMetric::p_collision && !(p.halfwidth < 0.5))
    throw FieldError(field("halfwidth"), where,
                     fmt::format("{} = {} is not allowed: a half-width of P must be below 0.5 "
                                 "(P lies in [0, 1])",
                                 field("halfwidth"), p.halfwidth));
  check_sequential_keys(p.confidence, p.max_samples, where, field);
  if (!p.relative && p.metric == PrecisionMetric::p_collision)
    if (const std::string why = halfwidth_below_floor(p); !why.empty())
      throw FieldError(field("halfwidth"), where,
                       fmt::format("{} = {:g} is not allowed: {}", field("halfwidth"), p.halfwidth,
                                   why));
}

std::string halfwidth_below_floor(const PrecisionSpec& p) {
  if (p.relative || p.metric != PrecisionMetric::p_collision) return "";
  const double floor = smallest_precision_halfwidth(p.confidence);
  if (p.halfwidth >= floor) return "";
  return fmt::format(
      "it lies below what the confidence sequence of P can resolve: at confidence {:g} the "
      "smallest "
      "half-width is {:.3g} (its beta-binomial prior is tuned at 2.5 z^2 / (4 h^2) samples, "
      "which must stay below {:g}); such a target would need more samples than a run may take "
      "(2^40) anyway: ask for a larger half-width or a relative one",
      p.confidence, floor, kMaxTunedN);
}

PrecisionSpec precision_from_json(const nlohmann::json& j, const std::string& where) {
  JsonObjectReader in(j, where, "precision");
  in.reject_unknown({"metric", "halfwidth", "relative_halfwidth", "confidence", "max_samples"});
  PrecisionSpec p;
  const int m = in.read_choice("metric", precision_metric_names());
  if (m >= 0) p.metric = static_cast<PrecisionMetric>(m);
  if (in.has("halfwidth") && in.has("relative_halfwidth"))
    throw FieldError("precision.relative_halfwidth", where,
                     "precision.halfwidth and precision.relative_halfwidth are both given: a "
                     "target narrows its interval to one of them");
  if (!in.has("halfwidth") && !in.has("relative_halfwidth"))
    throw FieldError("precision.halfwidth", where,
                     "precision.halfwidth is missing: expected the half-width to reach (e.g. "
                     "0.01 for P), or relative_halfwidth (e.g. 0.1 for +-10% of P)");
  p.relative = in.has("relative_halfwidth");
  const char* key = p.relative ? "relative_halfwidth" : "halfwidth";
  p.halfwidth = json_number(in.at(key), where, in.field(key));
  read_sequential_keys(in, p.confidence, p.max_samples);
  check_precision(p, where, prefixed_target_keys("precision."));
  return p;
}

std::string importance_precision_refusal(const PrecisionSpec& target) {
  if (target.metric == PrecisionMetric::p_collision) return "";
  return fmt::format(
      "a precision target on {} is not available under sampling.method importance: only P "
      "(precision.metric p_collision, --precision-metric p_collision) stops on the "
      "asymptotic-weighted sequence; the tables still show N's and S's weighted sequences",
      precision_metric_name(target.metric));
}

nlohmann::json precision_to_json(const PrecisionSpec& p) {
  return {{"metric", precision_metric_name(p.metric)},
          {p.relative ? "relative_halfwidth" : "halfwidth", p.halfwidth},
          {"confidence", p.confidence},
          {"max_samples", p.max_samples}};
}

}  // namespace platoon
