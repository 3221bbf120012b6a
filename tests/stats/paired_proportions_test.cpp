#include "stats/paired_proportions.h"

#include <array>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "stats/metrics.h"
#include "stats/seeded_uniform.h"

using namespace platoon;
using platoon::test::SeededUniform;

namespace {

bool verbose() {
  return std::getenv("PLATOON_TEST_VERBOSE") != nullptr;
}

const double kZ95 = 1.959963984540054;

//! Wilson limits found the slow way: the two roots of |x / n - pi| = z sqrt(pi (1 - pi) / n),
//! by bisection, independent of the closed form in metrics.cpp.
std::array<double, 2> wilson_by_bisection(std::int64_t x, std::int64_t n, double z) {
  const double p = static_cast<double>(x) / static_cast<double>(n), nn = static_cast<double>(n);
  const auto outside = [&](double pi) {
    return std::abs(p - pi) > z * std::sqrt(pi * (1 - pi) / nn);
  };
  std::array<double, 2> ends{0.0, 1.0};
  for (int side = 0; side < 2; ++side) {
    double in = p, out = side == 0 ? 0.0 : 1.0;
    if (!outside(out)) continue;  // p = 0 or 1: the end is the bound itself
    for (int it = 0; it < 200; ++it) {
      const double mid = 0.5 * (in + out);
      (outside(mid) ? out : in) = mid;
    }
    ends[side] = 0.5 * (in + out);
  }
  return ends;
}

//! Newcombe's method 10 written out a second time from the paper's formulas.
std::array<double, 2> newcombe_by_hand(double a, double b, double c, double d) {
  const double n = a + b + c + d, p1 = (a + b) / n, p2 = (a + c) / n;
  const auto w1 =
      wilson_by_bisection(static_cast<std::int64_t>(a + b), static_cast<std::int64_t>(n), kZ95);
  const auto w2 =
      wilson_by_bisection(static_cast<std::int64_t>(a + c), static_cast<std::int64_t>(n), kZ95);
  const double prod = (a + b) * (c + d) * (a + c) * (b + d);
  double phi = 0;
  if (prod > 0) {
    const double cc = a * d - b * c;
    phi = (cc > n / 2 ? cc - n / 2 : (cc >= 0 ? 0 : cc)) / std::sqrt(prod);
  }
  const double dl = std::sqrt((p1 - w1[0]) * (p1 - w1[0]) - 2 * phi * (p1 - w1[0]) * (w2[1] - p2) +
                              (w2[1] - p2) * (w2[1] - p2));
  const double du = std::sqrt((w1[1] - p1) * (w1[1] - p1) - 2 * phi * (w1[1] - p1) * (p2 - w2[0]) +
                              (p2 - w2[0]) * (p2 - w2[0]));
  return {p1 - p2 - dl, p1 - p2 + du};
}

}  // namespace

TEST_CASE("Newcombe's paired interval: published and hand-checked values", "[paired_proportions]") {
  // Cavo et al. (2012), complete response before and after consolidation therapy, as worked in
  // Fagerland, Lydersen & Laake (2017), Statistical Analysis of Contingency Tables, ch. 8 (and
  // the contingencytables R package's tests): estimate -0.0621, 95% CI -0.1186 to -0.0046.
  const Interval cavo = newcombe_paired_difference(59, 6, 16, 80);
  CHECK(cavo.lo == Approx(-0.1186).margin(5e-5));
  CHECK(cavo.hi == Approx(-0.0046).margin(5e-5));

  // Bentur et al. (2009), airway hyper-responsiveness before and after stem cell transplantation
  // (the same book's other example): (1, 1, 7, 12), D = -6/21. Values from the independent
  // implementation above (and a third one in Python: -0.506920, -0.025559).
  const Interval bentur = newcombe_paired_difference(1, 1, 7, 12);
  CHECK(bentur.lo == Approx(-0.506920).margin(1e-6));
  CHECK(bentur.hi == Approx(-0.025559).margin(1e-6));

  // Against the hand-written version on a spread of tables, phi correction in all three regimes
  // (C > n/2, 0 <= C <= n/2, C < 0) and with empty margins.
  for (auto t : std::vector<std::array<std::int64_t, 4>>{{36, 12, 2, 0},
                                                         {18, 12, 2, 18},
                                                         {5, 3, 2, 1},
                                                         {1, 0, 0, 1},
                                                         {0, 3, 4, 0},
                                                         {0, 0, 5, 7},
                                                         {120, 31, 9, 1840},
                                                         {2, 40, 38, 3}}) {
    const Interval got = newcombe_paired_difference(t[0], t[1], t[2], t[3]);
    const auto want = newcombe_by_hand(double(t[0]), double(t[1]), double(t[2]), double(t[3]));
    INFO(t[0] << " " << t[1] << " " << t[2] << " " << t[3]);
    CHECK(got.lo == Approx(std::max(-1.0, want[0])).margin(1e-12));
    CHECK(got.hi == Approx(std::min(1.0, want[1])).margin(1e-12));
  }
}

