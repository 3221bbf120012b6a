#pragma once
//! What `platoon run` prints: the table of P, N and S per D0 and, under a target, each D0's line
//! (its n, why it stopped, its sequence or verdict); the reports also return what the result file
//! keeps of the target ("precision", "threshold").

#include <nlohmann/json_fwd.hpp>
#include <optional>
#include <string>
#include <vector>

#include "model/scenario.h"
#include "stats/tally.h"
#include "sweep/cache/job_assembly.h"
#include "sweep/spec/precision_spec.h"
#include "sweep/spec/threshold_spec.h"

namespace platoon::cli {

//! The run's table as text. `target`: n was chosen per D0 (the header says so and the cap, rather
//! than e.samples, which is only the cap; the rows' n follows), and P's interval is its confidence
//! sequence (blocks[j]: the block sums of D0 j), the one valid at that n.
std::string table_text(const Experiment& e, const std::vector<Tally>& tallies,
                       const std::optional<PrecisionSpec>& target,
                       const std::vector<std::vector<BlockSums>>& blocks);

//! Prints each D0's precision line (n, why it stopped, the target metric's sequence and the
//! fixed-n interval) from its block sums `blocks`; returns the result file's "precision".
nlohmann::json report_precision(const Experiment& e, const PrecisionSpec& target,
                                const std::vector<std::vector<BlockSums>>& blocks);

//! Prints each D0's threshold verdict from its block sums `blocks`; returns the result file's
//! "threshold".
nlohmann::json report_threshold(const Experiment& e, const ThresholdSpec& target,
                                const std::vector<std::vector<BlockSums>>& blocks);

}  // namespace platoon::cli
