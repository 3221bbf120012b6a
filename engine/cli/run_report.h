#pragma once
//! What `platoon run` prints: the table of P, N and S per D0 and, under a target, each D0's line
//! (its n, why it stopped, its sequence or verdict); the reports also return what the result file
//! keeps of the target ("precision", "threshold").

#include <nlohmann/json_fwd.hpp>
#include <optional>
#include <string>
#include <vector>

#include "model/scenario.h"
#include "stats/interval.h"
#include "stats/metrics.h"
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

//! P as the table prints it, with `interval` (its interval or sequence): fixed-point with four
//! decimals from 1e-3 up; below 1e-3 (0 included), whatever the sampling method, in scientific
//! notation with its relative standard error (issue 34), so that a rare P never reads 0.0000.
//! An exact enumeration's P is marked exact.
std::string probability_text(const Metrics& m, const Interval& interval);

//! The cross-entropy pilot platoons behind the tallies (one pilot per D0), for the cost lines.
std::int64_t pilot_platoons(const std::vector<Tally>& tallies);

//! Prints each D0's precision line (n, why it stopped, the target metric's sequence and the
//! fixed-n interval) from its block sums `blocks`; returns the result file's "precision". The
//! cost line counts `pilot` pilot platoons beside the samples.
nlohmann::json report_precision(const Experiment& e, const PrecisionSpec& target,
                                const std::vector<std::vector<BlockSums>>& blocks,
                                std::int64_t pilot = 0);

//! Prints each D0's threshold verdict from its block sums `blocks`; returns the result file's
//! "threshold". The cost line counts `pilot` pilot platoons beside the samples.
nlohmann::json report_threshold(const Experiment& e, const ThresholdSpec& target,
                                const std::vector<std::vector<BlockSums>>& blocks,
                                std::int64_t pilot = 0);

//! "N samples in all" with, when there were any, "+ M cross-entropy pilot platoons = T
//! platoons": the cost lines' one wording.
std::string samples_in_all(std::int64_t samples, std::int64_t pilot);

}  // namespace platoon::cli
