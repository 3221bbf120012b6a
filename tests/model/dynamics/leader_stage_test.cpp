// model/dynamics/leader_stage.h: the leader's profile (a jerk limit from the cruise's 0, staged
// braking), what the reference's leader does with it (its acceleration step by step, at rest for
// good once stopped, through the lag with leader_lag), and its fields' rules.
#include "model/dynamics/leader_stage.h"

#include <catch2/catch.hpp>
#include <cmath>
#include <vector>

#include "kernel/reference.h"
#include "model/validate.h"

using namespace platoon;

namespace {

//! The leader's acceleration a_0 after each step k = 1..K of one reference run (its a_0[0] first).
std::vector<double> leader_accelerations(const Scenario& s, double D0) {
  std::vector<double> a0;
  ReferenceHooks hooks;
  hooks.observer = [&](std::int64_t, const auto&, const auto&, const auto& a) {
    a0.push_back(a[0]);
  };
  const std::vector<FollowerParams> f(static_cast<std::size_t>(s.followers),
                                      FollowerParams{8.0, s.tau_s, true});
  reference_run(s, D0, f, 1, 0, hooks);
  return a0;
}

Scenario alone() {
  Scenario s;
  s.followers = 1;
  s.d_m = 50;  // nothing collides: the leader is never frozen
  s.T_s = 6;
  return s;
}

}  // namespace

TEST_CASE("leader: the paper's leader is the stage at identity, -D0 from step 0", "[dynamics][leader]") {
  const Scenario s = alone();
  const LeaderStage::Params p = LeaderStage::make(s);
  CHECK(p.identity());
  CHECK(LeaderStage::profile(p, 7.25, 0, 0.0) == -7.25);
  CHECK(LeaderStage::profile(p, 7.25, 40, -7.25) == -7.25);
  const std::vector<double> a = leader_accelerations(s, 7.25);
  // 25 m/s at 7.25 m/s^2: at rest after 345 steps (v = 25 - 0.0725 k), then a = 0 for good.
  for (std::size_t k = 0; k + 1 < a.size(); ++k) {
    INFO("step " << k + 1);
    CHECK((a[k] == -7.25 || a[k] == 0.0));
    if (a[k] == 0.0) CHECK(a[k + 1] == 0.0);
  }
  CHECK(a.back() == 0.0);
}

TEST_CASE("leader: a jerk limit ramps the deceleration by J h per step from 0", "[dynamics][leader]") {
  Scenario s = alone();
  s.leader.jerk_mps3 = 10;  // 0.1 m/s^2 per step of 0.01 s
  const LeaderStage::Params p = LeaderStage::make(s);
  CHECK_FALSE(p.identity());
  CHECK(p.jerk_step_mps2 == Approx(0.1));
  // p[k] = -0.1 (k + 1) until -D0, then -D0.
  double before = 0;
  for (int k = 0; k < 100; ++k) {
    const double now = LeaderStage::profile(p, 5.0, k, before);
    INFO("step " << k);
    CHECK(now == Approx(std::max(-5.0, -0.1 * (k + 1))).margin(1e-12));
    before = now;
  }
  // The reference's leader follows it: after step k its acceleration is p[k].
  const std::vector<double> a = leader_accelerations(s, 5.0);
  CHECK(a[0] == Approx(-0.2));   // p[1]
  CHECK(a[9] == Approx(-1.1));   // p[10]
  CHECK(a[60] == Approx(-5.0));  // p[61] reached -D0 at p[49]
  // A gentler leader stops later: 25 m/s at 5 m/s^2 takes 5 s, plus half the 0.5 s ramp.
  std::size_t stop = 0;
  while (stop < a.size() && a[stop] != 0.0) ++stop;
  CHECK(stop + 1 == Approx(525).margin(2));
}

TEST_CASE("leader: staged braking holds Ds for ts seconds, then D0", "[dynamics][leader]") {
  Scenario s = alone();
  s.leader.stage_time_s = 0.5;
  s.leader.stage_decel_mps2 = 2.0;
  const LeaderStage::Params p = LeaderStage::make(s);
  CHECK(p.stage_steps == 50);
  CHECK(LeaderStage::profile(p, 8.0, 0, 0.0) == -2.0);
  CHECK(LeaderStage::profile(p, 8.0, 49, -2.0) == -2.0);
  CHECK(LeaderStage::profile(p, 8.0, 50, -2.0) == -8.0);
  const std::vector<double> a = leader_accelerations(s, 8.0);
  CHECK(a[48] == -2.0);  // after step 49: p[49]
  CHECK(a[49] == -8.0);  // p[50]
  // With a jerk limit as well, the profile ramps to Ds, then from Ds to D0.
  s.leader.jerk_mps3 = 20;  // 0.2 per step
  const LeaderStage::Params q = LeaderStage::make(s);
  double before = 0;
  std::vector<double> prof;
  for (int k = 0; k < 90; ++k) prof.push_back(before = LeaderStage::profile(q, 8.0, k, before));
  CHECK(prof[0] == Approx(-0.2));
  CHECK(prof[9] == Approx(-2.0));   // reached Ds after 10 steps
  CHECK(prof[49] == Approx(-2.0));  // held to the end of the stage
  CHECK(prof[50] == Approx(-2.2));  // then ramps on
  CHECK(prof[79] == Approx(-8.0));  // reached D0 30 steps later
}

TEST_CASE("leader: with leader_lag the profile goes through the lag", "[dynamics][leader]") {
  Scenario s = alone();
  s.options.leader_lag = true;
  s.leader.jerk_mps3 = 10;
  const std::vector<double> lagged = leader_accelerations(s, 6.0);
  s.leader.jerk_mps3 = 0;
  const std::vector<double> step = leader_accelerations(s, 6.0);
  // The lag of a ramp lags the lag of a step: less deceleration early, the same at the end (0).
  CHECK(lagged[0] > step[0]);
  CHECK(lagged[30] > step[30]);
  CHECK(lagged[30] < 0);
  CHECK(lagged.back() == 0.0);
}

TEST_CASE("leader: its fields' rules", "[dynamics][leader][validate]") {
  Experiment e;
  e.scenario.leader.jerk_mps3 = -1;
  CHECK_THROWS_WITH(validate(e, "t"), Catch::Contains("leader.jerk"));
  e.scenario.leader.jerk_mps3 = std::nan("");
  CHECK_THROWS_WITH(validate(e, "t"), Catch::Contains("leader.jerk"));
  e.scenario.leader.jerk_mps3 = 0;
  e.scenario.leader.stage_time_s = 0.015;  // not a multiple of h
  CHECK_THROWS_WITH(validate(e, "t"), Catch::Contains("leader.stage_time"));
  e.scenario.leader.stage_time_s = 60;  // beyond T
  CHECK_THROWS_WITH(validate(e, "t"), Catch::Contains("leader.stage_time"));
  e.scenario.leader.stage_time_s = 0.5;
  e.scenario.leader.stage_decel_mps2 = -2;
  CHECK_THROWS_WITH(validate(e, "t"), Catch::Contains("leader.stage_decel"));
  e.scenario.leader.stage_decel_mps2 = 1e9;  // a deceleration beyond the speed bound
  CHECK_THROWS_WITH(validate(e, "t"), Catch::Contains("leader.stage_decel"));
  e.scenario.leader.stage_decel_mps2 = 3;
  CHECK_NOTHROW(validate(e, "t"));
  e.scenario.leader.jerk_mps3 = 1e300;  // a jerk limit beyond every deceleration: no limit at all
  CHECK_NOTHROW(validate(e, "t"));
}
