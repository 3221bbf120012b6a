#include "sweep/run/precision_target.h"

#include <algorithm>
#include <cmath>

#include "core/pmf.h"
#include "stats/asymptotic_cs.h"
#include "stats/confidence_sequence.h"
#include "stats/metrics.h"
#include "sweep/run/block_step.h"
#include "sweep/run/threshold_target.h"

namespace platoon {

Interval metric_value_range(PrecisionMetric metric, const Experiment& e, double D0_mps2) {
  switch (metric) {
    case PrecisionMetric::p_collision:
      return {0.0, 1.0};
    case PrecisionMetric::expected_collisions:
      return {0.0, static_cast<double>(std::max(1, e.scenario.followers))};
    case PrecisionMetric::severity: {
      double dmax = D0_mps2;
      const Pmf pmf(e.scenario.decel);  // a named object: values() of a temporary would dangle
      for (const double x : pmf.values()) dmax = std::max(dmax, x);
      const double vb = e.scenario.v0_mps + dmax * e.scenario.T_s;
      return {-2 * vb, 2 * vb};
    }
  }
  return {0.0, 1.0};
}

std::string PrecisionPoint::stopped_by() const {
  if (reached) return "halfwidth";
  if (capped) return "max_samples";
  return "";
}

double precision_tuned_n(const PrecisionSpec& target) {
  if (target.relative) return 0;  // the n it stops at depends on P itself: Jeffreys
  const double z = normal_quantile_two_sided(target.confidence);
  return kPrecisionTuning * z * z / (4 * target.halfwidth * target.halfwidth);
}

std::int64_t wilson_worst_case_n(double halfwidth, double confidence) {
  const double z = normal_quantile_two_sided(confidence);
  return static_cast<std::int64_t>(std::ceil(z * z / (4 * halfwidth * halfwidth)));
}

namespace {

//! metric_sequences of importance-weighted blocks (p_sequence.h): P from weighted_p_cs; N and S
//! from asymptotic_cs on w N(j) and w severity(j), tuned alike and clipped to their value
//! ranges; each claims nothing (its whole range) while P's does (too few effective events);
//! S given a collision claims nothing (the weighted count of colliding samples is not kept).
MetricSequences weighted_sequences(const PrecisionSpec& target, const Experiment& e, double D0_mps2,
                                   const std::vector<BlockSums>& blocks) {
  const WeightedSums w = weighted_sums(blocks);
  const Interval n_range = metric_value_range(PrecisionMetric::expected_collisions, e, D0_mps2);
  const Interval s_range = metric_value_range(PrecisionMetric::severity, e, D0_mps2);
  MetricSequences out;
  out.p_collision = weighted_p_cs(w, target.confidence, target.max_samples);
  out.expected_collisions = n_range;
  out.severity = out.severity_given_collision = s_range;
  if (out.p_collision.lo == 0 && out.p_collision.hi == 1) return out;  // no claim yet
  const double tuned_n = weighted_tuned_n(target.max_samples);
  const auto clipped = [&](const WideSum& sum, const WideSum& sum_sq, const Interval& range) {
    const Interval cs =
        asymptotic_cs(w.samples, sum.value(), sum_sq.value(), target.confidence, tuned_n);
    return Interval{std::clamp(cs.lo, range.lo, range.hi), std::clamp(cs.hi, range.lo, range.hi)};
  };
  out.expected_collisions = clipped(w.collisions, w.collisions_sq, n_range);
  out.severity = clipped(w.severity, w.severity_sq, s_range);
  return out;
}

//! The normal (fixed-n) interval of the weighted P: mean +- z se, clipped to [0, 1].
Interval weighted_fixed_p(const WeightedSums& w, double confidence) {
  if (w.samples == 0) return {0, 1};
  const double n = static_cast<double>(w.samples), mean = w.event.value() / n;
  const double var = std::max(0.0, w.event_sq.value() / n - mean * mean);
  const double h = normal_quantile_two_sided(confidence) * std::sqrt(var / n);
  return {std::max(0.0, mean - h), std::min(1.0, mean + h)};
}

}  // namespace

MetricSequences metric_sequences(const PrecisionSpec& target, const Experiment& e, double D0_mps2,
                                 const std::vector<BlockSums>& blocks) {
  if (p_sequence_of(blocks) == PSequence::asymptotic_weighted)
    return weighted_sequences(target, e, D0_mps2, blocks);
  const Interval n_range = metric_value_range(PrecisionMetric::expected_collisions, e, D0_mps2);
  const Interval s_range = metric_value_range(PrecisionMetric::severity, e, D0_mps2);
  BoundedMeanCs n_seq(n_range.lo, n_range.hi), s_seq(s_range.lo, s_range.hi),
      given_seq(s_range.lo, s_range.hi);
  for (const BlockSums& b : blocks) {
    n_seq.add_block(b.samples, static_cast<double>(b.collisions),
                    static_cast<double>(b.collisions_sq));
    s_seq.add_block(b.samples, b.severity.value(), b.severity_sq.value());
    given_seq.add_block(b.collided, b.severity.value(), b.severity_sq.value());
  }
  const double tuned_n =
      target.metric == PrecisionMetric::p_collision ? precision_tuned_n(target) : 0.0;
  MetricSequences out;
  const BlockSums total = sum_blocks(blocks);
  out.p_collision = bernoulli_cs(total.p_successes(), total.samples, target.confidence, tuned_n);
  out.expected_collisions = n_seq.interval(target.confidence);
  out.severity = s_seq.interval(target.confidence);
  out.severity_given_collision = given_seq.interval(target.confidence);
  return out;
}

PrecisionPoint precision_point(const PrecisionSpec& target, const Experiment& e, double D0_mps2,
                               const std::vector<BlockSums>& blocks) {
  PrecisionPoint out;
  const BlockSums total = sum_blocks(blocks);
  Tally counts(e.scenario.followers);
  add_count_sums(counts, total);
  out.samples = total.samples;
  out.sequence = p_sequence_of(blocks);
  const Metrics m = summarize(counts, target.confidence);  // N and S; P is the event's, below
  const MetricSequences seq = metric_sequences(target, e, D0_mps2, blocks);
  double estimate = 0;  // the target metric's point estimate, for a relative target
  switch (target.metric) {
    case PrecisionMetric::p_collision: {
      out.cs = seq.p_collision;
      const Estimate p = wilson(total.p_successes(), total.samples, target.confidence);
      out.fixed = {p.lo, p.hi};
      estimate = p.mean;
      if (out.sequence == PSequence::asymptotic_weighted) {
        const WeightedSums w = weighted_sums(blocks);
        out.fixed = weighted_fixed_p(w, target.confidence);
        estimate = w.samples > 0 ? w.event.value() / static_cast<double>(w.samples) : 0;
      }
      break;
    }
    case PrecisionMetric::expected_collisions:
      out.cs = seq.expected_collisions;
      out.fixed = {m.expected_collisions.lo, m.expected_collisions.hi};
      estimate = m.expected_collisions.mean;
      break;
    case PrecisionMetric::severity:
      out.cs = seq.severity;
      out.fixed = {m.severity.lo, m.severity.hi};
      estimate = m.severity.mean;
      break;
  }
  const double goal = target.relative ? target.halfwidth * std::abs(estimate) : target.halfwidth;
  out.reached = out.samples > 0 && out.cs.halfwidth() <= goal && goal > 0;
  out.capped = out.samples >= target.max_samples;
  return out;
}

std::int64_t precision_samples_wanted(const PrecisionSpec& target, const Experiment& e,
                                      double D0_mps2, std::int64_t done,
                                      const std::vector<BlockSums>& blocks) {
  return next_block_or_close(done, target.max_samples,
                             [&] { return precision_point(target, e, D0_mps2, blocks).reached; });
}

std::unique_ptr<SamplePolicy> sample_policy_for(const SweepSpec& spec) {
  return sample_policy_for(spec.precision, spec.threshold);
}

std::unique_ptr<SamplePolicy> sample_policy_for(const std::optional<PrecisionSpec>& precision,
                                                const std::optional<ThresholdSpec>& threshold) {
  if (precision) return std::make_unique<PrecisionTarget>(*precision);
  if (threshold) return std::make_unique<ThresholdTarget>(*threshold);
  return std::make_unique<FixedSamples>();
}

std::int64_t PrecisionTarget::samples_wanted(const SweepJob& job, std::size_t point,
                                             const PointAssembly& so_far) const {
  const Experiment& e = job.experiment;
  return precision_samples_wanted(target_, e, e.D0_mps2.at(point), so_far.done(), so_far.blocks());
}

}  // namespace platoon
