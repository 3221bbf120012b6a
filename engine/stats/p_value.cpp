#include "stats/p_value.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace platoon {

PValue p_value_from_log(double log_p) {
  const double l = std::min(0.0, log_p);
  return {std::exp(l), l};
}

double log_normal_upper_tail(double z) {
  if (std::isnan(z)) return z;
  if (z < 30) return std::log(0.5 * std::erfc(z / std::sqrt(2.0)));
  if (std::isinf(z)) return -std::numeric_limits<double>::infinity();
  const double r = 1 / (z * z);
  const double series = 1 - r * (1 - r * (3 - r * (15 - r * 105)));
  const double log_phi = -0.5 * z * z - 0.5 * std::log(2 * M_PI);
  return log_phi - std::log(z) + std::log(series);
}

namespace {

//! P(Z > excess / se) times `sides` (1 or 2), capped at 1. The value is erfc's, computed as
//! sides / 2 erfc(excess / (se sqrt 2)); its log is the log of that value while the value is a
//! normal double, else log_normal_upper_tail's. se = 0 decides by the sign of the excess; a
//! non-finite se (one sample) gives z = 0, no evidence either way.
PValue normal_tail_p(double excess, double se, int sides) {
  const double factor = sides == 2 ? 1.0 : 0.5;
  if (se == 0)
    return excess > 0 ? PValue{0.0, -std::numeric_limits<double>::infinity()} : PValue{1.0, 0.0};
  if (!std::isfinite(se)) return p_value_from_log(std::log(factor));  // factor erfc(0)
  const double value = std::min(1.0, factor * std::erfc(excess / (se * std::sqrt(2.0))));
  if (value >= std::numeric_limits<double>::min()) return {value, std::log(value)};
  return {value, std::log(2.0 * factor) + log_normal_upper_tail(excess / se)};
}

}  // namespace

PValue normal_two_sided_p(double estimate, double se) {
  if (se == 0 && estimate == 0) return {1.0, 0.0};
  return normal_tail_p(std::abs(estimate), se, 2);
}

PValue normal_one_sided_p(double estimate, double se, double bound) {
  return normal_tail_p(estimate - bound, se, 1);
}

}  // namespace platoon
