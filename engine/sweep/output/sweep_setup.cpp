#include "sweep/output/sweep_setup.h"

#include <algorithm>

#include "io/field_registry.h"
#include "sweep/spec/json_path.h"

namespace platoon {

namespace {

bool left_out(const std::string& key) {
  return key == "D0" || key == "samples" || key == "seed";
}

//! The distinct values, in the order of the jobs.
void add_distinct(std::vector<nlohmann::json>& values, const nlohmann::json& v) {
  if (std::find(values.begin(), values.end(), v) == values.end()) values.push_back(v);
}

nlohmann::json entry(const FieldSpec& f, const std::vector<nlohmann::json>& values, bool written) {
  nlohmann::json e = {{"field", f.key}, {"column", f.column},          {"unit", f.unit},
                      {"help", f.help}, {"varies", values.size() > 1}, {"written", written}};
  if (values.size() == 1) {
    e["value"] = values.front();
  } else {
    nlohmann::json list = nlohmann::json::array();
    for (std::size_t k = 0; k < values.size() && k < kSetupValuesListed; ++k)
      list.push_back(values[k]);
    e["values"] = list;
    e["values_count"] = values.size();
  }
  return e;
}

}  // namespace

nlohmann::json sweep_setup_json(const SweepPlan& plan) {
  nlohmann::json out = nlohmann::json::array();
  const Experiment defaults;
  std::vector<std::string> listed;
  for (const FieldSpec& f : experiment_fields()) {
    if (!f.is_input() || !f.get || left_out(f.key)) continue;
    const bool default_present = f.is_present(defaults);
    const nlohmann::json def = default_present ? f.get(defaults) : nlohmann::json(nullptr);
    std::vector<nlohmann::json> values;
    bool differs = false;
    for (const SweepJob& job : plan.jobs) {
      const bool present = f.is_present(job.experiment);
      const nlohmann::json v = present ? f.get(job.experiment) : nlohmann::json(nullptr);
      if (present != default_present || v != def) differs = true;
      if (present) add_distinct(values, v);
    }
    if (!differs || values.empty()) continue;
    out.push_back(entry(f, values, false));
    listed.push_back(f.key);
  }
  // Spellings the jobs do not keep, as the file writes them (the base, then the axes' values).
  const nlohmann::json& source = plan.spec.source;
  std::vector<std::pair<std::string, std::vector<nlohmann::json>>> written;
  const auto add_written = [&](const std::string& key, const nlohmann::json& v) {
    const FieldSpec* f = find_field(key);
    if (!f || !f->is_input() || left_out(f->key) ||
        std::find(listed.begin(), listed.end(), f->key) != listed.end())
      return;
    if (std::any_of(plan.jobs.begin(), plan.jobs.end(),
                    [&](const SweepJob& j) { return f->is_present(j.experiment); }))
      return;  // kept: listed above when it differs from its default
    auto it = std::find_if(written.begin(), written.end(),
                           [&](const auto& w) { return w.first == f->key; });
    if (it == written.end()) it = written.insert(written.end(), {f->key, {}});
    add_distinct(it->second, v);
  };
  if (source.is_object() && source.contains("base") && source["base"].is_object()) {
    const nlohmann::json leaves = flatten_leaves(source["base"]);  // a local: items() of a
    for (const auto& [k, v] : leaves.items()) add_written(k, v);   // temporary would dangle
  }
  for (const SweepAxis& axis : plan.spec.axes)
    for (std::size_t i = 0; i < axis.fields.size(); ++i)
      for (const auto& point : axis.values) add_written(axis.fields[i], point.at(i));
  for (const auto& [key, values] : written) out.push_back(entry(*find_field(key), values, true));
  return out;
}

}  // namespace platoon
