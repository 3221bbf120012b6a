#pragma once
//! JSON adapters of the deceleration distribution (core/pmf.h's PmfSpec):
//! {"shape": "normal", "lower", "upper", "count", "mean", "sigma"} | {"shape": "uniform", "lower",
//! "upper", "count"} | {"shape": "table", "values", "probabilities"}. Missing keys keep the
//! defaults. The fields are the registry's "pmf.*" entries (io/field_registry.h); these functions
//! live in experiment_json.cpp, which reads and writes every group of fields the same way.

#include <nlohmann/json.hpp>
#include <string>

#include "core/pmf.h"

namespace platoon {

//! Reads a pmf over `base` (whose values missing keys keep); `path` names the object in errors
//! ("pmf"); fields are named "pmf.<key>". A key the shape does not use (e.g. "sigma" with
//! "table") is an error.
PmfSpec pmf_from_json(const nlohmann::json& j, const std::string& where,
                      const std::string& path = "pmf", const PmfSpec& base = {});

}  // namespace platoon
