#include <cmath>

#include <catch2/catch.hpp>

#include "stats/metrics.h"

using namespace platoon;

TEST_CASE("metrics of a hand-built set of samples", "[metrics]") {
  // Four samples: no collision; 1 collision at 10 m/s; 2 at mean 6; 3 at mean 4.
  Tally t(3);
  t.add_sample(0, 0.0);
  t.add_sample(1, 10.0);
  t.add_sample(2, 6.0);
  t.add_sample(3, 4.0);
  const Metrics m = summarize(t);
  CHECK(m.samples == 4);
  CHECK(m.colliding_samples == 3);
  CHECK(m.p_collision.mean == 0.75);
  CHECK(m.expected_collisions.mean == 1.5);
  // sample variance of {0,1,2,3} = 5/3; se = sqrt(5/3 / 4)
  CHECK(m.expected_collisions.se == Approx(std::sqrt(5.0 / 12)).epsilon(1e-12));
  CHECK(m.severity.mean == Approx(5.0).epsilon(1e-12));  // (0 + 10 + 6 + 4) / 4: Algorithm 1 counts 0s
  // variance of {0,10,6,4}: mean 5, squares 25+25+1+1 = 52, /3
  CHECK(m.severity.se == Approx(std::sqrt(52.0 / 3 / 4)).epsilon(1e-12));
  CHECK(m.severity_given_collision.mean == Approx(20.0 / 3).epsilon(1e-12));
  CHECK(m.expected_collisions.lo == Approx(1.5 - 1.959964 * std::sqrt(5.0 / 12)).epsilon(1e-6));
  CHECK(m.hoeffding_epsilon == Approx(std::sqrt(std::log(40.0) / 8)).epsilon(1e-12));
}

TEST_CASE("Wilson interval, by hand", "[metrics]") {
  const double z = 1.959963984540054;
  const Estimate zero = wilson(0, 10);
  CHECK(zero.lo == Approx(0.0).margin(1e-15));
  CHECK(zero.hi == Approx(z * z / (10 + z * z)).epsilon(1e-9));
  const Estimate all = wilson(10, 10);
  CHECK(all.hi == 1.0);
  CHECK(all.lo == Approx(10 / (10 + z * z)).epsilon(1e-9));
  const Estimate half = wilson(50, 100);
  CHECK(half.lo == Approx(0.4038).epsilon(1e-3));
  CHECK(half.hi == Approx(0.5962).epsilon(1e-3));
  CHECK(normal_quantile_two_sided(0.95) == Approx(z).epsilon(1e-12));
}

TEST_CASE("Hoeffding sample count: 2 exp(-2 n eps^2) <= delta", "[metrics]") {
  CHECK(hoeffding_samples(0.01, 0.05) == 18445);  // ln(40) / (2e-4) = 18444.4
  CHECK(hoeffding_samples(0.05, 0.05) == 738);
  CHECK(hoeffding_samples(0.1, 0.05, 10.0) == 18445);  // a count in [0, 10]: range^2
  CHECK_THROWS(hoeffding_samples(0, 0.05));
}

TEST_CASE("tallies merge exactly and refuse other platoon sizes", "[tally]") {
  Tally a(2), b(2), all(2);
  a.add_sample(1, 3.25);
  b.add_sample(2, 7.5);
  all.add_sample(1, 3.25);
  all.add_sample(2, 7.5);
  a.merge(b);
  CHECK(a == all);
  Tally c(3);
  CHECK_THROWS(a.merge(c));
}

TEST_CASE("Wilson bounds always contain the estimate", "[metrics]") {
  // Rounding could leave lo a hair above 0 at p = 0, or hi a hair below 1 at p = 1: then the
  // interval would exclude its own estimate. Every n up to 300, every count, three confidences.
  for (double confidence : {0.5, 0.95, 0.999999}) {
    for (std::int64_t n = 1; n <= 300; ++n) {
      for (std::int64_t s = 0; s <= n; ++s) {
        const Estimate e = wilson(s, n, confidence);
        INFO("s = " << s << ", n = " << n << ", confidence = " << confidence);
        REQUIRE(e.lo <= e.mean);
        REQUIRE(e.mean <= e.hi);
        REQUIRE(e.lo >= 0.0);
        REQUIRE(e.hi <= 1.0);
      }
    }
  }
  const Estimate one = wilson(1, 1);
  CHECK(one.hi == 1.0);
  CHECK(one.mean == 1.0);
  CHECK(wilson(0, 1).lo == 0.0);
  for (std::int64_t n : {std::int64_t{1000000007}, std::int64_t{1} << 53, std::int64_t{1} << 62}) {
    for (std::int64_t s : {std::int64_t{0}, std::int64_t{1}, n / 3, n - 1, n}) {
      const Estimate e = wilson(s, n);
      INFO("s = " << s << ", n = " << n);
      CHECK(e.lo <= e.mean);
      CHECK(e.mean <= e.hi);
      CHECK(e.lo >= 0.0);
      CHECK(e.hi <= 1.0);
    }
    CHECK(wilson(0, n).lo == 0.0);
    CHECK(wilson(n, n).hi == 1.0);
  }
}
