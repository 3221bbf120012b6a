#include "io/experiment_json.h"

#include <fmt/format.h>

#include <algorithm>

#include "io/field_registry.h"
#include "io/json_fields.h"
#include "io/json_text.h"
#include "io/pmf_json.h"

namespace platoon {

namespace {

using nlohmann::json;

//! The object a field's key lives in: "" at the top level, "pmf", "trucks.pmf" (the key up to its
//! last dot).
std::string group_of(const std::string& key) {
  const auto dot = key.rfind('.');
  return dot == std::string::npos ? "" : key.substr(0, dot);
}

//! The field's name in its object (the key after its last dot).
std::string leaf_of(const std::string& key) {
  const auto dot = key.rfind('.');
  return dot == std::string::npos ? key : key.substr(dot + 1);
}

//! The objects nested directly in `group` ("" the top level: "pmf", "options", "comms", ...;
//! "trucks": "pmf"), in registry order.
std::vector<std::string> child_groups(const std::string& group) {
  std::vector<std::string> n;
  const std::string prefix = group.empty() ? "" : group + ".";
  for (const auto& f : experiment_fields()) {
    const std::string g = group_of(f.key);
    if (g.size() <= prefix.size() || g.compare(0, prefix.size(), prefix) != 0) continue;
    const std::string rest = g.substr(prefix.size());
    const std::string child = rest.substr(0, rest.find('.'));
    if (std::find(n.begin(), n.end(), child) == n.end()) n.push_back(child);
  }
  return n;
}

//! Reads the registry's fields of one object ("" the top level, else a group) into `e`.
}  // namespace

std::string unused_field_detail(const FieldSpec& f, const Experiment& e) {
  const FieldSpec* mode = find_field(f.present_mode);
  // The field that decides may itself be absent (the trucks' pmf shape without trucks): name
  // the one that leaves it out.
  while (mode && !mode->is_present(e) && !mode->present_mode.empty())
    mode = find_field(mode->present_mode);
  if (!mode) return fmt::format("{} is not used by this experiment", f.key);
  std::string words = mode->key;
  std::replace(words.begin(), words.end(), '.', ' ');
  // The mode's values under which the field is used, and the fields this one uses instead.
  std::vector<std::string> uses, takes;
  if (mode->kind == FieldKind::choice)
    for (const std::string& c : mode->choices) {
      Experiment x = e;
      mode->set(x, nlohmann::json(c));
      if (f.is_present(x)) uses.push_back(c);
    }
  for (const FieldSpec& g : experiment_fields())
    if (g.is_input() && g.present_mode == f.present_mode && g.key != f.key && g.is_present(e))
      takes.push_back(g.key);
  std::string out = fmt::format("{} is not used by {} {}", f.key, words, mode->get(e).dump());
  if (!uses.empty()) out += fmt::format(": it is used with {} = {}", mode->key, fmt::join(uses, " or "));
  if (!takes.empty()) out += fmt::format("; {} {} takes {}", words, mode->get(e).dump(),
                                         fmt::join(takes, ", "));
  return out;
}

void read_field_group(const json& j, const std::string& where, const std::string& group,
                      const std::string& path, Experiment& e) {
  JsonObjectReader in(j, where, path);
  std::vector<const FieldSpec*> fields;
  std::vector<std::string> known;
  for (const auto& f : experiment_fields())
    if (f.is_input() && group_of(f.key) == group) {
      fields.push_back(&f);
      known.push_back(leaf_of(f.key));
    }
  const std::vector<std::string> children = child_groups(group);
  for (const auto& g : children) known.push_back(g);
  if (group.empty()) known.push_back(kDocKey);
  for (const FieldSpec* f : fields)
    if (const FieldSpelling* sp = find_spelling_of(f->key)) known.push_back(leaf_of(sp->key));
  std::vector<std::string> every_path;  // "sigma" at the top level means pmf.sigma
  for (const auto& f : experiment_fields())
    if (f.is_input() && f.key.find('.') != std::string::npos) every_path.push_back(f.key);
  in.reject_unknown(known, every_path);
  for (const FieldSpec* f : fields)
    if (const FieldSpelling* sp = find_spelling_of(f->key);
        sp && in.has(leaf_of(f->key)) && in.has(leaf_of(sp->key)))
      throw FieldError(sp->key, where,
                       fmt::format("{} and {} are two spellings of one field: give one of them",
                                   sp->key, f->key));
  for (const FieldSpec* f : fields) {
    if (in.has(leaf_of(f->key))) {
      f->set(e, check_field_value(*f, in.at(leaf_of(f->key)), where, f->key));
      continue;
    }
    // A second spelling (field_spellings()): read as the field, never both.
    const FieldSpelling* sp = find_spelling_of(f->key);
    if (!sp || !in.has(leaf_of(sp->key))) continue;
    f->set(e, check_field_value(*f, in.at(leaf_of(sp->key)), where, sp->key));
  }
  // A field of another mode (pmf.sigma with shape "table") is refused, naming what the mode takes.
  for (const FieldSpec* f : fields)
    if (in.has(leaf_of(f->key)) && !f->is_present(e))
      throw FieldError(f->key, where, unused_field_detail(*f, e));
  for (const auto& g : children)
    if (in.has(g))
      read_field_group(in.at(g), where, group.empty() ? g : group + "." + g,
                       path.empty() ? g : path + "." + g, e);
  if (group.empty() && in.has(kDocKey) && !in.at(kDocKey).is_object())
    in.type_error(kDocKey, in.at(kDocKey), "an object {key: description} (it is ignored)");
}

namespace {

void set_nested(json& j, const std::string& key, json value) {
  json* at = &j;
  std::size_t from = 0;
  for (std::size_t dot = key.find('.'); dot != std::string::npos; dot = key.find('.', from)) {
    at = &(*at)[key.substr(from, dot - from)];
    from = dot + 1;
  }
  (*at)[key.substr(from)] = std::move(value);
}

}  // namespace

Experiment experiment_from_json(const nlohmann::json& j, const std::string& where) {
  Experiment e;
  read_field_group(j, where, "", "", e);
  return e;
}

nlohmann::json experiment_to_json(const Experiment& e) {
  json j = json::object();  // std::map keys: the order is fixed (sorted) whatever the insertion
  for (const auto& f : experiment_fields())
    if (f.is_input() && f.is_present(e)) set_nested(j, f.key, f.get(e));
  return j;
}

nlohmann::json experiment_held_json(const Experiment& e) {
  json j = json::object();
  for (const auto& f : experiment_fields())
    if (f.is_input() && f.is_present(e)) set_nested(j, f.key, f.held_value(e));
  return j;
}

nlohmann::json experiment_json_with_docs(const Experiment& e) {
  json j = experiment_to_json(e);
  j[kDocKey] = field_docs();
  return j;
}

std::string canonical_experiment_text(const Experiment& e) {
  return experiment_to_json(e).dump();
}

namespace {

//! The members of `j` that differ from `defaults` (recursing into objects both have).
nlohmann::json without_defaults(const nlohmann::json& j, const nlohmann::json& defaults) {
  nlohmann::json out = nlohmann::json::object();
  for (auto it = j.begin(); it != j.end(); ++it) {
    const auto d = defaults.find(it.key());
    if (d == defaults.end()) {
      out[it.key()] = *it;
    } else if (it->is_object() && d->is_object()) {
      nlohmann::json sub = without_defaults(*it, *d);
      if (!sub.empty()) out[it.key()] = std::move(sub);
    } else if (*it != *d) {
      out[it.key()] = *it;
    }
  }
  return out;
}

}  // namespace

nlohmann::json experiment_identity_json(const Experiment& e) {
  static const nlohmann::json defaults = experiment_to_json(Experiment{});
  nlohmann::json j = without_defaults(experiment_to_json(e), defaults);
  static const Experiment plain{};
  for (const FieldSpec& f : experiment_fields()) {
    if (!f.identity_omits_default || !f.is_present(e) || f.get(e) != f.get(plain)) continue;
    const auto dot = f.key.rfind('.');
    nlohmann::json* at = &j;
    if (dot != std::string::npos) {
      const auto group = j.find(f.key.substr(0, dot));  // one level (sampling.modes)
      if (group == j.end() || !group->is_object()) continue;
      at = &*group;
    }
    at->erase(f.key.substr(dot == std::string::npos ? 0 : dot + 1));
  }
  return j;
}

nlohmann::json unit_identity_json(const Experiment& e) {
  nlohmann::json j = experiment_identity_json(e);
  j.erase("samples");
  j.erase("D0");
  return j;
}

Experiment parse_experiment_text(const std::string& text, const std::string& where,
                                 const JsonLimits& limits) {
  const nlohmann::json j = parse_json_text(text, where, limits);
  try {
    return experiment_from_json(j, where);
  } catch (const FieldError& err) {
    throw with_line(err, text);
  }
}

}  // namespace platoon
