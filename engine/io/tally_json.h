#pragma once
//! Lossless JSON of a Tally, for caches, shards and merges: integers as JSON integers, the exact
//! sums as their decimal text (ExactSum::to_string), so tally_from_json(tally_to_json(t)) == t.

#include <nlohmann/json.hpp>
#include <string>

#include "stats/tally.h"

namespace platoon {

//! {"samples", "collided", "collisions", "collisions_sq", "severity", "severity_sq",
//! "link_collisions"}.
nlohmann::json tally_to_json(const Tally& t);
//! Reads a tally back; throws ValidationError naming `where` and the field on anything missing,
//! mistyped or inconsistent (a damaged cache file must never pass as a result).
Tally tally_from_json(const nlohmann::json& j, const std::string& where);

}  // namespace platoon