TEST_CASE("Newcombe's paired interval at the edges, where Wald collapses", "[paired_proportions]") {
  for (std::int64_t n : {1, 10, 1000}) {
    const double nd = static_cast<double>(n);
    const double u = kZ95 * kZ95 / (nd + kZ95 * kZ95);  // Wilson upper limit at 0 successes
    INFO("n = " << n);
    // No collision on either side: [-u, u] around 0, not the point {0}.
    const Interval none = newcombe_paired_difference(0, 0, 0, n);
    CHECK(none.lo == Approx(-u).epsilon(1e-12));
    CHECK(none.hi == Approx(u).epsilon(1e-12));
    CHECK(none.contains(0.0));
    CHECK(none.halfwidth() > 0);
    // Always both: the mirror image.
    const Interval both = newcombe_paired_difference(n, 0, 0, 0);
    CHECK(both.lo == Approx(-u).epsilon(1e-9));
    CHECK(both.hi == Approx(u).epsilon(1e-9));
    // Only A, every time: D = 1, the interval reaches down by sqrt(2) u.
    const Interval a_only = newcombe_paired_difference(0, n, 0, 0);
    CHECK(a_only.hi == 1.0);
    CHECK(a_only.lo == Approx(1 - std::sqrt(2.0) * u).epsilon(1e-9));
    // Only B: the mirror.
    const Interval b_only = newcombe_paired_difference(0, 0, n, 0);
    CHECK(b_only.lo == -1.0);
    CHECK(b_only.hi == Approx(-1 + std::sqrt(2.0) * u).epsilon(1e-9));
  }
  CHECK(newcombe_paired_difference(0, 0, 0, 0).lo == -1.0);
  CHECK(newcombe_paired_difference(0, 0, 0, 0).hi == 1.0);
  CHECK_THROWS(newcombe_paired_difference(-1, 0, 0, 5));
  CHECK_THROWS(newcombe_paired_difference(1, 0, 0, 5, 1.5));

  // Every table with n <= 16: contains D, inside [-1, 1], never a point.
  for (std::int64_t n = 1; n <= 16; ++n)
    for (std::int64_t a = 0; a <= n; ++a)
      for (std::int64_t b = 0; a + b <= n; ++b)
        for (std::int64_t c = 0; a + b + c <= n; ++c) {
          const std::int64_t d = n - a - b - c;
          const Interval ci = newcombe_paired_difference(a, b, c, d);
          const double diff = static_cast<double>(b - c) / static_cast<double>(n);
          INFO(a << " " << b << " " << c << " " << d);
          REQUIRE(ci.lo <= diff);
          REQUIRE(diff <= ci.hi);
          REQUIRE(ci.lo >= -1.0);
          REQUIRE(ci.hi <= 1.0);
          REQUIRE(ci.lo < ci.hi);
        }
}

