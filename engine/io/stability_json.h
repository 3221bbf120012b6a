#pragma once
//! JSON of the string-stability region (stability/string_stability_region.h), for `platoon
//! stability --json` and the paper_fig4 sweep's summary.

#include <nlohmann/json.hpp>

#include "stability/string_stability_region.h"

namespace platoon {

//! {kta, htw_s, a1, b1, a2, b2, nonempty, polygon: [[kv, kp], ...]}.
nlohmann::json region_to_json(const StabilityRegion& region);

}  // namespace platoon
