#include "sweep/plan/job_stability.h"

#include "stability/string_stability_region.h"

namespace platoon {

JobStability job_stability(const Experiment& e) {
  JobStability out;
  const Scenario& s = e.scenario;
  if (s.coordination == Coordination::none) return out;
  out.applicable = true;
  const StabilityRegion region = admissible_region(s.r, s.ka, s.hw_s, s.tau0_s);
  const RegionMargins m = region_margins(region, s.kv, s.kp);
  out.region_nonempty = region.nonempty;
  out.lhs1 = m.lhs1;
  out.lhs2 = m.lhs2;
  out.inside = inside(region, s.kv, s.kp);
  return out;
}

nlohmann::json job_stability_to_json(const JobStability& st, const Experiment& e) {
  const Scenario& s = e.scenario;
  if (!st.applicable) return {{"gains_in_stability_region", nullptr}, {"coordination", "none"}};
  return {{"gains_in_stability_region", st.inside},
          {"region_nonempty", st.region_nonempty},
          {"lhs1", st.lhs1},
          {"lhs2", st.lhs2},
          {"r", s.r},
          {"ka", s.ka},
          {"kv", s.kv},
          {"kp", s.kp},
          {"hw", s.hw_s},
          {"tau0", s.tau0_s}};
}

}  // namespace platoon
