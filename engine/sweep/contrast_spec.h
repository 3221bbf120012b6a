#pragma once
//! Paired contrasts as a sweep file names them (docs/SWEEPS.md, "Paired contrasts"):
//!
//!   "contrasts": [{"name": "plus_d2_vs_cacc_d6",
//!                  "a": {"r": 2, "d": 2}, "b": {"r": 1, "d": 6},
//!                  "margin": {"p_collision": 0.05, "expected_collisions": 0.25, "severity": 0.5},
//!                  "confidence": 0.95}]
//!
//! a and b select one job each by field values (dotted paths, as axes name them); each D0 is then
//! compared on the samples both share (contrast.h). The margins (any subset) are the equivalence
//! margins of the two one-sided tests, in the metric's unit.

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

namespace platoon {

//! Equivalence margins, each > 0 when given.
struct ContrastMargins {
  std::optional<double> p_collision;          //!< of P_A - P_B (probability)
  std::optional<double> expected_collisions;  //!< of N_A - N_B (collisions per sample)
  std::optional<double> severity;             //!< of S_A - S_B (m/s)
};

struct ContrastSpec {
  std::string name;     //!< letters, digits, '_', '-', '.'; names figures/contrast_<name>
  nlohmann::json a, b;  //!< {field path: value}, non-empty objects
  ContrastMargins margin;
  double confidence = 0.95;  //!< of the two-sided intervals; the TOST runs at 1 - 2 (1 - it)
  std::string origin;        //!< "contrasts[0]", for messages
};

//! Reads a sweep's "contrasts" list; every field of a and b must be one of `known_paths` (the
//! experiment's dotted paths); throws FieldError naming "contrasts[k].<key>" and `where`.
std::vector<ContrastSpec> contrasts_from_json(const nlohmann::json& list, const std::string& where,
                                              const std::vector<std::string>& known_paths);

//! The contrast as JSON (summary.json).
nlohmann::json contrast_to_json(const ContrastSpec& c);

}  // namespace platoon
