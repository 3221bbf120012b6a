#include <cmath>
#include <vector>

#include <catch2/catch.hpp>

#include "core/pmf.h"
#include "core/rng.h"

using platoon::Pmf;
using platoon::PmfSpec;

TEST_CASE("the default pmf is MODEL.md's discretised normal over 4.75..9.75", "[pmf]") {
  const Pmf pmf{PmfSpec{}};
  REQUIRE(pmf.values().size() == 11);
  CHECK(pmf.values().front() == 4.75);
  CHECK(pmf.values().back() == 9.75);
  CHECK(pmf.values()[5] == Approx(7.25).margin(1e-12));
  double total = 0, norm = 0;
  for (int j = 0; j < 11; ++j) norm += std::exp(-std::pow(4.75 + 0.5 * j - 7.25, 2) / (2 * 1.44));
  for (int j = 0; j < 11; ++j) {
    CHECK(pmf.probabilities()[j] == Approx(std::exp(-std::pow(4.75 + 0.5 * j - 7.25, 2) / (2 * 1.44)) / norm).epsilon(1e-12));
    total += pmf.probabilities()[j];
  }
  CHECK(total == Approx(1.0).epsilon(1e-14));
  CHECK(pmf.mean() == Approx(7.25).epsilon(1e-12));  // symmetric around the centre
}

TEST_CASE("inverse-CDF sampling matches the probabilities (chi-square)", "[pmf]") {
  PmfSpec spec;
  spec.shape = PmfSpec::Shape::table;
  spec.values_mps2 = {5, 6, 7, 8, 9};
  spec.probabilities = {0.05, 0.15, 0.4, 0.3, 0.1};
  const Pmf pmf{spec};
  const int n = 200000;
  std::vector<int> counts(5, 0);
  for (int i = 0; i < n; ++i) {
    const double d = pmf.sample(platoon::uniform01(9, static_cast<std::uint64_t>(i), 1, platoon::Stream::max_decel));
    ++counts[static_cast<int>(d) - 5];
  }
  double chi2 = 0;
  for (int j = 0; j < 5; ++j) {
    const double expected = n * spec.probabilities[j];
    chi2 += (counts[j] - expected) * (counts[j] - expected) / expected;
  }
  // 4 degrees of freedom: P(chi2 > 18.47) = 0.001.
  CHECK(chi2 < 18.47);
}

TEST_CASE("inverse CDF edges: u = 0 gives the first value, u just below 1 the last", "[pmf]") {
  const Pmf pmf{PmfSpec{}};
  CHECK(pmf.sample(0.0) == 4.75);
  CHECK(pmf.sample(std::nextafter(1.0, 0.0)) == 9.75);
}

TEST_CASE("uniform and table shapes, bad tables are refused with the field named", "[pmf]") {
  PmfSpec u;
  u.shape = PmfSpec::Shape::uniform;
  u.count = 4;
  u.lower_mps2 = 5;
  u.upper_mps2 = 8;
  const Pmf pu{u};
  CHECK(pu.values() == std::vector<double>{5, 6, 7, 8});
  CHECK(pu.probabilities()[2] == 0.25);

  PmfSpec t;
  t.shape = PmfSpec::Shape::table;
  t.values_mps2 = {5, 6};
  t.probabilities = {0.5, 0.6};
  CHECK_THROWS_WITH(Pmf{t}, Catch::Contains("sum to 1"));
  t.probabilities = {0.5};
  CHECK_THROWS_WITH(Pmf{t}, Catch::Contains("same length"));
  t.probabilities = {1.5, -0.5};
  CHECK_THROWS_WITH(Pmf{t}, Catch::Contains("probabilities[1]"));
  t.probabilities = {0.5, 0.5};
  t.values_mps2 = {5, 0};
  CHECK_THROWS_WITH(Pmf{t}, Catch::Contains("values[1]"));
}
