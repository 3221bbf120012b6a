#pragma once
//! Stable ids of cache units, shown as the job id in tables: a 64-bit FNV-1a hash, written as 16
//! hex digits, of "platoon-unit", the cache layout version (cache_layout.h), the model version and
//! the unit's identity JSON (io/experiment_json.h, unit_identity_json: the experiment without its
//! defaults, its sample count and its D0 list). So an id does not change when n or the D0 list
//! changes, nor when a field is added later with a default; tests/sweep/plan/job_ids_test.cpp pins
//! the ids of the paper's sweeps. Every block file also echoes the unit's identity, so a (most
//! unlikely) collision is caught when a block is read back, never taken as a result.

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>

#include "model/scenario.h"

namespace platoon {

//! FNV-1a, 64 bits (offset basis 0xcbf29ce484222325, prime 0x100000001b3).
std::uint64_t fnv1a_64(std::string_view bytes);

//! 16 lower-case hex digits, most significant first.
std::string hex64(std::uint64_t x);

//! A copy of `j` with every -0.0 replaced by 0.0 (recursively): they are the same value to the
//! model, so they must be the same unit.
nlohmann::json without_negative_zeros(const nlohmann::json& j);

//! The text a unit id hashes: "platoon-unit", layout and model versions, then the identity JSON
//! (unit_identity_json, negative zeros made positive) as compact text.
std::string unit_identity_text(const Experiment& e);

//! hex64(fnv1a_64(unit_identity_text(e))): the unit's cache key and the job id of tables.
std::string unit_id(const Experiment& e);

}  // namespace platoon
