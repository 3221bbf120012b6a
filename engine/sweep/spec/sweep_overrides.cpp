#include "sweep/spec/sweep_overrides.h"

#include <fmt/format.h>

#include <algorithm>

#include "io/field_registry.h"
#include "io/json_fields.h"
#include "model/validation_error.h"
#include "sweep/spec/json_path.h"

namespace platoon {

namespace {

constexpr const char* kCommandLine = "command line";

//! The sweep's own keys an override may set at the top level (the rest go into the base).
bool sweep_level(const std::string& key) {
  if (key == "seed" || key == "samples") return true;
  const std::string head = key.substr(0, key.find('.'));
  return key != head && (head == "precision" || head == "threshold");
}

//! The fields an axis or group of the file varies, with the axis that does ("axes[1]").
std::vector<std::pair<std::string, std::string>> varied_fields(const nlohmann::json& sweep) {
  std::vector<std::pair<std::string, std::string>> out;
  if (!sweep.is_object()) return out;
  if (const auto it = sweep.find("axes"); it != sweep.end() && it->is_array())
    for (std::size_t k = 0; k < it->size(); ++k)
      if ((*it)[k].is_object() && (*it)[k].contains("field") && (*it)[k]["field"].is_string())
        out.emplace_back((*it)[k]["field"].get<std::string>(), fmt::format("axes[{}]", k));
  if (const auto it = sweep.find("groups"); it != sweep.end() && it->is_array())
    for (std::size_t k = 0; k < it->size(); ++k)
      if ((*it)[k].is_object() && (*it)[k].contains("fields") && (*it)[k]["fields"].is_array())
        for (const auto& f : (*it)[k]["fields"])
          if (f.is_string()) out.emplace_back(f.get<std::string>(), fmt::format("groups[{}]", k));
  return out;
}

}  // namespace

SweepOverride parse_set_override(const std::string& text) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0)
    throw FieldError("set", kCommandLine,
                     fmt::format("--set {} is not allowed: expected key=value (e.g. --set d=4, "
                                 "--set comms.loss=bernoulli, --set D0=[7,8])",
                                 text_excerpt(text)));
  SweepOverride o;
  o.key = text.substr(0, eq);
  const std::string value = text.substr(eq + 1);
  o.origin = "--set " + text_excerpt(text);
  o.value = nlohmann::json::parse(value, nullptr, false);
  if (o.value.is_discarded()) o.value = value;  // a name: --set comms.loss=bernoulli
  return o;
}

SweepOverride seed_override(const std::string& text) {
  SweepOverride o;
  o.key = "seed";
  o.origin = "--seed " + text_excerpt(text);
  o.value = nlohmann::json::parse(text, nullptr, false);
  if (!o.value.is_number_unsigned() &&
      !(o.value.is_number_integer() && o.value.get<std::int64_t>() >= 0))
    throw FieldError("seed", kCommandLine,
                     fmt::format("--seed = {} is not allowed: expected a whole number in 0..2^64 - "
                                 "1 (18446744073709551615)",
                                 text_excerpt(text)));
  return o;
}

nlohmann::json apply_sweep_overrides(nlohmann::json sweep,
                                     const std::vector<SweepOverride>& overrides,
                                     const std::string& where) {
  if (overrides.empty()) return sweep;
  if (!sweep.is_object())
    throw FieldError("(top level)", where, "the sweep file is not an object: nothing to --set");
  const auto varied = varied_fields(sweep);
  for (const SweepOverride& o : overrides) {
    if (sweep_level(o.key)) {
      set_path(sweep, o.key, o.value);
      continue;
    }
    const FieldSpec* f = find_field(o.key);
    if (!f || !f->is_input()) {
      std::vector<std::string> names = {"seed", "samples", "precision.halfwidth", "threshold.p0"};
      for (const FieldSpec& g : experiment_fields())
        if (g.is_input()) names.push_back(g.key);
      throw FieldError(o.key, kCommandLine,
                       fmt::format("{}: \"{}\" is not a field of the experiment (did you mean "
                                   "\"{}\"?); fields are dotted paths such as d, pmf.sigma, "
                                   "comms.mean_loss (platoon run --list-fields)",
                                   o.origin, text_excerpt(o.key), nearest_key(o.key, names)));
    }
    for (const auto& [field, axis] : varied)
      if (paths_overlap(field, o.key))
        throw FieldError(o.key, kCommandLine,
                         fmt::format("{}: {} is varied by {} of {}; --set fixes a field no axis "
                                     "or group varies (edit the axis instead)",
                                     o.origin, field, axis, where));
    const nlohmann::json value =
        check_field_value(*f, o.value, fmt::format("{} ({})", kCommandLine, o.origin), o.key);
    if (!sweep.contains("base") || !sweep["base"].is_object())
      sweep["base"] = nlohmann::json::object();
    set_path(sweep["base"], o.key, value);
  }
  return sweep;
}

}  // namespace platoon
