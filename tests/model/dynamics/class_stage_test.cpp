// model/dynamics/class_stage.h: trucks by position or by a share drawn per (sample, vehicle) on
// their own stream; a truck's D_i from the trucks' pmf with the car's uniform, the trucks' lag and
// dead time; one class keeps every draw's value; the trucks' fields' rules.
#include "model/dynamics/class_stage.h"

#include <catch2/catch.hpp>
#include <cmath>

#include "model/validate.h"
#include "model/vehicle_draw.h"

using namespace platoon;

TEST_CASE("classes: trucks by position are those positions in every sample", "[dynamics][classes]") {
  Scenario s;
  s.trucks.members = TruckMembers::positions;
  s.trucks.positions = {2, 7};
  s.trucks.tau_s = 0.8;
  s.trucks.dead_time_s = 0.3;
  const FollowerDraw draw(s, Pmf(s.decel), 3);
  for (std::uint64_t sample : {0u, 17u, 123456u})
    for (int l = 1; l <= s.followers; ++l) {
      const FollowerParams p = draw.draw(sample, l);
      const bool truck = l == 2 || l == 7;
      INFO("sample " << sample << " follower " << l);
      CHECK(p.truck == truck);
      CHECK(p.tau_s == (truck ? 0.8 : s.tau_s));
      CHECK(p.dead_steps == (truck ? 30 : 0));
    }
}

TEST_CASE("classes: trucks by share are drawn per sample and vehicle at that rate",
          "[dynamics][classes]") {
  Scenario s;
  s.trucks.members = TruckMembers::share;
  s.trucks.share = 0.3;
  const FollowerDraw draw(s, Pmf(s.decel), 5);
  const int n = 4000;
  int trucks = 0;
  for (int i = 0; i < n; ++i)
    for (int l = 1; l <= s.followers; ++l) trucks += draw.draw(static_cast<std::uint64_t>(i), l).truck;
  // 40,000 Bernoulli(0.3) draws: within 4 standard errors of 0.3 (se = 0.0023).
  const double rate = trucks / (n * 10.0), se = std::sqrt(0.3 * 0.7 / (n * 10.0));
  CHECK(std::abs(rate - 0.3) < 4 * se);
  // A pure function of (seed, sample, vehicle): the same draw again, another seed another one.
  const FollowerDraw again(s, Pmf(s.decel), 5), other(s, Pmf(s.decel), 6);
  int same = 0, differ = 0;
  for (int i = 0; i < 200; ++i) {
    same += draw.draw(static_cast<std::uint64_t>(i), 4).truck == again.draw(static_cast<std::uint64_t>(i), 4).truck;
    differ += draw.draw(static_cast<std::uint64_t>(i), 4).truck != other.draw(static_cast<std::uint64_t>(i), 4).truck;
  }
  CHECK(same == 200);
  CHECK(differ > 40);
  // share 0 and 1: none, all.
  s.trucks.share = 0;
  CHECK_FALSE(FollowerDraw(s, Pmf(s.decel), 5).draw(9, 3).truck);
  s.trucks.share = 1;
  CHECK(FollowerDraw(s, Pmf(s.decel), 5).draw(9, 3).truck);
}