TEST_CASE("Newcombe's paired interval moves the right way", "[paired_proportions]") {
  // Moving one pair from 'B only' to 'A only' raises D by 2/n: both ends must not go down.
  const std::int64_t n11 = 30, n00 = 150, discordant = 40;
  Interval prev = newcombe_paired_difference(n11, 0, discordant, n00);
  for (std::int64_t k = 1; k <= discordant; ++k) {
    const Interval cur = newcombe_paired_difference(n11, k, discordant - k, n00);
    CHECK(cur.lo >= prev.lo);
    CHECK(cur.hi >= prev.hi);
    prev = cur;
  }
  // More samples in the same proportions: narrower. Higher confidence: wider.
  const Interval small = newcombe_paired_difference(30, 12, 6, 152);
  const Interval large = newcombe_paired_difference(300, 120, 60, 1520);
  CHECK(large.halfwidth() < small.halfwidth());
  const Interval wider = newcombe_paired_difference(30, 12, 6, 152, 0.99);
  CHECK(wider.lo < small.lo);
  CHECK(wider.hi > small.hi);
  // Common random numbers: the same margins with the pairs concordant (phi > 0) give a narrower
  // interval than with them spread as if independent (phi ~ 0).
  const Interval paired = newcombe_paired_difference(40, 10, 0, 150);     // p_A .25, p_B .20
  const Interval unpaired = newcombe_paired_difference(10, 40, 30, 120);  // p_A .25, p_B .20
  CHECK(paired.halfwidth() < 0.6 * unpaired.halfwidth());
}

// Coverage of the true p_A - p_B for pairs drawn from a known joint distribution, 2000
// replications at n = 200 and n = 2000. With 2000 replications a coverage of 0.95 has a standard
// error of sqrt(.95 .05 / 2000) = 0.0049: the observed coverage must lie within 4 of them of
// 0.95, [0.9305, 0.9695], and never below 0.93. Two joints:
//  - rare and concordant, like collisions under common random numbers,
//    (p11, p10, p01, p00) = (.05, .03, .01, .91);
//  - common, (.30, .10, .05, .55).
// At n = 200 the rare joint has only 8 discordant pairs on average, and there Newcombe's
// interval is conservative: its exact coverage, by enumerating all tables in Python, is 0.97346
// (the common joint's is 0.95291). Where the exact coverage is known the check is within 4
// standard errors of it instead, a sharper test of the implementation than a band around 0.95.
// Observed (seed 1998 + 10 joint + n): rare 0.9760 at n = 200, 0.9540 at n = 2000; common
// 0.9520 and 0.9430.
TEST_CASE("Newcombe's paired interval covers at its nominal level",
          "[paired_proportions][coverage]") {
  struct Case {
    std::array<double, 4> joint;
    std::int64_t n;
    double exact_coverage;  // 0 where not enumerated
  };
  const std::array<Case, 4> cases{{{{0.05, 0.03, 0.01, 0.91}, 200, 0.97346},
                                   {{0.05, 0.03, 0.01, 0.91}, 2000, 0},
                                   {{0.30, 0.10, 0.05, 0.55}, 200, 0.95291},
                                   {{0.30, 0.10, 0.05, 0.55}, 2000, 0}}};
  const int reps = 2000;
  for (std::size_t k = 0; k < cases.size(); ++k) {
    const auto& q = cases[k].joint;
    const std::int64_t n = cases[k].n;
    const std::array<double, 4> cdf{q[0], q[0] + q[1], q[0] + q[1] + q[2], 1.0};
    const double truth = q[1] - q[2];
    SeededUniform u(1998 + 10 * (k / 2) + static_cast<std::uint64_t>(n));
    int covered = 0;
    for (int rep = 0; rep < reps; ++rep) {
      std::array<std::int64_t, 4> counts{0, 0, 0, 0};
      for (std::int64_t i = 0; i < n; ++i) ++counts[u.categorical(cdf)];
      covered +=
          newcombe_paired_difference(counts[0], counts[1], counts[2], counts[3]).contains(truth);
    }
    const double coverage = covered / double(reps);
    const double target = cases[k].exact_coverage > 0 ? cases[k].exact_coverage : 0.95;
    const double se = std::sqrt(target * (1 - target) / reps);
    if (verbose())
      std::printf("Newcombe coverage, joint (%.2f %.2f %.2f %.2f), n = %lld: %.4f\n", q[0], q[1],
                  q[2], q[3], static_cast<long long>(n), coverage);
    INFO("case " << k << ": coverage " << coverage << ", target " << target);
    CHECK(std::abs(coverage - target) <= 4 * se);
    CHECK(coverage >= 0.93);
  }
}

