#pragma once
//! What a sweep ran with besides its axes, as its page and its figures' footnotes say it (issue
//! 35): every field whose value differs from its default in some job, with its unit and column, its
//! value where every job has the same one and the values the jobs take where they differ; then the
//! fields the sweep file writes in a spelling the jobs do not keep (comms.mean_loss and
//! comms.burst, turned into comms.p_gb and comms.p_bg), as written. Driven by the registry
//! (io/field_registry.h): a new field appears here when a sweep sets it. n, the seed and D0 are
//! left out (every page and footnote states them).

#include <nlohmann/json.hpp>

#include "sweep/plan/sweep_plan.h"

namespace platoon {

//! At most this many distinct values are listed for a field that varies (then "values_count").
inline constexpr std::size_t kSetupValuesListed = 50;

//! [{"field", "column", "unit", "help", "varies", "value" | "values" (+ "values_count"),
//!   "written"}] in the registry's order (file comment).
nlohmann::json sweep_setup_json(const SweepPlan& plan);

}  // namespace platoon