TEST_CASE("classes: a truck draws D_i from the trucks' pmf with the car's uniform, and one class "
          "keeps every value", "[dynamics][classes]") {
  Scenario cars;
  Scenario trucks = cars;
  trucks.trucks.members = TruckMembers::positions;
  trucks.trucks.positions = {1, 2, 3, 4, 5, 6, 7, 8, 9, 10};
  trucks.trucks.decel.lower_mps2 = 2.75;  // the cars' grid, shifted down by 2 m/s^2
  trucks.trucks.decel.upper_mps2 = 7.75;
  trucks.trucks.decel.mean_mps2 = 5.25;
  const FollowerDraw a(cars, Pmf(cars.decel), 9), b(trucks, Pmf(trucks.decel), 9);
  for (int i = 0; i < 300; ++i)
    for (int l = 1; l <= 10; ++l) {
      const double car = a.draw(static_cast<std::uint64_t>(i), l).max_decel_mps2;
      const double truck = b.draw(static_cast<std::uint64_t>(i), l).max_decel_mps2;
      REQUIRE(truck == Approx(car - 2).margin(1e-12));  // the same uniform, the same quantile
    }
  // Trucks that are cars (the cars' pmf): the values of a platoon of one class, bit for bit.
  Scenario same = cars;
  same.trucks.members = TruckMembers::share;
  same.trucks.share = 0.5;
  const FollowerDraw c(same, Pmf(same.decel), 9);
  for (int i = 0; i < 300; ++i)
    for (int l = 1; l <= 10; ++l)
      REQUIRE(c.draw(static_cast<std::uint64_t>(i), l).max_decel_mps2 ==
              a.draw(static_cast<std::uint64_t>(i), l).max_decel_mps2);
}

TEST_CASE("classes: the trucks' fields' rules", "[dynamics][classes][validate]") {
  Experiment e;
  e.scenario.trucks.members = TruckMembers::positions;
  e.scenario.trucks.positions = {0};
  CHECK_THROWS_WITH(validate(e, "t"), Catch::Contains("trucks.positions[0]"));
  e.scenario.trucks.positions = {3, 11};
  CHECK_THROWS_WITH(validate(e, "t"), Catch::Contains("trucks.positions[1]"));
  e.scenario.trucks.positions = {4, 4};
  CHECK_THROWS_WITH(validate(e, "t"), Catch::Contains("more than once"));
  e.scenario.trucks.positions = {4};
  CHECK_NOTHROW(validate(e, "t"));
  e.scenario.trucks.tau_s = 0;
  CHECK_THROWS_WITH(validate(e, "t"), Catch::Contains("trucks.tau"));
  e.scenario.trucks.tau_s = 0.04;  // h = 0.01 > tau/5
  CHECK_THROWS_WITH(validate(e, "t"), Catch::Contains("trucks.tau/5"));
  e.scenario.trucks.tau_s = 0.8;
  e.scenario.trucks.decel.sigma_mps2 = -1;
  CHECK_THROWS_WITH(validate(e, "t"), Catch::Contains("trucks.pmf.sigma"));
  e.scenario.trucks.decel = PmfSpec{};
  e.scenario.trucks.dead_time_s = 0.005;
  CHECK_THROWS_WITH(validate(e, "t"), Catch::Contains("trucks.dead_time"));
  e.scenario.trucks.dead_time_s = 0.3;
  e.scenario.trucks.members = TruckMembers::share;
  e.scenario.trucks.positions.clear();
  e.scenario.trucks.share = 1.5;
  CHECK_THROWS_WITH(validate(e, "t"), Catch::Contains("trucks.share"));
  e.scenario.trucks.share = 0.4;
  CHECK_NOTHROW(validate(e, "t"));
  // A share with positions given: a field of the other mode.
  e.scenario.trucks.positions = {2};
  CHECK_THROWS_WITH(validate(e, "t"), Catch::Contains("trucks.positions is used only with"));
  e.scenario.trucks.positions.clear();
  // Importance sampling tilts each follower over its own class's pmf: the same number of values.
  e.scenario.sampling.method = SamplingMethod::importance;
  e.scenario.sampling.proposal = ProposalKind::tilt;
  e.scenario.trucks.decel.count = 9;
  CHECK_THROWS_WITH(validate(e, "t"), Catch::Contains("trucks.pmf"));
  e.scenario.trucks.decel.count = 11;
  CHECK_NOTHROW(validate(e, "t"));
  // The trucks' decelerations bound speeds like the cars'.
  e.scenario.trucks.decel.upper_mps2 = 1e7;
  CHECK_THROWS_WITH(validate(e, "t"), Catch::Contains("trucks.pmf"));
}
