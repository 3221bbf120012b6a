#include "sweep/run/precision_target.h"

#include <algorithm>
#include <cmath>

#include "core/pmf.h"
#include "stats/confidence_sequence.h"
#include "stats/metrics.h"
#include "sweep/cache/cache_layout.h"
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
  const double z = normal_quantile_two_sided(target.confidence);
  return 2.5 * z * z / (4 * target.halfwidth * target.halfwidth);
}

std::int64_t wilson_worst_case_n(double halfwidth, double confidence) {
  const double z = normal_quantile_two_sided(confidence);
  return static_cast<std::int64_t>(std::ceil(z * z / (4 * halfwidth * halfwidth)));
}

MetricSequences metric_sequences(const PrecisionSpec& target, const Experiment& e, double D0_mps2,
                                 const std::vector<BlockSums>& blocks) {
  const Interval n_range = metric_value_range(PrecisionMetric::expected_collisions, e, D0_mps2);
  const Interval s_range = metric_value_range(PrecisionMetric::severity, e, D0_mps2);
  BoundedMeanCs n_seq(n_range.lo, n_range.hi), s_seq(s_range.lo, s_range.hi),
      given_seq(s_range.lo, s_range.hi);
  std::int64_t samples = 0, collided = 0;
  for (const BlockSums& b : blocks) {
    samples += b.samples;
    collided += b.collided;
    n_seq.add_block(b.samples, static_cast<double>(b.collisions),
                    static_cast<double>(b.collisions_sq));
    s_seq.add_block(b.samples, b.severity.value(), b.severity_sq.value());
    given_seq.add_block(b.collided, b.severity.value(), b.severity_sq.value());
  }
  const double tuned_n =
      target.metric == PrecisionMetric::p_collision ? precision_tuned_n(target) : 0.0;
  MetricSequences out;
  out.p_collision = bernoulli_cs(collided, samples, target.confidence, tuned_n);
  out.expected_collisions = n_seq.interval(target.confidence);
  out.severity = s_seq.interval(target.confidence);
  out.severity_given_collision = given_seq.interval(target.confidence);
  return out;
}

PrecisionPoint precision_point(const PrecisionSpec& target, const Experiment& e, double D0_mps2,
                               const std::vector<BlockSums>& blocks) {
  PrecisionPoint out;
  Tally total(e.scenario.followers);
  for (const BlockSums& b : blocks) {
    out.samples += b.samples;
    total.samples += b.samples;
    total.collided += b.collided;
    total.collisions += b.collisions;
    total.collisions_sq += b.collisions_sq;
    total.severity.merge(b.severity);
    total.severity_sq.merge(b.severity_sq);
  }
  const Metrics m = summarize(total, target.confidence);
  const MetricSequences seq = metric_sequences(target, e, D0_mps2, blocks);
  switch (target.metric) {
    case PrecisionMetric::p_collision:
      out.cs = seq.p_collision;
      out.fixed = {m.p_collision.lo, m.p_collision.hi};
      break;
    case PrecisionMetric::expected_collisions:
      out.cs = seq.expected_collisions;
      out.fixed = {m.expected_collisions.lo, m.expected_collisions.hi};
      break;
    case PrecisionMetric::severity:
      out.cs = seq.severity;
      out.fixed = {m.severity.lo, m.severity.hi};
      break;
  }
  out.reached = out.samples > 0 && out.cs.halfwidth() <= target.halfwidth;
  out.capped = out.samples >= target.max_samples;
  return out;
}

std::int64_t precision_samples_wanted(const PrecisionSpec& target, const Experiment& e,
                                      double D0_mps2, std::int64_t done,
                                      const std::vector<BlockSums>& blocks) {
  if (done >= target.max_samples) return done;
  if (done > 0 && precision_point(target, e, D0_mps2, blocks).reached) return done;
  // The end of the block `done` lies in: blocks come whole and in index order.
  return std::min(target.max_samples, block_first(done / kBlockSamples + 1));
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
