#include <cmath>

#include <catch2/catch.hpp>

#include "kernel/reference.h"

using namespace platoon;

TEST_CASE("the paper's leader brakes at D0 to rest and stays there", "[leader]") {
  Scenario s;
  s.followers = 1;
  s.coordination = Coordination::none;
  s.d_m = 1000;  // far apart: no collision in this test
  s.T_s = 5.0;
  const double D0 = 8.0;
  std::vector<double> v0s, a0s, x0s;
  reference_platoon(s, D0, {9.75}, [&](std::int64_t, const auto& x, const auto& v, const auto& a) {
    x0s.push_back(x[0]);
    v0s.push_back(v[0]);
    a0s.push_back(a[0]);
  });
  // v0 = 25 - 8 * 0.01 k until it would go below zero: 313 steps (25/0.08 = 312.5).
  CHECK(v0s[0] == Approx(25 - 0.08).epsilon(1e-14));
  CHECK(v0s[311] == Approx(25 - 0.08 * 312).epsilon(1e-9));
  CHECK(v0s[312] == 0.0);  // max(0, 0.04 - 0.08)
  for (std::size_t k = 312; k < v0s.size(); ++k) {
    REQUIRE(v0s[k] == 0.0);
    REQUIRE(a0s[k] == 0.0);
    REQUIRE(x0s[k] == x0s[312]);
  }
  // Euler positions: x0 = h * sum of speeds 25, 24.92, ..., 0.04.
  double dist = 0;
  for (int k = 0; k <= 312; ++k) dist += 0.01 * (25 - 0.08 * k);
  CHECK(x0s.back() == Approx(dist).epsilon(1e-12));
}

TEST_CASE("a collision freezes both vehicles of the pair, and a chain collision follows", "[collision]") {
  // Three vehicles, no coordination: the leader brakes hard (9.75), follower 1 weakly (4.75), so
  // follower 1 hits the leader; follower 2 (9.75) then hits the frozen follower 1.
  Scenario s;
  s.followers = 2;
  s.coordination = Coordination::none;
  s.d_m = 2;
  s.hw_s = 0;  // a 2 m gap, so that follower 2 reaches the wreck ahead
  s.T_s = 20;
  std::int64_t k_hit1 = -1;
  std::vector<double> x_at_hit, x_end, v_end, a_end;
  const SampleOutcome out =
      reference_platoon(s, 9.75, {4.75, 9.75}, [&](std::int64_t k, const auto& x, const auto& v, const auto& a) {
        if (k_hit1 < 0 && x[1] >= x[0]) {
          k_hit1 = k;
          x_at_hit = x;
        } else if (k_hit1 >= 0) {
          // From the step after the hit on: vehicles 0 and 1 frozen.
          REQUIRE(v[0] == 0.0);
          REQUIRE(v[1] == 0.0);
          REQUIRE(a[0] == 0.0);
          REQUIRE(a[1] == 0.0);
          REQUIRE(x[0] == x_at_hit[0]);
          REQUIRE(x[1] == x_at_hit[1]);
        }
        x_end = x;
        v_end = v;
        a_end = a;
      });
  REQUIRE(k_hit1 > 0);
  REQUIRE(out.collided == std::vector<int>{1, 1});
  CHECK(out.rv_mps[0] > 0.0);
  CHECK(out.rv_mps[1] > 0.0);
  CHECK(out.collisions() == 2);
  CHECK(out.severity() == Approx((out.rv_mps[0] + out.rv_mps[1]) / 2));
  // Once follower 2 hit follower 1 (frozen, v = 0), it is frozen too.
  CHECK(v_end[2] == 0.0);
  CHECK(x_end[2] >= x_end[1]);
}

TEST_CASE("followers_stop_at_rest keeps a stopped follower from moving backwards", "[options]") {
  Scenario s;
  s.followers = 1;
  s.coordination = Coordination::none;
  s.d_m = 1000;
  s.T_s = 10;
  double v_min_paper = 0, v_min_stop = 0;
  reference_platoon(s, 6.0, {9.0}, [&](std::int64_t, const auto&, const auto& v, const auto&) {
    v_min_paper = std::min(v_min_paper, v[1]);
  });
  s.options.followers_stop_at_rest = true;
  reference_platoon(s, 6.0, {9.0}, [&](std::int64_t, const auto&, const auto& v, const auto&) {
    v_min_stop = std::min(v_min_stop, v[1]);
  });
  CHECK(v_min_paper < -10);   // the paper's algorithm: brakes drive the car backwards
  CHECK(v_min_stop == 0.0);
}

TEST_CASE("leader_lag: the leader's deceleration builds up through the lag", "[options]") {
  Scenario s;
  s.followers = 1;
  s.d_m = 1000;
  s.T_s = 0.02;
  s.options.leader_lag = true;
  std::vector<double> a0;
  reference_platoon(s, 8.0, {9.0}, [&](std::int64_t, const auto&, const auto&, const auto& a) { a0.push_back(a[0]); });
  REQUIRE(a0.size() == 2);
  CHECK(a0[0] < 0.0);
  CHECK(a0[0] > -8.0 * 0.03);  // about -8 * h / tau = -0.16 after one step
  CHECK(a0[1] < a0[0]);
}
