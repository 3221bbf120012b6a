#pragma once
//! Which anytime-valid confidence sequence a point's P comes from, read off its blocks' sums
//! (job_assembly.h BlockSums): the same rule for precision targets, threshold targets and the
//! probes of a search, so that all three decide a weighted point alike.
//!  - beta-binomial: crude Monte Carlo, bernoulli_cs (Robbins' beta-binomial mixture,
//!    stats/confidence_sequence.h): exact, valid at every n for any sample size.
//!  - asymptotic-weighted: importance sampling, weighted_probability_cs (stats/asymptotic_cs.h,
//!    Waudby-Smith et al.'s Gaussian-mixture asymptotic CS on X = w I): asymptotically
//!    anytime-valid only, clipped to [0, 1], and [0, 1] (no claim) while the event's effective
//!    sample size is below kMinEffectiveSamples. Its rho is tuned at weighted_tuned_n, a rule
//!    fixed by the target before any sample.

#include <cstdint>
#include <vector>

#include "stats/interval.h"
#include "sweep/cache/job_assembly.h"

namespace platoon {

enum class PSequence { beta_binomial, asymptotic_weighted };

//! "beta-binomial" or "asymptotic-weighted": how tables and JSON name the sequence.
const char* p_sequence_name(PSequence s);

//! asymptotic_weighted when any block holds importance-weighted samples, else beta_binomial.
PSequence p_sequence_of(const std::vector<BlockSums>& blocks);

//! The intrinsic time the weighted sequence is tuned at for a target capped at `max_samples`:
//! kBlockSamples (max_samples / kBlockSamples)^(1/4), fixed before any sample. The n a weighted
//! target stops at depends on the proposal's relative variance, unknown in advance: anywhere
//! from the first decision (one block) to the cap. A mixture tuned at t* widens the interval at
//! n, against one tuned at n, by a factor that grows fast for n < t* (1.27 at n = t* / 10 at
//! 95%) and slowly for n > t* (1.07 at n = 10 t*); the fourth root keeps the worst factor over
//! [kBlockSamples, max_samples] near its minimax: 1.15 for a cap of 1e5, 1.22 for 1e6, 1.33 for
//! 1e7 (at 95%).
double weighted_tuned_n(std::int64_t max_samples);

//! The weighted sums of `blocks`, merged exactly in sample order; named as WeightedTally names
//! them (BlockSums::each_weighted_sum reads both alike).
struct WeightedSums {
  std::int64_t samples = 0, event_samples = 0;
  WideSum event, event_sq, collisions, collisions_sq, severity, severity_sq;
};
WeightedSums weighted_sums(const std::vector<BlockSums>& blocks);

//! weighted_probability_cs of the blocks' sum w I at `confidence`, tuned at
//! weighted_tuned_n(max_samples).
Interval weighted_p_cs(const WeightedSums& s, double confidence, std::int64_t max_samples);

}  // namespace platoon
