// p-values kept in logs: McNemar's exact p against an independent sum of the binomial pmf
// (lgamma terms, log-sum-exp in long double) from small counts to a million discordant pairs,
// where the double underflows; the normal tail's log across its two formulas; Holm's
// step-down against a hand-worked example and its defining properties.

#include "stats/p_value.h"

#include <catch2/catch.hpp>
#include <cmath>
#include <vector>

#include "stats/holm.h"
#include "stats/paired_proportions.h"

using namespace platoon;

namespace {

//! ln(2 sum_{j <= k} C(m, j) 2^-m), k = min(n10, n01), every term from lgammal and summed by
//! log-sum-exp: no recurrence, no early stop, so it shares nothing with the implementation.
long double independent_log_p(long long n10, long long n01) {
  const long long m = n10 + n01, k = std::min(n10, n01);
  std::vector<long double> logs;
  for (long long j = 0; j <= k; ++j)
    logs.push_back(std::lgammal(m + 1.0L) - std::lgammal(j + 1.0L) - std::lgammal(m - j + 1.0L) -
                   m * std::log(2.0L));
  long double top = logs[0];
  for (const long double l : logs) top = std::max(top, l);
  long double sum = 0;
  for (const long double l : logs) sum += std::exp(l - top);
  return std::min(0.0L, std::log(2.0L) + top + std::log(sum));
}

}  // namespace

TEST_CASE("McNemar's log p equals an independent sum of the binomial pmf", "[p_value]") {
  // Small, middling and extreme tables, both orders of the discordant counts.
  const std::vector<std::pair<long long, long long>> tables = {
      {0, 1},     {0, 5},        {1, 4},         {2, 8},       {3, 17},         {10, 30},
      {0, 60},    {40, 61},      {0, 1100},      {0, 2000},    {5, 3000},       {100, 5000},
      {1, 20000}, {2000, 30000}, {49000, 51000}, {0, 1000000}, {300000, 700000}};
  for (const auto& [x, y] : tables) {
    for (const auto& [a, b] : {std::pair{x, y}, std::pair{y, x}}) {
      const long double want = independent_log_p(a, b);
      const double got = mcnemar_exact_log_p(a, b);
      INFO("n10 = " << a << ", n01 = " << b << ", ln p = " << static_cast<double>(want));
      REQUIRE(std::isfinite(got));
      // ln p to 1e-12 relative (1e-13 absolute near ln p = 0): digits of p, not just its size.
      REQUIRE(got == Approx(static_cast<double>(want)).epsilon(1e-12).margin(1e-13));
      // Where the double p is a normal number it agrees with exp(ln p).
      const double p = mcnemar_exact_p(a, b);
      if (want > -700) REQUIRE(p == Approx(std::exp(static_cast<double>(want))).epsilon(1e-11));
      if (want < -746) REQUIRE(p == 0.0);  // too small for a double, yet ln p is exact
    }
  }
  CHECK(mcnemar_exact_log_p(0, 0) == 0.0);
  CHECK(mcnemar_exact_log_p(7, 7) == 0.0);
  CHECK(mcnemar_exact_log_p(0, 1) == 0.0);  // 2 * 1/2, capped at 1
  // 2 * 2^-1000000: ln p = -999999 ln 2 exactly.
  CHECK(mcnemar_exact_log_p(0, 1000000) == Approx(-999999 * std::log(2.0)).epsilon(1e-14));
  CHECK_THROWS(mcnemar_exact_log_p(-1, 3));
}

TEST_CASE("the normal tail's log is smooth across its two formulas and never underflows",
          "[p_value]") {
  // Below 30 it is ln(erfc / 2); compare the series just above with erfc where erfc still works.
  for (const double z : {30.0, 31.0, 33.0, 36.0}) {
    const double direct = std::log(0.5 * std::erfc(z / std::sqrt(2.0)));
    CHECK(log_normal_upper_tail(z) == Approx(direct).epsilon(1e-13));
  }
  CHECK(log_normal_upper_tail(std::nextafter(30.0, 0.0)) ==
        Approx(log_normal_upper_tail(30.0)).epsilon(1e-9));
  CHECK(log_normal_upper_tail(0) == Approx(std::log(0.5)));
  CHECK(log_normal_upper_tail(-40) == Approx(0).margin(1e-300));
  // z = 100: ln p ~ -5000 - ln(100 sqrt(2 pi)), far below a double's range.
  CHECK(log_normal_upper_tail(100) ==
        Approx(-5000 - std::log(100 * std::sqrt(2 * M_PI)) + std::log1p(-1e-4 + 3e-8))
            .epsilon(1e-14));
  CHECK(normal_two_sided_p(0, 0).value == 1.0);
  CHECK(normal_two_sided_p(0.5, 0).value == 0.0);
  CHECK(normal_two_sided_p(0.5, INFINITY).value == 1.0);
  CHECK(normal_one_sided_p(0.5, INFINITY, 0).value == Approx(0.5));
  CHECK(normal_two_sided_p(-1.959963984540054, 1).value == Approx(0.05).epsilon(1e-12));
  CHECK(normal_one_sided_p(1.6448536269514722, 1, 0).value == Approx(0.05).epsilon(1e-12));
}

TEST_CASE("Holm's step-down: a hand-worked example and its properties", "[p_value][holm]") {
  // p = 0.01, 0.04, 0.03, 0.005 (m = 4). Sorted: 0.005 x 4 = 0.02; 0.01 x 3 = 0.03;
  // 0.03 x 2 = 0.06; 0.04 x 1 = 0.04, raised to the running max 0.06.
  const std::vector<double> p = {0.01, 0.04, 0.03, 0.005};
  std::vector<double> logs;
  for (const double x : p) logs.push_back(std::log(x));
  const std::vector<double> adj = holm_adjusted_log_p(logs);
  const std::vector<double> want = {0.03, 0.06, 0.06, 0.02};
  for (std::size_t i = 0; i < p.size(); ++i) CHECK(std::exp(adj[i]) == Approx(want[i]));
  // At alpha = 0.05 Holm rejects the first and the last (Bonferroni, 0.0125, the same two here).
  // NaN is no test: left out of m. Capped at 1; tiny p-values adjust in logs without underflow.
  const std::vector<double> with_gap = {std::log(0.01), NAN, std::log(0.6), -5000.0};
  const std::vector<double> g = holm_adjusted_log_p(with_gap);
  CHECK(std::exp(g[0]) == Approx(0.02));  // m = 3: 0.01 x 2 (the smallest is -5000)
  CHECK(std::isnan(g[1]));
  CHECK(std::exp(g[2]) == Approx(0.6));  // the largest, x 1
  CHECK(g[3] == Approx(-5000 + std::log(3.0)));
  CHECK(holm_adjusted_log_p({std::log(0.6), std::log(0.7)})[0] == 0.0);  // 1.2, capped at 1
  CHECK(holm_adjusted_log_p({}).empty());
  CHECK(holm_adjusted_log_p({std::log(0.3)})[0] == Approx(std::log(0.3)));
}
