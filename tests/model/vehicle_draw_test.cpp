// model/vehicle_draw.h: D_i keep their values; tau_i and connectivity follow their specs.
#include "model/vehicle_draw.h"

#include <catch2/catch.hpp>
#include <cmath>

#include "core/rng.h"

using namespace platoon;

TEST_CASE("D_i is the paper's draw, whatever the lag and connectivity models", "[vehicle_draw]") {
  Scenario s;
  const Pmf pmf(s.decel);
  Scenario other = s;
  other.vehicles.lag = LagModel::uniform;
  other.vehicles.tau_min_s = 0.1;
  other.vehicles.tau_max_s = 0.5;
  other.vehicles.connected = Connectivity::penetration;
  other.vehicles.penetration = 0.5;
  const FollowerDraw a(s, pmf, 17), b(other, pmf, 17);
  for (std::uint64_t sample = 0; sample < 500; ++sample)
    for (int l = 1; l <= s.followers; ++l) {
      const double want =
          pmf.sample(uniform01(17, sample, static_cast<std::uint32_t>(l), Stream::max_decel));
      REQUIRE(a.draw(sample, l).max_decel_mps2 == want);
      REQUIRE(b.draw(sample, l).max_decel_mps2 == want);
      REQUIRE(a.draw(sample, l).tau_s == s.tau_s);
      REQUIRE(a.draw(sample, l).connected);
    }
}

TEST_CASE("tau_i uniform lies between tau_min and tau_max with the uniform's mean", "[vehicle_draw]") {
  Scenario s;
  s.vehicles.lag = LagModel::uniform;
  s.vehicles.tau_min_s = 0.2;
  s.vehicles.tau_max_s = 0.6;
  const Pmf pmf(s.decel);
  const FollowerDraw draw(s, pmf, 5);
  const int n = 20000;
  double sum = 0;
  for (int k = 0; k < n; ++k) {
    const double tau = draw.draw(static_cast<std::uint64_t>(k / 10), k % 10 + 1).tau_s;
    REQUIRE(tau >= 0.2);
    REQUIRE(tau < 0.6);
    sum += tau;
  }
  // Mean 0.4, sd 0.4 / sqrt(12); 4 standard errors.
  CHECK(std::abs(sum / n - 0.4) < 4 * 0.4 / std::sqrt(12.0 * n));
  // A pure function: the same (seed, sample, vehicle) gives the same lag.
  CHECK(draw.draw(123, 4).tau_s == FollowerDraw(s, pmf, 5).draw(123, 4).tau_s);
  CHECK(draw.draw(123, 4).tau_s != FollowerDraw(s, pmf, 6).draw(123, 4).tau_s);
}

TEST_CASE("connectivity by list and by penetration rate", "[vehicle_draw]") {
  Scenario s;
  s.vehicles.connected = Connectivity::list;
  s.vehicles.connected_list = {1, 3, 10};
  const Pmf pmf(s.decel);
  const FollowerDraw listed(s, pmf, 1);
  for (std::uint64_t sample : {0ull, 9ull})
    for (int l = 1; l <= 10; ++l)
      CHECK(listed.draw(sample, l).connected == (l == 1 || l == 3 || l == 10));

  s.vehicles.connected = Connectivity::penetration;
  s.vehicles.penetration = 0.3;
  const FollowerDraw rate(s, pmf, 1);
  const int n = 50000;
  int connected = 0;
  for (int k = 0; k < n; ++k)
    connected += rate.draw(static_cast<std::uint64_t>(k / 10), k % 10 + 1).connected;
  CHECK(std::abs(connected / double(n) - 0.3) < 4 * std::sqrt(0.3 * 0.7 / n));
  s.vehicles.penetration = 0;
  CHECK_FALSE(FollowerDraw(s, pmf, 1).draw(3, 2).connected);
  s.vehicles.penetration = 1;
  CHECK(FollowerDraw(s, pmf, 1).draw(3, 2).connected);
}
