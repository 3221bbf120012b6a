#include "stats/paired_mean.h"

#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>

#include "stats/seeded_uniform.h"

using namespace platoon;
using platoon::test::SeededUniform;

TEST_CASE("paired mean difference by hand", "[paired_mean]") {
  // d = {1, 2, 3, 4}: mean 2.5, sample variance (30 - 100 / 4) / 3 = 5/3, se = sqrt(5/12).
  const Estimate e = paired_mean_difference(4, 10, 30);
  const double z = 1.959963984540054;
  CHECK(e.mean == 2.5);
  CHECK(e.se == Approx(std::sqrt(5.0 / 12)).epsilon(1e-15));
  CHECK(e.lo == Approx(2.5 - z * std::sqrt(5.0 / 12)).epsilon(1e-12));
  CHECK(e.hi == Approx(2.5 + z * std::sqrt(5.0 / 12)).epsilon(1e-12));
  const Estimate e90 = paired_mean_difference(4, 10, 30, 0.90);
  CHECK(e90.hi - e90.lo == Approx(2 * 1.6448536269514722 * std::sqrt(5.0 / 12)).epsilon(1e-12));

  const Estimate none = paired_mean_difference(0, 0, 0);
  CHECK(none.mean == 0.0);
  CHECK(none.se == 0.0);
  const Estimate one = paired_mean_difference(1, -0.5, 0.25);
  CHECK(one.mean == -0.5);
  CHECK(one.se == std::numeric_limits<double>::infinity());
  CHECK(one.lo == -std::numeric_limits<double>::infinity());
  CHECK(one.hi == std::numeric_limits<double>::infinity());
  CHECK_THROWS(paired_mean_difference(-1, 0, 0));
  CHECK_THROWS(paired_mean_difference(4, 10, 30, 1.0));

  // A large common offset: 1e6 differences 1e6 -/+ 1, sum of squares 1e18 + 1e6 (exact in long
  // double, not in double): the variance 1e6 / (1e6 - 1) survives the cancellation.
  const Estimate big = paired_mean_difference(1000000, 1e12L, 1e18L + 1e6L);
  CHECK(big.mean == 1e6);
  CHECK(big.se == Approx(std::sqrt(1e6 / (1e6 - 1) / 1e6)).epsilon(1e-9));
}

// The normal interval's coverage at n = 1000 for a skewed paired difference, 2000 replications:
// within 4 standard errors (0.0049 each) of 0.95. Observed (seed 5): 0.9505.
TEST_CASE("paired mean difference covers at its nominal level", "[paired_mean][coverage]") {
  SeededUniform u(5);
  const int reps = 2000, n = 1000;
  int covered = 0;
  for (int rep = 0; rep < reps; ++rep) {
    long double sum = 0, sum_sq = 0;
    for (int i = 0; i < n; ++i) {
      const double shared = u(), own = u();
      const double a = shared + 0.2 * own * own, b = shared;  // d = 0.2 own^2, mean 0.2 / 3
      sum += a - b;
      sum_sq += (a - b) * (a - b);
    }
    const Estimate e = paired_mean_difference(n, sum, sum_sq);
    covered += e.lo <= 0.2 / 3 && 0.2 / 3 <= e.hi;
  }
  const double coverage = covered / double(reps);
  if (std::getenv("PLATOON_TEST_VERBOSE")) std::printf("paired mean coverage: %.4f\n", coverage);
  INFO("coverage " << coverage);
  CHECK(std::abs(coverage - 0.95) <= 4 * std::sqrt(0.95 * 0.05 / reps));
}
