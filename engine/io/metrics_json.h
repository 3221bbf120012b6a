#pragma once
//! JSON of the metrics of one grid point (stats/metrics.h), for result documents.

#include <nlohmann/json.hpp>

#include "stats/metrics.h"

namespace platoon {

//! {"mean", "se", "lo", "hi"}.
nlohmann::json estimate_to_json(const Estimate& e);
//! {"samples", "colliding_samples", "p_collision", "expected_collisions", "severity",
//!  "severity_given_collision", "hoeffding_epsilon"}, the estimates as estimate_to_json.
nlohmann::json metrics_to_json(const Metrics& m);

}  // namespace platoon
