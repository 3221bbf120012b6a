#include "io/stability_json.h"

namespace platoon {

nlohmann::json region_to_json(const StabilityRegion& s) {
  nlohmann::json polygon = nlohmann::json::array();
  for (const auto& v : region_polygon(s)) polygon.push_back({v[0], v[1]});
  return {{"kta", s.kta}, {"htw_s", s.htw}, {"a1", s.a1},         {"b1", s.b1},
          {"a2", s.a2},   {"b2", s.b2},     {"nonempty", s.nonempty}, {"polygon", polygon}};
}

}  // namespace platoon
