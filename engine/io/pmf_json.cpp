#include "io/pmf_json.h"

#include "io/experiment_json.h"
#include "model/scenario.h"

namespace platoon {

PmfSpec pmf_from_json(const nlohmann::json& j, const std::string& where, const std::string& path,
                      const PmfSpec& base) {
  Experiment e;
  e.scenario.decel = base;
  read_field_group(j, where, "pmf", path, e);
  return e.scenario.decel;
}

nlohmann::json pmf_to_json(const PmfSpec& p) {
  Experiment e;
  e.scenario.decel = p;
  return experiment_to_json(e).at("pmf");
}

}  // namespace platoon
