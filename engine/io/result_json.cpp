#include "io/result_json.h"

#include <fmt/format.h>

#include "core/version.h"
#include "io/experiment_json.h"
#include "io/json_fields.h"
#include "io/metrics_json.h"
#include "io/tally_json.h"
#include "stats/metrics.h"

namespace platoon {

nlohmann::json result_to_json(const Experiment& e, const std::vector<Tally>& tallies,
                              const RunInfo& info) {
  if (tallies.size() != e.D0_mps2.size())
    throw std::invalid_argument(fmt::format("result_to_json: {} tallies for {} D0 values",
                                            tallies.size(), e.D0_mps2.size()));
  const std::int64_t quoted_n = hoeffding_samples(kHoeffdingQuotedEpsilon, 1 - kResultConfidence);
  nlohmann::json results = nlohmann::json::array();
  for (std::size_t j = 0; j < tallies.size(); ++j) {
    const Metrics m = summarize(tallies[j], kResultConfidence);
    results.push_back({{"D0", e.D0_mps2[j]},
                       {"metrics", metrics_to_json(m)},
                       {"severity_given_collision", estimate_to_json(m.severity_given_collision)},
                       {"hoeffding_epsilon", m.hoeffding_epsilon},
                       {"hoeffding_samples_eps_0.01", quoted_n},
                       {"tally", tally_to_json(tallies[j])}});
  }
  return {{"schema_version", kSchemaVersion},
          {"model_version", kModelVersion},
          {"provenance", provenance_to_json(info)},
          {"experiment", experiment_to_json(e)},
          {"semantics", semantics_name(e.scenario.options)},
          {"coordination", coordination_name(e.scenario.coordination)},
          {"confidence", kResultConfidence},
          {"results", results}};
}

RunResult result_from_json(const nlohmann::json& j, const std::string& where) {
  JsonObjectReader in(j, where, "");
  for (const char* key : {"schema_version", "model_version", "experiment", "results"})
    if (!in.has(key))
      throw FieldError(key, where, fmt::format("{} is missing: not a result document", key));
  const auto schema = json_integer(in.at("schema_version"), where, "schema_version", 0, 1 << 30);
  const auto model = json_integer(in.at("model_version"), where, "model_version", 0, 1 << 30);
  if (schema != kSchemaVersion)
    throw FieldError(
        "schema_version", where,
        fmt::format("schema_version = {}: this tool reads schema {}", schema, kSchemaVersion));
  if (model != kModelVersion)
    throw FieldError(
        "model_version", where,
        fmt::format("model_version = {}: made by another version of the model (this is {})", model,
                    kModelVersion));
  RunResult r;
  r.experiment = experiment_from_json(in.at("experiment"), where);
  const auto& results = in.at("results");
  if (!results.is_array()) in.type_error("results", results, "a list");
  if (results.size() != r.experiment.D0_mps2.size())
    throw FieldError("results", where,
                     fmt::format("results has {} entries for {} D0 values", results.size(),
                                 r.experiment.D0_mps2.size()));
  for (std::size_t k = 0; k < results.size(); ++k) {
    JsonObjectReader entry(results[k], where, fmt::format("results[{}]", k));
    if (!entry.has("tally") || !entry.has("D0"))
      throw FieldError(entry.field("tally"), where,
                       fmt::format("{} needs D0 and tally", entry.field("")));
    const double D0 = json_number(entry.at("D0"), where, entry.field("D0"));
    if (D0 != r.experiment.D0_mps2[k])
      throw FieldError(entry.field("D0"), where,
                       fmt::format("{} = {} but the experiment's D0[{}] = {}", entry.field("D0"),
                                   D0, k, r.experiment.D0_mps2[k]));
    Tally t = tally_from_json(entry.at("tally"), where);
    if (static_cast<int>(t.link_collisions.size()) != r.experiment.scenario.followers)
      throw FieldError(
          entry.field("tally"), where,
          fmt::format("{}.link_collisions has {} entries for {} followers", entry.field("tally"),
                      t.link_collisions.size(), r.experiment.scenario.followers));
    r.tallies.push_back(std::move(t));
  }
  return r;
}

}  // namespace platoon
