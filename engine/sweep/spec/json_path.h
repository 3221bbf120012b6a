#pragma once
//! Dotted paths into experiment JSON ("d", "pmf.sigma", "options.integrator"): how sweep axes name
//! the fields they vary.

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace platoon {

//! The value at a dotted path, or nullptr when a component is missing or not an object.
const nlohmann::json* find_path(const nlohmann::json& j, const std::string& path);

//! Sets the value at a dotted path, creating objects on the way (an existing non-object on the way
//! is replaced by an object).
void set_path(nlohmann::json& j, const std::string& path, nlohmann::json value);

//! Every path of a JSON object: its leaves and the objects above them ("pmf", "pmf.sigma", ...),
//! in the object's (sorted) key order.
std::vector<std::string> all_paths(const nlohmann::json& j);

//! Whether two dotted paths name the same value or one lies inside the other ("pmf" and
//! "pmf.sigma"; not "pmf.sigma" and "pmf.sigma2").
bool paths_overlap(const std::string& a, const std::string& b);

//! An object flattened to its leaves: {"pmf.sigma": 1.2, "d": 6.0, ...}; arrays stay values.
nlohmann::json flatten_leaves(const nlohmann::json& j);

}  // namespace platoon
