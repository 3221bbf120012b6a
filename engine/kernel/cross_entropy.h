#pragma once
//! The cross-entropy tuning of an importance-sampling proposal (docs/MODEL.md, "Rare events").
//!
//! Pilot rounds of `pilot_samples` platoons each, drawn on their own stream (Stream::pilot, index
//! = the round) from the current proposal q = alpha p + (1 - alpha) g, are scored by
//! score_platoons: per link l, the largest x_l - x_{l-1} over the steps (>= 0: the link collided;
//! below 0: minus the smallest gap); the event's score is the largest over its links. Multilevel:
//! each round's level is the (1 - rho) quantile of the scores, or, when that is not above the last
//! level (a discrete pmf ties scores), the smallest score above the last level; capped at 0. g_l
//! becomes the likelihood-ratio-weighted frequency of each support value among the samples at or
//! above the level, mixed 0.7 : 0.3 with the previous g_l. The rounds stop after the first round
//! whose level reached 0 (the event itself), or after pilot_rounds. The result depends only on the
//! scenario, D0 and the seed: every thread, process, rank and shard computes the same proposal,
//! whatever the number of threads a round's platoons are simulated on (each platoon's score and
//! weight are kept by its index, and the round's sums run over them in index order).
//!
//! sampling.modes = links (issue 34): a product-form proposal tuned for the event as a whole can
//! settle on one way the event happens and leave another (another follower's weak brake) hardly
//! sampled. With links, the pilot tunes, from the same rounds, the event-wide g above and one g
//! per link of the event (mode m: link m collides), the rounds drawn from their equal mixture and
//! weighted by the mixture's likelihood ratio; a mode stops when its level reaches 0 or can no
//! longer rise, and the others are waited for at most two rounds after the first reached the
//! event. The proposal is then the mixture of the event-wide g and of every link the pilot
//! reached, each with a share of its estimated P plus 10 % of the total spread evenly
//! (model/proposal.h: Proposal::mixture): it covers whatever the single proposal covers, and
//! each way of the event it found. Under either, a follower that collides in a pilot platoon
//! with no collision ahead of it but whose proposal stays within kUntiltedDistance (total
//! variation) of the pmf is named in a warning.
#include <atomic>
#include <cstdint>
#include <string>
#include <vector>

#include "model/scenario.h"

namespace platoon {

//! A follower whose proposal lies within this total-variation distance of the pmf is "hardly
//! tilted" (the untilted-follower warning).
inline constexpr double kUntiltedDistance = 0.1;

//! What the tuning did.
struct CrossEntropyResult {
  //! g, N rows of `count` (SamplingSpec::table's layout); for a mixture, shares.size()
  //! components of N rows each.
  std::vector<double> table;
  std::vector<double> shares;      //!< a mixture's shares (SamplingSpec::shares); empty: one
  std::vector<int> modes;  //!< modes = links: each component's link (0: the event as a whole)
  std::vector<double> levels;      //!< each round's level (the lowest mode's; 0 once reached)
  std::int64_t pilot_samples = 0;  //!< platoons simulated, all rounds
  bool reached = false;            //!< some round's level was the event (some mode's)
  std::vector<std::string> warnings;  //!< the untilted followers (file comment)
};

//! The pilot's per-link scores: platoon i (0 <= i < indices.size() / N) is sample i of the
//! scenario's crude draw (FollowerDraw(s, pmf, seed): lags, connectivity and classes; loss and
//! noise keyed by (seed, i)) with follower l's D_l = the value of index indices[i N + l - 1] of
//! its class's pmf. Its score of link l, at [i N + l - 1], is the largest x_l - x_{l-1} over
//! steps 1..K (>= 0: link l collided; below 0: minus its smallest gap). Simulated on the batch
//! kernel (kernel/batch_kernel.h: BatchKernel::keep_score, run with the indices), in double
//! whatever the scenario's precision, over the full horizon (no early exit), in chunks of
//! platoons on `threads` threads; each writes only its own scores, so no bit depends on the
//! threads. Throws Cancelled once `cancel` is set (the kernel polls it every few hundred steps).
std::vector<double> score_platoons(const Scenario& s, double D0_mps2, std::uint64_t seed,
                                   const std::vector<int>& indices, int threads = 1,
                                   const std::atomic<bool>* cancel = nullptr);
//! The same scores by the scalar reference (kernel/reference.h), one platoon at a time: the
//! oracle the kernel's scores are tested against. Throws Cancelled within one step of `cancel`.
std::vector<double> score_platoons_reference(const Scenario& s, double D0_mps2,
                                             std::uint64_t seed, const std::vector<int>& indices,
                                             int threads = 1,
                                             const std::atomic<bool>* cancel = nullptr);

//! Which scores a pilot ranks its platoons by: the kernel's (what every run uses) or the
//! reference's (the tests' oracle: the two proposals agree to rounding).
enum class PilotScorer { kernel, reference };

//! Tunes g for a scenario whose sampling is importance with a cross_entropy proposal, each
//! round's platoons on `threads` threads (0: all cores; the same result for any). Throws
//! Cancelled (kernel/simulate.h) once `cancel` is set.
CrossEntropyResult tune_cross_entropy(const Scenario& s, double D0_mps2, std::uint64_t seed,
                                      int threads = 1, const std::atomic<bool>* cancel = nullptr,
                                      PilotScorer scorer = PilotScorer::kernel);

//! The scenario with its cross_entropy proposal replaced by the tuned table (proposal = table,
//! pilot_samples_used set); any other scenario unchanged. `threads` and `cancel`: as
//! tune_cross_entropy; the tuning's warnings are appended to `warnings` when given.
Scenario tuned_scenario(const Scenario& s, double D0_mps2, std::uint64_t seed, int threads = 1,
                        const std::atomic<bool>* cancel = nullptr,
                        std::vector<std::string>* warnings = nullptr);

//! tuned_scenario of the experiment's scenario at each of its D0 values, in order; each
//! warning, prefixed with its D0, appended to `warnings` when given.
std::vector<Scenario> tuned_scenarios(const Experiment& e, int threads = 1,
                                      const std::atomic<bool>* cancel = nullptr,
                                      std::vector<std::string>* warnings = nullptr);

//! The scenario with the tuned table in place of its cross_entropy proposal (proposal = table,
//! pilot_samples_used = r.pilot_samples): tuned_scenario's result for the tuning r.
Scenario with_tuned_table(const Scenario& s, const CrossEntropyResult& r);

//! tuned_scenario, computed once per process for each (key, D0): `key` must name the scenario and
//! seed (a sweep's job id). Thread-safe.
Scenario tuned_scenario_cached(const std::string& key, const Scenario& s, double D0_mps2,
                               std::uint64_t seed, const std::atomic<bool>* cancel = nullptr);

}  // namespace platoon
