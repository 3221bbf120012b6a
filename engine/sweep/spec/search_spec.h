#pragma once
//! A sweep's design searches, as its "search" key states them (docs/SWEEPS.md): per combination of
//! the sweep's axes and per D0, the smallest (or largest) value of one field on a grid that meets
//! a threshold target, by bisection (grid_search.h) with common random numbers. One search, or a
//! list of them:
//!
//!   "search": {"field": "d", "values": [2, 3, 4, 6, 8, 12], "want": "smallest",
//!              "threshold": {"at_most": 0.01, "confidence": 0.95, "max_samples": 20000}}
//!
//! "want" is optional (smallest); "threshold" is optional when the sweep has its own "threshold"
//! (then that target is every search's); "name" (optional) labels the search in tables and
//! figures. The field must be a number of the experiment that no axis or group varies, not D0;
//! the grid strictly increasing. max_samples must be a whole number of blocks: the probes of
//! several targets share blocks (threshold_stop).

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "sweep/spec/threshold_spec.h"

namespace platoon {

//! Which end of the grid a search wants.
enum class SearchWant { smallest, largest };

//! "smallest" or "largest".
const char* search_want_name(SearchWant w);

//! One design search of a sweep.
struct SearchSpec {
  std::string name;          //!< "smallest d with P <= 0.01" unless the file names it
  std::string field;         //!< a dotted path into the experiment ("d", "hw", "comms.beacon")
  std::vector<double> grid;  //!< strictly increasing
  SearchWant want = SearchWant::smallest;
  ThresholdSpec threshold;  //!< the search's target (probes run at probe_target of it)
  std::string origin;       //!< "search" or "search[1]", for messages
};

//! Reads the "search" value (an object or a non-empty list of them); `sweep_threshold` is the
//! sweep's "threshold", the default target. Throws FieldError naming "search[k].<key>" and
//! `where`. The field is checked against the experiment by check_search_field.
std::vector<SearchSpec> searches_from_json(const nlohmann::json& j, const std::string& where,
                                           const std::optional<ThresholdSpec>& sweep_threshold);

//! Checks a search's field against the canonical base experiment `base`: a number there, not D0,
//! not "samples" or "seed". Throws FieldError naming search[k].field.
void check_search_field(const SearchSpec& s, const nlohmann::json& base, const std::string& where);
//! The same check of a field given as `key` (a sweep's "search[k].field", run's "--search"), so
//! that both spellings of a search accept the same fields.
void check_search_field(const std::string& field, const nlohmann::json& base,
                        const std::string& where, const std::string& key);

//! The search as JSON: name, field, grid, want, threshold.
nlohmann::json search_to_json(const SearchSpec& s);

}  // namespace platoon
