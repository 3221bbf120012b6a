#pragma once
//! The cross-entropy tuning of an importance-sampling proposal (docs/MODEL.md, "Rare events").
//!
//! Pilot rounds of `pilot_samples` platoons each, drawn on their own stream (Stream::pilot, index
//! = the round) from the current proposal q = alpha p + (1 - alpha) g, are simulated by the scalar
//! reference with the score s = the largest value, over the steps and the links of the event, of
//! x_l - x_{l-1} (>= 0: the link collided; below 0: minus the smallest gap). Multilevel: each
//! round's level is the (1 - rho) quantile of the scores, or, when that is not above the last
//! level (a discrete pmf ties scores), the smallest score above the last level; capped at 0. g_l
//! becomes the likelihood-ratio-weighted frequency of each support value among the samples at or
//! above the level, mixed 0.7 : 0.3 with the previous g_l. The rounds stop after the first round
//! whose level reached 0 (the event itself), or after pilot_rounds. The result depends only on the
//! scenario, D0 and the seed: every thread, process, rank and shard computes the same proposal,
//! whatever the number of threads a round's platoons are simulated on (each platoon's score and
//! weight are kept by its index, and the round's sums run over them in index order).

#include <atomic>
#include <cstdint>
#include <string>
#include <vector>

#include "model/scenario.h"

namespace platoon {

//! What the tuning did.
struct CrossEntropyResult {
  std::vector<double> table;       //!< g, N rows of `count` (SamplingSpec::table's layout)
  std::vector<double> levels;      //!< each round's level (0 once the event was reached)
  std::int64_t pilot_samples = 0;  //!< platoons simulated, all rounds
  bool reached = false;            //!< some round's level was the event
};

//! Tunes g for a scenario whose sampling is importance with a cross_entropy proposal, each
//! round's platoons on `threads` threads (0: all cores; the same result for any). Throws
//! Cancelled (kernel/simulate.h) once `cancel` is set.
CrossEntropyResult tune_cross_entropy(const Scenario& s, double D0_mps2, std::uint64_t seed,
                                      int threads = 1, const std::atomic<bool>* cancel = nullptr);

//! The scenario with its cross_entropy proposal replaced by the tuned table (proposal = table,
//! pilot_samples_used set); any other scenario unchanged. `threads` and `cancel`: as
//! tune_cross_entropy.
Scenario tuned_scenario(const Scenario& s, double D0_mps2, std::uint64_t seed, int threads = 1,
                        const std::atomic<bool>* cancel = nullptr);

//! tuned_scenario of the experiment's scenario at each of its D0 values, in order.
std::vector<Scenario> tuned_scenarios(const Experiment& e, int threads = 1,
                                      const std::atomic<bool>* cancel = nullptr);

//! The scenario with the tuned table in place of its cross_entropy proposal (proposal = table,
//! pilot_samples_used = r.pilot_samples): tuned_scenario's result for the tuning r.
Scenario with_tuned_table(const Scenario& s, const CrossEntropyResult& r);

//! tuned_scenario, computed once per process for each (key, D0): `key` must name the scenario and
//! seed (a sweep's job id). Thread-safe.
Scenario tuned_scenario_cached(const std::string& key, const Scenario& s, double D0_mps2,
                               std::uint64_t seed);

}  // namespace platoon
