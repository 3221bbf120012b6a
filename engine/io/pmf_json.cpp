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

}  // namespace platoon
