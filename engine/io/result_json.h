#pragma once
//! The result document of one experiment (issue 2, item 8): schema version, provenance, the full
//! experiment echoed with its semantics, and per D0 the metrics with their statistics and the
//! lossless tally, so that results of disjoint sample ranges can be merged.

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "io/provenance.h"
#include "model/scenario.h"
#include "stats/tally.h"

namespace platoon {

//! The epsilon and confidence the document quotes a Hoeffding sample count for.
inline constexpr double kHoeffdingQuotedEpsilon = 0.01;
inline constexpr double kResultConfidence = 0.95;

//! {"schema_version", "model_version", "provenance", "experiment", "semantics", "coordination",
//!  "confidence", "results": [{"D0", "metrics", "severity_given_collision", "hoeffding_epsilon",
//!  "hoeffding_samples_eps_0.01", "tally"}]}; tallies[j] belongs to e.D0_mps2[j].
nlohmann::json result_to_json(const Experiment& e, const std::vector<Tally>& tallies,
                              const RunInfo& info);

//! What a result document holds that can be computed on: the experiment and its tallies.
struct RunResult {
  Experiment experiment;
  std::vector<Tally> tallies;  //!< one per D0, in the experiment's order
};

//! Reads a result document back; throws ValidationError naming `where` if it is damaged, was made
//! under another schema or model version, or its tallies do not match its experiment.
RunResult result_from_json(const nlohmann::json& j, const std::string& where);

}  // namespace platoon
