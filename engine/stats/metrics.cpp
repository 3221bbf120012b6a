#include "stats/metrics.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <fmt/format.h>

namespace platoon {

double normal_quantile_two_sided(double confidence) {
  if (!(confidence > 0 && confidence < 1)) throw std::invalid_argument("confidence must be in (0, 1)");
  // Solve erf(z / sqrt 2) = confidence by bisection: plenty fast, no tables.
  double lo = 0, hi = 40;
  for (int it = 0; it < 200; ++it) {
    const double mid = 0.5 * (lo + hi);
    if (mid == lo || mid == hi) break;  // adjacent doubles: more steps would change nothing
    (std::erf(mid / std::sqrt(2.0)) < confidence ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

Estimate wilson(std::int64_t successes, std::int64_t n, double confidence) {
  Estimate e;
  if (n <= 0) return e;
  const double z = normal_quantile_two_sided(confidence);
  const double nn = static_cast<double>(n);
  const double p = static_cast<double>(successes) / nn;
  e.mean = p;
  e.se = std::sqrt(p * (1 - p) / nn);
  const double z2 = z * z;
  const double centre = (p + z2 / (2 * nn)) / (1 + z2 / nn);
  const double half = z / (1 + z2 / nn) * std::sqrt(p * (1 - p) / nn + z2 / (4 * nn * nn));
  // Mathematically lo <= p <= hi; rounding can push an end past p (lo = 1e-18 at p = 0, or
  // hi = 1 - 1e-16 at p = 1), so clamp: the interval always contains its own estimate.
  e.lo = std::min(p, std::max(0.0, centre - half));
  e.hi = std::max(p, std::min(1.0, centre + half));
  return e;
}

namespace {

//! Mean and standard error of the mean from a count, a sum and a sum of squares.
Estimate from_moments(double n, double sum, double sum_sq, double z) {
  Estimate e;
  if (n <= 0) return e;
  e.mean = sum / n;
  const double var = n > 1 ? std::max(0.0, (sum_sq - sum * sum / n) / (n - 1)) : 0.0;
  e.se = std::sqrt(var / n);
  e.lo = e.mean - z * e.se;
  e.hi = e.mean + z * e.se;
  return e;
}

//! P, N, S, the links' P and the diagnostics of a tally that keeps its weighted sums.
void summarize_weighted(const Tally& t, double z, double confidence, Metrics& m) {
  const WeightedTally& w = t.weighted;
  const double n = static_cast<double>(t.samples);
  if (w.proposal.empty()) {  // crude sampling of another event: every weight is 1
    m.p_collision = wilson(w.event_samples, t.samples, confidence);
    return;
  }
  m.p_collision = from_moments(n, w.event.value(), w.event_sq.value(), z);
  m.p_collision.lo = std::max(0.0, m.p_collision.lo);
  m.p_collision.hi = std::min(1.0, m.p_collision.hi);
  m.expected_collisions = from_moments(n, w.collisions.value(), w.collisions_sq.value(), z);
  m.severity = from_moments(n, w.severity.value(), w.severity_sq.value(), z);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  m.severity_given_collision = {nan, nan, nan, nan};
  if (t.samples > 0 && w.event_from == 1 &&
      m.p_collision.mean > 0)
    m.severity_given_collision.mean = m.severity.mean / m.p_collision.mean;
  for (std::size_t l = 0; l < w.link.size(); ++l)
    m.link_p.push_back(from_moments(n, w.link[l].value(), w.link_sq[l].value(), z));
  WeightDiagnostics& d = m.importance;
  d.on = true;
  const double sum = w.event.value(), sum_sq = w.event_sq.value();
  d.effective_samples = sum_sq > 0 ? sum * sum / sum_sq : 0;
  d.max_weight_share = sum > 0 ? w.max_event_weight / sum : 0;
  d.relative_error = m.p_collision.mean > 0 ? m.p_collision.se / m.p_collision.mean : nan;
  d.event_samples = w.event_samples;
  d.pilot_samples = w.pilot_samples;
  d.proposal = w.proposal;
  if (w.exact) {  // every combination once: no sampling error
    m.exact = true;
    for (Estimate* e : {&m.p_collision, &m.expected_collisions, &m.severity})
      *e = {e->mean, 0.0, e->mean, e->mean};
    for (Estimate& e : m.link_p) e = {e.mean, 0.0, e.mean, e.mean};
    if (std::isfinite(m.severity_given_collision.mean))
      m.severity_given_collision = {m.severity_given_collision.mean, 0.0,
                                    m.severity_given_collision.mean,
                                    m.severity_given_collision.mean};
    d.relative_error = m.p_collision.mean > 0 ? 0.0 : nan;
    d.effective_samples = nan;  // no sampling: the weights' spread means nothing here
    d.max_weight_share = nan;
  }
}

}  // namespace

Metrics summarize(const Tally& t, double confidence) {
  Metrics m;
  const double z = normal_quantile_two_sided(confidence);
  const double n = static_cast<double>(t.samples);
  m.samples = t.samples;
  m.colliding_samples = t.collided;
  m.p_collision = wilson(t.collided, t.samples, confidence);
  m.expected_collisions = from_moments(n, static_cast<double>(t.collisions),
                                       static_cast<double>(t.collisions_sq), z);
  m.severity = from_moments(n, t.severity.value(), t.severity_sq.value(), z);
  m.severity_given_collision = from_moments(static_cast<double>(t.collided), t.severity.value(),
                                            t.severity_sq.value(), z);
  if (t.weighted.on) summarize_weighted(t, z, confidence, m);
  if (t.samples > 0) m.hoeffding_epsilon = std::sqrt(std::log(2.0 / (1.0 - confidence)) / (2.0 * n));
  return m;
}

const char* interval_kind_name(const Metrics& m) {
  if (m.exact) return "exact";
  return m.importance.on ? "weighted-normal" : "wilson";
}

std::string importance_warning(const Metrics& m) {
  const WeightDiagnostics& d = m.importance;
  if (!d.on || m.exact) return "";
  if (d.event_samples == 0)
    return "importance sampling saw no sample in the event: P = 0 says only that the proposal "
           "missed it (more pilot or final samples, or another proposal)";
  if (d.max_weight_share > kMaxWeightShare)
    return fmt::format("importance sampling: one sample carries {:.0f}% of P (effective sample "
                       "size {:.1f}): the estimate and its standard error are not to be trusted",
                       100 * d.max_weight_share, d.effective_samples);
  if (d.effective_samples < kMinEffectiveSamples)
    return fmt::format("importance sampling: effective sample size {:.1f} of the event's weights "
                       "(below {:g}): the standard error is not to be trusted",
                       d.effective_samples, kMinEffectiveSamples);
  return "";
}

std::int64_t hoeffding_samples(double epsilon, double delta, double range) {
  if (!(epsilon > 0) || !(delta > 0 && delta < 1) || !(range > 0))
    throw std::invalid_argument("hoeffding_samples needs epsilon > 0, 0 < delta < 1, range > 0");
  return static_cast<std::int64_t>(std::ceil(range * range * std::log(2.0 / delta) / (2.0 * epsilon * epsilon)));
}

}  // namespace platoon
