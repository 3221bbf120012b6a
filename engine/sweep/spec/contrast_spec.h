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
//! margins of the two one-sided tests, in the metric's unit. Optional keys:
//!
//!   "non_inferiority": {"margin": {"p_collision": 0.01}, "better": "lower"},
//!   "holm": "d0"
//!
//! non_inferiority asks, per metric with a margin, the one-sided question "is A no worse than B
//! by more than the margin?": with "better": "lower" (the default: P, N and S are harms) the
//! test of H0: A - B >= margin, with "higher" of H0: A - B <= -margin. holm names the family
//! over which the p-values are Holm-adjusted: "d0" (the default: this contrast's D0) or "sweep"
//! (every D0 of every contrast of the sweep that says "sweep").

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

//! Which direction of A - B is better, for a non-inferiority test.
enum class Better { lower, higher };

//! "lower" or "higher".
const char* better_name(Better b);

//! The family a contrast's p-values are Holm-adjusted over.
enum class HolmFamily { d0, sweep };

//! "d0" or "sweep".
const char* holm_family_name(HolmFamily f);

//! One-sided non-inferiority margins (each > 0 when given) and the better direction.
struct NonInferiority {
  ContrastMargins margin;
  Better better = Better::lower;
};

struct ContrastSpec {
  std::string name;     //!< letters, digits, '_', '-', '.'; names figures/contrast_<name>
  nlohmann::json a, b;  //!< {field path: value}, non-empty objects
  ContrastMargins margin;
  NonInferiority non_inferiority;
  HolmFamily holm = HolmFamily::d0;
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
