#include "stats/paired_proportions.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <stdexcept>

#include "stats/log_gamma.h"
#include "stats/metrics.h"

namespace platoon {

Interval newcombe_paired_difference(std::int64_t n11, std::int64_t n10, std::int64_t n01,
                                    std::int64_t n00, double confidence) {
  if (n11 < 0 || n10 < 0 || n01 < 0 || n00 < 0)
    throw std::invalid_argument("paired counts must be >= 0");
  if (!(confidence > 0 && confidence < 1))
    throw std::invalid_argument("confidence must be in (0, 1)");
  const std::int64_t n = n11 + n10 + n01 + n00;
  if (n == 0) return {-1.0, 1.0};
  const Estimate a = wilson(n11 + n10, n, confidence);
  const Estimate b = wilson(n11 + n01, n, confidence);
  const double d = static_cast<double>(n10 - n01) / static_cast<double>(n);

  // Margins and cross products in long double: products of four counts overflow 64-bit integers.
  using L = long double;
  const L margins = static_cast<L>(n11 + n10) * static_cast<L>(n01 + n00) *
                    static_cast<L>(n11 + n01) * static_cast<L>(n10 + n00);
  double phi = 0;
  if (margins > 0) {
    const L c =
        static_cast<L>(n11) * static_cast<L>(n00) - static_cast<L>(n10) * static_cast<L>(n01);
    const L half_n = static_cast<L>(n) / 2;
    const L corrected = c > half_n ? c - half_n : (c >= 0 ? 0 : c);
    phi = static_cast<double>(corrected / std::sqrt(margins));
  }
  const double a_below = a.mean - a.lo, a_above = a.hi - a.mean;
  const double b_below = b.mean - b.lo, b_above = b.hi - b.mean;
  // |phi| <= 1, so each radicand is at least (x - y)^2 >= 0; the max only absorbs rounding.
  const double down =
      std::sqrt(std::max(0.0, a_below * a_below - 2 * phi * a_below * b_above + b_above * b_above));
  const double up =
      std::sqrt(std::max(0.0, a_above * a_above - 2 * phi * a_above * b_below + b_below * b_below));
  return {std::min(d, std::max(-1.0, d - down)), std::max(d, std::min(1.0, d + up))};
}

namespace {

//! ln of McNemar's one-sided tail P(X <= min(n10, n01)) without the factor 2, or nullopt when
//! the two-sided p is 1 (no discordant pair, or a tie n10 = n01).
std::optional<long double> mcnemar_log_tail(std::int64_t n10, std::int64_t n01) {
  if (n10 < 0 || n01 < 0) throw std::invalid_argument("discordant counts must be >= 0");
  const std::int64_t m = n10 + n01;
  if (m == 0) return std::nullopt;
  const std::int64_t k = std::min(n10, n01);
  if (2 * k == m) return std::nullopt;  // P(X <= m/2) > 1/2
  // P(X <= k) = sum_{j <= k} C(m, j) 2^-m. For k < m/2 the terms grow with j: start from the
  // largest, t_k, and walk down with t_(j-1) = t_j j / (m - j + 1) until they stop counting.
  using L = long double;
  const L mm = static_cast<L>(m);
  const L log_top = log_gamma(mm + 1) - log_gamma(static_cast<L>(k) + 1) -
                    log_gamma(static_cast<L>(m - k) + 1) - mm * std::log(2.0L);
  L sum = 1, term = 1;
  for (std::int64_t j = k; j > 0; --j) {
    term *= static_cast<L>(j) / static_cast<L>(m - j + 1);
    sum += term;
    if (term < 1e-21L * sum) break;
  }
  return log_top + std::log(sum);
}

}  // namespace

double mcnemar_exact_p(std::int64_t n10, std::int64_t n01) {
  const std::optional<long double> log_tail = mcnemar_log_tail(n10, n01);
  if (!log_tail) return 1.0;
  const long double p = 2 * std::exp(*log_tail);
  return static_cast<double>(std::min<long double>(1, p));
}

double mcnemar_exact_log_p(std::int64_t n10, std::int64_t n01) {
  const std::optional<long double> log_tail = mcnemar_log_tail(n10, n01);
  if (!log_tail) return 0.0;
  return static_cast<double>(std::min<long double>(0, std::log(2.0L) + *log_tail));
}

}  // namespace platoon
