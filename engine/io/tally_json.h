#pragma once
//! Lossless JSON of a Tally, for caches, shards and merges: integers as JSON integers, the exact
//! sums as their decimal text (ExactSum::to_string), so tally_from_json(tally_to_json(t)) == t.

#include <nlohmann/json.hpp>
#include <string>

#include "stats/tally.h"

namespace platoon {

//! {"samples", "collided", "collisions", "collisions_sq", "severity", "severity_sq",
//! "link_collisions", "collision_time_s", "impact_speed_mps"} (the last two histograms).
//! A tally that keeps its weighted sums (Tally::weighted) has them under "weighted" too; one that
//! does not (crude sampling of any collision) is written as before.
nlohmann::json tally_to_json(const Tally& t);
//! The weighted sums: WideSum texts, the event, its count, the largest weights, the proposal.
nlohmann::json weighted_tally_to_json(const WeightedTally& w);
//! Reads weighted_tally_to_json's form for a platoon of `links` followers (FieldError on
//! anything missing or malformed).
WeightedTally weighted_tally_from_json(const nlohmann::json& j, const std::string& where,
                                       std::size_t links);
//! {"width", "origin", "count", "min", "max", "bins": [[bin, count], ...]}, bins ascending.
nlohmann::json histogram_to_json(const Histogram& h);
//! Reads a histogram back (FieldError under `path` on anything inconsistent).
Histogram histogram_from_json(const nlohmann::json& j, const std::string& where,
                              const std::string& path);
//! Reads a tally back; throws ValidationError naming `where` and the field on anything missing,
//! mistyped or inconsistent (a damaged cache file must never pass as a result).
Tally tally_from_json(const nlohmann::json& j, const std::string& where);

}  // namespace platoon
