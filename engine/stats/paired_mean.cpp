#include "stats/paired_mean.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace platoon {

Estimate paired_mean_difference(std::int64_t n, long double sum_d, long double sum_d_sq,
                                double confidence) {
  if (n < 0) throw std::invalid_argument("paired_mean_difference needs n >= 0");
  const double z = normal_quantile_two_sided(confidence);  // validates confidence
  Estimate e;
  if (n == 0) return e;
  const long double nn = static_cast<long double>(n);
  e.mean = static_cast<double>(sum_d / nn);
  if (n == 1) {
    const double inf = std::numeric_limits<double>::infinity();
    e.se = inf;
    e.lo = -inf;
    e.hi = inf;
    return e;
  }
  const long double var = std::max(0.0L, (sum_d_sq - sum_d * sum_d / nn) / (nn - 1));
  e.se = static_cast<double>(std::sqrt(var / nn));
  e.lo = e.mean - z * e.se;
  e.hi = e.mean + z * e.se;
  return e;
}

}  // namespace platoon
