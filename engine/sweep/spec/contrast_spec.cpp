#include "sweep/spec/contrast_spec.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "io/json_fields.h"
#include "model/validate.h"

namespace platoon {

namespace {

bool valid_contrast_name(const std::string& s) {
  if (s.empty() || s.size() > 100 || s[0] == '.' || s[0] == '-') return false;
  return std::all_of(s.begin(), s.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' ||
           c == '-' || c == '.';
  });
}

nlohmann::json read_selector(const JsonObjectReader& in, const std::string& key,
                             const std::vector<std::string>& known) {
  const std::string f = in.field(key);
  if (!in.has(key))
    throw FieldError(f, in.where(),
                     fmt::format("{} is missing: expected {{field: value, ...}} selecting one job "
                                 "(e.g. {{\"r\": 2, \"d\": 4}})",
                                 f));
  const nlohmann::json& v = in.at(key);
  if (!v.is_object() || v.empty())
    throw FieldError(f, in.where(),
                     fmt::format("{} = {}: expected a non-empty object {{field: value, ...}} "
                                 "selecting one job",
                                 f, json_excerpt(v)));
  for (auto it = v.begin(); it != v.end(); ++it) {
    if (it.key() == "D0")
      throw FieldError(f + ".D0", in.where(),
                       fmt::format("{}.D0: a contrast compares every D0 of its two jobs; select "
                                   "the jobs by other fields",
                                   f));
    if (std::find(known.begin(), known.end(), it.key()) == known.end())
      throw FieldError(f + "." + it.key(), in.where(),
                       fmt::format("{}: \"{}\" is not a field of the experiment (did you mean "
                                   "\"{}\"?)",
                                   f, text_excerpt(it.key()), nearest_key(it.key(), known)));
  }
  return v;
}

std::optional<double> read_margin(const JsonObjectReader& in, const std::string& key) {
  if (!in.has(key)) return std::nullopt;
  const double m = json_number(in.at(key), in.where(), in.field(key));
  if (!(m > 0 && std::isfinite(m)))
    throw FieldError(in.field(key), in.where(),
                     fmt::format("{} = {} is not allowed: an equivalence margin must be > 0 and "
                                 "finite (in the metric's unit)",
                                 in.field(key), json_excerpt(in.at(key))));
  return m;
}

ContrastMargins read_margins(const JsonObjectReader& in, const std::string& key) {
  ContrastMargins out;
  JsonObjectReader m(in.at(key), in.where(), in.field(key));
  m.reject_unknown({"p_collision", "expected_collisions", "severity"});
  out.p_collision = read_margin(m, "p_collision");
  out.expected_collisions = read_margin(m, "expected_collisions");
  out.severity = read_margin(m, "severity");
  if (out.p_collision && *out.p_collision >= 1)
    throw FieldError(m.field("p_collision"), in.where(),
                     fmt::format("{} = {} is not allowed: a margin of P must be below 1",
                                 m.field("p_collision"), *out.p_collision));
  return out;
}

NonInferiority read_non_inferiority(const JsonObjectReader& in) {
  NonInferiority out;
  JsonObjectReader ni(in.at("non_inferiority"), in.where(), in.field("non_inferiority"));
  ni.reject_unknown({"margin", "better"});
  if (!ni.has("margin"))
    throw FieldError(ni.field("margin"), in.where(),
                     fmt::format("{} is missing: expected the non-inferiority margins, e.g. "
                                 "{{\"p_collision\": 0.01}}",
                                 ni.field("margin")));
  out.margin = read_margins(ni, "margin");
  const int b = ni.read_choice("better", {"lower", "higher"});
  if (b >= 0) out.better = static_cast<Better>(b);
  return out;
}

}  // namespace

const char* better_name(Better b) {
  return b == Better::lower ? "lower" : "higher";
}

const char* holm_family_name(HolmFamily f) {
  return f == HolmFamily::d0 ? "d0" : "sweep";
}

std::vector<ContrastSpec> contrasts_from_json(const nlohmann::json& list, const std::string& where,
                                              const std::vector<std::string>& known_paths) {
  if (!list.is_array())
    throw FieldError("contrasts", where,
                     fmt::format("contrasts = {} has the wrong type ({}): expected a list [...]",
                                 json_excerpt(list), json_type_phrase(list)));
  std::vector<ContrastSpec> out;
  std::set<std::string> names;
  for (std::size_t k = 0; k < list.size(); ++k) {
    ContrastSpec c;
    c.origin = fmt::format("contrasts[{}]", k);
    JsonObjectReader in(list[k], where, c.origin);
    in.reject_unknown({"name", "a", "b", "margin", "non_inferiority", "holm", "confidence"});
    if (!in.has("name"))
      throw FieldError(in.field("name"), where,
                       fmt::format("{}.name is missing: expected the contrast's name", c.origin));
    in.read("name", c.name);
    if (!valid_contrast_name(c.name))
      throw FieldError(in.field("name"), where,
                       fmt::format("{}.name = \"{}\" is not allowed: expected letters, digits, "
                                   "'_', '-' and '.' (it names figures/contrast_<name>)",
                                   c.origin, text_excerpt(c.name)));
    if (!names.insert(c.name).second)
      throw FieldError(in.field("name"), where,
                       fmt::format("{}.name = \"{}\" is used by an earlier contrast", c.origin,
                                   text_excerpt(c.name)));
    c.a = read_selector(in, "a", known_paths);
    c.b = read_selector(in, "b", known_paths);
    if (in.has("margin")) c.margin = read_margins(in, "margin");
    if (in.has("non_inferiority")) c.non_inferiority = read_non_inferiority(in);
    const int holm = in.read_choice("holm", {"d0", "sweep"});
    if (holm >= 0) c.holm = static_cast<HolmFamily>(holm);
    if (in.has("confidence")) {
      c.confidence = json_number(in.at("confidence"), where, in.field("confidence"));
      if (!(c.confidence >= 0.5 && c.confidence < 1))
        throw FieldError(in.field("confidence"), where,
                         fmt::format("{} = {} is not allowed: expected a confidence in [0.5, 1) "
                                     "(the equivalence test runs at 1 - 2 (1 - confidence))",
                                     in.field("confidence"), c.confidence));
    }
    out.push_back(std::move(c));
  }
  return out;
}

namespace {

nlohmann::json margins_to_json(const ContrastMargins& m) {
  nlohmann::json out = nlohmann::json::object();
  if (m.p_collision) out["p_collision"] = *m.p_collision;
  if (m.expected_collisions) out["expected_collisions"] = *m.expected_collisions;
  if (m.severity) out["severity"] = *m.severity;
  return out;
}

}  // namespace

nlohmann::json contrast_to_json(const ContrastSpec& c) {
  nlohmann::json j = {{"name", c.name},
                      {"a", c.a},
                      {"b", c.b},
                      {"margin", margins_to_json(c.margin)},
                      {"confidence", c.confidence},
                      {"holm", holm_family_name(c.holm)}};
  const ContrastMargins& ni = c.non_inferiority.margin;
  if (ni.p_collision || ni.expected_collisions || ni.severity)
    j["non_inferiority"] = {{"margin", margins_to_json(ni)},
                            {"better", better_name(c.non_inferiority.better)}};
  return j;
}

}  // namespace platoon
