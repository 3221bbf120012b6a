#include "sweep/precision_target.h"

#include <algorithm>
#include <cmath>

#include "core/pmf.h"
#include "stats/confidence_sequence.h"
#include "stats/metrics.h"
#include "sweep/cache_layout.h"
#include "sweep/threshold_target.h"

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

PrecisionPoint precision_point(const PrecisionSpec& target, const Experiment& e, double D0_mps2,
                               const std::vector<BlockSums>& blocks) {
  PrecisionPoint out;
  const Interval range = metric_value_range(target.metric, e, D0_mps2);
  BoundedMeanCs seq(range.lo, range.hi);
  Tally total(e.scenario.followers);
  std::int64_t collided = 0;
  for (const BlockSums& b : blocks) {
    out.samples += b.samples;
    collided += b.collided;
    total.samples += b.samples;
    total.collided += b.collided;
    total.collisions += b.collisions;
    total.collisions_sq += b.collisions_sq;
    total.severity.merge(b.severity);
    total.severity_sq.merge(b.severity_sq);
    if (target.metric == PrecisionMetric::expected_collisions)
      seq.add_block(b.samples, static_cast<double>(b.collisions),
                    static_cast<double>(b.collisions_sq));
    else if (target.metric == PrecisionMetric::severity)
      seq.add_block(b.samples, b.severity.value(), b.severity_sq.value());
  }
  const Metrics m = summarize(total, target.confidence);
  switch (target.metric) {
    case PrecisionMetric::p_collision:
      out.cs = bernoulli_cs(collided, out.samples, target.confidence, precision_tuned_n(target));
      out.fixed = {m.p_collision.lo, m.p_collision.hi};
      break;
    case PrecisionMetric::expected_collisions:
      out.cs = seq.interval(target.confidence);
      out.fixed = {m.expected_collisions.lo, m.expected_collisions.hi};
      break;
    case PrecisionMetric::severity:
      out.cs = seq.interval(target.confidence);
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
  if (spec.precision) return std::make_unique<PrecisionTarget>(*spec.precision);
  if (spec.threshold) return std::make_unique<ThresholdTarget>(*spec.threshold);
  return std::make_unique<FixedSamples>();
}

std::int64_t PrecisionTarget::samples_wanted(const SweepJob& job, std::size_t point,
                                             const PointAssembly& so_far) const {
  const Experiment& e = job.experiment;
  return precision_samples_wanted(target_, e, e.D0_mps2.at(point), so_far.done(), so_far.blocks());
}

}  // namespace platoon
