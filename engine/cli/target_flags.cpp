#include "cli/target_flags.h"

#include <fmt/format.h>

#include <algorithm>
#include <string>

#include "cli/flag_parse.h"
#include "model/validate.h"

namespace platoon::cli {

namespace {

//! The flag that spells each key of a target (sequential_target.h's TargetKeyName): the ranges are
//! checked by check_precision / check_threshold, as for a sweep file, and named as flags here.
std::string target_flag(const std::string& key) {
  if (key == "confidence") return "--target-confidence";
  std::string flag = key;
  std::replace(flag.begin(), flag.end(), '_', '-');
  return "--" + flag;
}

//! --target-confidence and --max-samples into a target's confidence and cap (left when absent).
void sequential_flags(const RunFlags& f, double& confidence, std::int64_t& max_samples) {
  if (const std::string* c = f.value("target-confidence"))
    confidence = parse_number_flag("target-confidence", *c);
  if (const std::string* n = f.value("max-samples"))
    max_samples = parse_integer_flag("max-samples", *n, 1, kMaxSamples);
}

}  // namespace

std::optional<PrecisionSpec> precision_flags(const RunFlags& f) {
  const std::string* absolute = f.value("halfwidth");
  const std::string* relative = f.value("relative-halfwidth");
  if (absolute && relative)
    flag_error("relative-halfwidth", *relative,
               "--halfwidth and --relative-halfwidth both given: a precision target narrows its "
               "interval to one of them");
  const std::string* h = absolute ? absolute : relative;
  const char* h_name = absolute ? "halfwidth" : "relative-halfwidth";
  if (!h) {
    if (const std::string* v = f.value("precision-metric"))
      flag_error("precision-metric", *v,
                 "it goes with --halfwidth H or --relative-halfwidth R (a precision target); "
                 "give one of them");
    if (f.given("at-most") || f.given("at-least")) return std::nullopt;  // threshold_flags
    for (const char* name : {"max-samples", "target-confidence"})
      if (const std::string* v = f.value(name))
        flag_error(name, *v,
                   "it goes with --halfwidth H, --at-most P0 or --at-least P0 (a target); give "
                   "one of them");
    return std::nullopt;
  }
  PrecisionSpec p;
  p.relative = relative != nullptr;
  p.halfwidth = parse_number_flag(h_name, *h);
  if (const std::string* m = f.value("precision-metric"))
    p.metric = static_cast<PrecisionMetric>(
        parse_choice_flag("precision-metric", *m, precision_metric_names()));
  sequential_flags(f, p.confidence, p.max_samples);
  check_precision(p, kCommandLine, target_flag);
  if (f.given("samples"))
    flag_error("samples", *f.value("samples"),
               fmt::format("--samples and --{} both set n: with --{} n is chosen per D0; cap "
                           "it with --max-samples",
                           h_name, h_name));
  return p;
}

std::optional<ThresholdSpec> threshold_flags(const RunFlags& f) {
  const std::string* most = f.value("at-most");
  const std::string* least = f.value("at-least");
  if (!most && !least) {
    if (const std::string* z = f.value("zone"))
      flag_error("zone", *z, "it goes with --at-most P0 or --at-least P0 (a threshold target)");
    return std::nullopt;
  }
  const char* name = most ? "at-most" : "at-least";
  const std::string& text = most ? *most : *least;
  if (most && least)
    flag_error("at-least", *least,
               "--at-most and --at-least both given: a threshold target tests one claim");
  for (const char* h_name : {"halfwidth", "relative-halfwidth"})
    if (const std::string* h = f.value(h_name))
      flag_error(h_name, *h,
                 fmt::format("--{} and --{} both given: a D0 stops either when its interval is "
                             "narrow enough or when it excludes P0; choose one",
                             h_name, name));
  if (f.given("samples"))
    flag_error("samples", *f.value("samples"),
               fmt::format("--samples and --{} both set n: with a threshold target n is chosen "
                           "per D0; cap it with --max-samples",
                           name));
  ThresholdSpec t;
  t.side = most ? ThresholdSide::at_most : ThresholdSide::at_least;
  t.p0 = parse_number_flag(name, text);
  sequential_flags(f, t.confidence, t.max_samples);
  if (const std::string* z = f.value("zone")) t.zone = parse_number_flag("zone", *z);
  check_threshold(t, kCommandLine, target_flag);
  return t;
}

}  // namespace platoon::cli
