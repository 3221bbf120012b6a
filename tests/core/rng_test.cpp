#include <set>

#include <catch2/catch.hpp>

#include "core/rng.h"

using platoon::Stream;
using platoon::uniform01;

TEST_CASE("uniform01 is a pure function of (seed, sample, vehicle, stream)", "[rng]") {
  CHECK(uniform01(7, 123, 4, Stream::max_decel) == uniform01(7, 123, 4, Stream::max_decel));
  std::set<double> seen;
  for (std::uint64_t seed : {1ull, 2ull, (1ull << 40) + 1})
    for (std::uint64_t sample : {0ull, 1ull, (1ull << 33)})
      for (std::uint32_t vehicle : {1u, 2u, 10u}) seen.insert(uniform01(seed, sample, vehicle, Stream::max_decel));
  CHECK(seen.size() == 27);  // the high halves of seed and sample matter too
}

TEST_CASE("uniform01 lies in the unit interval with mean 1/2 and variance 1/12", "[rng]") {
  const int n = 200000;
  double sum = 0, sum_sq = 0;
  for (int i = 0; i < n; ++i) {
    const double u = uniform01(42, static_cast<std::uint64_t>(i), 3, Stream::max_decel);
    REQUIRE(u >= 0.0);
    REQUIRE(u < 1.0);
    sum += u;
    sum_sq += u * u;
  }
  // Mean: se = sqrt(1/12 / n) = 6.5e-4; 4 standard errors.
  CHECK(std::abs(sum / n - 0.5) < 4 * std::sqrt(1.0 / 12 / n));
  // Variance of u^2 is 1/5 - 1/9 = 4/45; 4 standard errors on E[u^2] = 1/3.
  CHECK(std::abs(sum_sq / n - 1.0 / 3) < 4 * std::sqrt(4.0 / 45 / n));
}
