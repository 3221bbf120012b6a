#include "cli/target_flags.h"

#include <fmt/format.h>

#include <string>

#include "cli/flag_parse.h"
#include "model/validate.h"

namespace platoon::cli {

std::optional<PrecisionSpec> precision_flags(const RunFlags& f) {
  const std::string* h = f.value("halfwidth");
  if (!h) {
    if (const std::string* v = f.value("precision-metric"))
      flag_error("precision-metric", *v,
                 "it goes with --halfwidth H (a precision target); give --halfwidth");
    if (f.given("at-most") || f.given("at-least")) return std::nullopt;  // threshold_flags
    for (const char* name : {"max-samples", "target-confidence"})
      if (const std::string* v = f.value(name))
        flag_error(name, *v,
                   "it goes with --halfwidth H, --at-most P0 or --at-least P0 (a target); give "
                   "one of them");
    return std::nullopt;
  }
  PrecisionSpec p;
  p.halfwidth = parse_number_flag("halfwidth", *h);
  if (const std::string* m = f.value("precision-metric"))
    p.metric = static_cast<PrecisionMetric>(
        parse_choice_flag("precision-metric", *m, precision_metric_names()));
  if (const std::string* c = f.value("target-confidence"))
    p.confidence = parse_number_flag("target-confidence", *c);
  if (const std::string* n = f.value("max-samples"))
    p.max_samples = parse_integer_flag("max-samples", *n, 1, kMaxSamples);
  if (!(p.halfwidth > 0 && (p.metric != PrecisionMetric::p_collision || p.halfwidth < 0.5)))
    flag_error("halfwidth", *h,
               p.metric == PrecisionMetric::p_collision
                   ? "a half-width of P in (0, 0.5)"
                   : "a half-width > 0 in the metric's unit (collisions, m/s)");
  if (!(p.confidence > 0 && p.confidence < 1))
    flag_error("target-confidence", *f.value("target-confidence"), "a confidence in (0, 1)");
  if (f.given("samples"))
    flag_error("samples", *f.value("samples"),
               "--samples and --halfwidth both set n: with --halfwidth n is chosen per D0; cap "
               "it with --max-samples");
  return p;
}

std::optional<ThresholdSpec> threshold_flags(const RunFlags& f) {
  const std::string* most = f.value("at-most");
  const std::string* least = f.value("at-least");
  if (!most && !least) return std::nullopt;
  const char* name = most ? "at-most" : "at-least";
  const std::string& text = most ? *most : *least;
  if (most && least)
    flag_error("at-least", *least,
               "--at-most and --at-least both given: a threshold target tests one claim");
  if (const std::string* h = f.value("halfwidth"))
    flag_error("halfwidth", *h,
               fmt::format("--halfwidth and --{} both given: a D0 stops either when its interval "
                           "is narrow enough or when it excludes P0; choose one",
                           name));
  if (f.given("samples"))
    flag_error("samples", *f.value("samples"),
               fmt::format("--samples and --{} both set n: with a threshold target n is chosen "
                           "per D0; cap it with --max-samples",
                           name));
  ThresholdSpec t;
  t.side = most ? ThresholdSide::at_most : ThresholdSide::at_least;
  t.p0 = parse_number_flag(name, text);
  if (const std::string* c = f.value("target-confidence"))
    t.confidence = parse_number_flag("target-confidence", *c);
  if (const std::string* n = f.value("max-samples"))
    t.max_samples = parse_integer_flag("max-samples", *n, 1, kMaxSamples);
  if (!(t.p0 > 0 && t.p0 < 1)) flag_error(name, text, "a threshold of P in (0, 1)");
  if (!(t.confidence > 0 && t.confidence < 1))
    flag_error("target-confidence", *f.value("target-confidence"), "a confidence in (0, 1)");
  return t;
}

}  // namespace platoon::cli
