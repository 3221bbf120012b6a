#include "stats/metrics.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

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
  if (t.samples > 0) m.hoeffding_epsilon = std::sqrt(std::log(2.0 / (1.0 - confidence)) / (2.0 * n));
  return m;
}

std::int64_t hoeffding_samples(double epsilon, double delta, double range) {
  if (!(epsilon > 0) || !(delta > 0 && delta < 1) || !(range > 0))
    throw std::invalid_argument("hoeffding_samples needs epsilon > 0, 0 < delta < 1, range > 0");
  return static_cast<std::int64_t>(std::ceil(range * range * std::log(2.0 / delta) / (2.0 * epsilon * epsilon)));
}

}  // namespace platoon
