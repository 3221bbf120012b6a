#include "model/enumeration.h"

#include <catch2/catch.hpp>
#include <set>
#include <vector>

#include "model/vehicle_draw.h"

using namespace platoon;

TEST_CASE("enumeration: every combination once, and the weights sum to 1", "[enumeration]") {
  PmfSpec spec;
  spec.count = 5;
  spec.sigma_mps2 = 0.7;
  const Pmf p(spec);
  for (int N : {1, 2, 3, 6}) {
    const Enumeration en(p, N);
    REQUIRE(en.count() == enumeration_count(5, N));
    std::set<std::vector<int>> seen;
    long double total = 0;
    for (std::int64_t i = 0; i < en.count(); ++i) {
      std::vector<int> digits;
      double w = 1;
      for (int l = 1; l <= N; ++l) {
        const int j = en.index(static_cast<std::uint64_t>(i), l);
        REQUIRE(j >= 0);
        REQUIRE(j < 5);
        digits.push_back(j);
        w *= p.probabilities()[static_cast<std::size_t>(j)];
      }
      CHECK(en.probability(static_cast<std::uint64_t>(i)) == w);
      seen.insert(digits);
      total += en.probability(static_cast<std::uint64_t>(i));
    }
    CHECK(seen.size() == static_cast<std::size_t>(en.count()));  // no combination twice
    CHECK(static_cast<double>(total) == Approx(1.0).epsilon(1e-14));
  }
}

TEST_CASE("enumeration: the draw's weights are p(combination) times the count and sum to it",
          "[enumeration]") {
  Scenario s;
  s.followers = 4;
  s.sampling.method = SamplingMethod::exact;
  const Pmf p(s.decel);
  const FollowerDraw draw(s, p, 7, Proposal::from_spec(p, s.sampling, s.followers));
  const Enumeration en(p, s.followers);
  REQUIRE(en.count() == 14641);
  long double total = 0;
  for (std::int64_t i = 0; i < en.count(); ++i) {
    double w = 1;
    for (int l = 1; l <= s.followers; ++l) {
      const FollowerParams f = draw.draw(static_cast<std::uint64_t>(i), l);
      CHECK(f.max_decel_mps2 ==
            p.values()[static_cast<std::size_t>(en.index(static_cast<std::uint64_t>(i), l))]);
      w *= f.weight;
    }
    CHECK(w == Approx(en.probability(static_cast<std::uint64_t>(i)) * 14641).epsilon(1e-13));
    total += w;
  }
  // The weights' mean over the enumeration is the probabilities' sum: 1.
  CHECK(static_cast<double>(total / 14641) == Approx(1.0).epsilon(1e-13));
  // The seed draws nothing: another seed enumerates the same platoons.
  const FollowerDraw other(s, p, 99, Proposal::from_spec(p, s.sampling, s.followers));
  for (std::uint64_t i : {0u, 17u, 14640u})
    for (int l = 1; l <= 4; ++l)
      CHECK(other.draw(i, l).max_decel_mps2 == draw.draw(i, l).max_decel_mps2);
}

TEST_CASE("enumeration: counts saturate past the limit, and n follows the method",
          "[enumeration]") {
  CHECK(enumeration_count(11, 6) == 1771561);
  CHECK(enumeration_count(11, 7) == kMaxEnumeratedPlatoons + 1);  // 19.5 million
  CHECK(enumeration_count(1, 100000) == 1);
  CHECK(enumeration_count(2, 23) == 8388608);
  CHECK(enumeration_count(2, 24) == kMaxEnumeratedPlatoons + 1);
  CHECK_THROWS_AS(Enumeration(Pmf(PmfSpec{}), 7), std::invalid_argument);
  Experiment e;
  e.scenario.followers = 3;
  e.samples = 500;
  resolve_enumeration(e);
  CHECK(e.samples == 500);  // crude: unchanged
  e.scenario.sampling.method = SamplingMethod::exact;
  resolve_enumeration(e);
  CHECK(e.samples == 1331);
  e.scenario.followers = 9;
  e.samples = 500;
  resolve_enumeration(e);
  CHECK(e.samples == 500);  // beyond the limit: left for validation to refuse
}
