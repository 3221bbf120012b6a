#pragma once
//! Whether a job's gains lie inside the string-stability region for its r (docs/MODEL.md, Fig. 4):
//! the sweeps run such points anyway (the region is a sufficient condition) but say so per job.

#include <nlohmann/json.hpp>
#include <optional>

#include "model/scenario.h"

namespace platoon {

struct JobStability {
  bool applicable = false;  //!< false without coordination (no controller, no region)
  bool inside = false;      //!< gains_in_stability_region
  bool region_nonempty = false;
  double lhs1 = 0;  //!< ktv / a1 + ktp / b1, must be <= 1
  double lhs2 = 0;  //!< ktv / a2 + ktp / b2, must be >= 1
};

//! The region check of one experiment's scenario (r, ka, kv, kp, hw, tau0).
JobStability job_stability(const Experiment& e);

//! {"gains_in_stability_region": bool | null, "region_nonempty", "lhs1", "lhs2", "r", "ka", "kv",
//!  "kp", "hw", "tau0"}; null and no margins without coordination.
nlohmann::json job_stability_to_json(const JobStability& s, const Experiment& e);

}  // namespace platoon