TEST_CASE("McNemar's exact test by hand", "[paired_proportions]") {
  CHECK(mcnemar_exact_p(0, 5) == Approx(2.0 / 32).epsilon(1e-14));  // 2 P(X = 0), X ~ Bin(5, 1/2)
  CHECK(mcnemar_exact_p(5, 0) == Approx(2.0 / 32).epsilon(1e-14));
  CHECK(mcnemar_exact_p(1, 4) == Approx(2.0 * 6 / 32).epsilon(1e-14));     // 2 (1 + 5) / 32
  CHECK(mcnemar_exact_p(2, 8) == Approx(2.0 * 56 / 1024).epsilon(1e-14));  // 2 (1 + 10 + 45) / 2^10
  CHECK(mcnemar_exact_p(0, 1) == 1.0);                                     // 2 * 1/2, capped
  CHECK(mcnemar_exact_p(7, 7) == 1.0);
  CHECK(mcnemar_exact_p(0, 0) == 1.0);
  CHECK_THROWS(mcnemar_exact_p(-1, 3));

  // Every (n10, n01) with m <= 60 against exact binomial coefficients from Pascal's triangle
  // (exact in long double up to C(60, 30) ~ 1.2e17 < 2^64).
  std::vector<std::vector<long double>> pascal(61);
  for (int m = 0; m <= 60; ++m) {
    pascal[m].assign(m + 1, 1.0L);
    for (int j = 1; j < m; ++j) pascal[m][j] = pascal[m - 1][j - 1] + pascal[m - 1][j];
  }
  for (int m = 1; m <= 60; ++m)
    for (int b = 0; b <= m; ++b) {
      const int k = std::min(b, m - b);
      long double tail = 0;
      for (int j = 0; j <= k; ++j) tail += pascal[m][j];
      const double want = static_cast<double>(std::min(1.0L, 2 * tail / std::pow(2.0L, m)));
      INFO("n10 = " << b << ", n01 = " << m - b);
      REQUIRE(mcnemar_exact_p(b, m - b) == Approx(want).epsilon(1e-12));
      REQUIRE(mcnemar_exact_p(m - b, b) == mcnemar_exact_p(b, m - b));
    }
}

TEST_CASE("McNemar's exact test with a million discordant pairs", "[paired_proportions]") {
  // Against the normal approximation with continuity correction, 2 Phi(-(|b - c| - 1) / sqrt(m)),
  // which is accurate to well under 1% here.
  const auto normal = [](double b, double c) {
    return std::erfc((std::abs(b - c) - 1) / std::sqrt(b + c) / std::sqrt(2.0));
  };
  CHECK(mcnemar_exact_p(500000, 501000) == Approx(normal(500000, 501000)).epsilon(0.01));
  CHECK(mcnemar_exact_p(499000, 501000) == Approx(normal(499000, 501000)).epsilon(0.01));
  CHECK(mcnemar_exact_p(497000, 503000) == Approx(normal(497000, 503000)).epsilon(0.02));
  // Monotone in the imbalance, finite, in [0, 1].
  double prev = 1.0;
  for (std::int64_t k = 0; k <= 6000; k += 250) {
    const double p = mcnemar_exact_p(500000 - k, 500000 + k);
    INFO("k = " << k);
    CHECK(std::isfinite(p));
    CHECK(p <= prev);
    CHECK(p >= 0.0);
    prev = p;
  }
  CHECK(mcnemar_exact_p(0, 1000000) == 0.0);  // 2^-999999 underflows: exactly 0, not NaN
  CHECK(mcnemar_exact_p(10, 1000000) >= 0.0);
}
