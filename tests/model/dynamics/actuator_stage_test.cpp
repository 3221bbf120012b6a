// model/dynamics/actuator_stage.h: the brakes' dead time, a pure delay of D = theta / h steps
// before the lag (the commands of the last D steps kept, 0 before t = 0); what the reference's
// followers do with it, with and without coordination; its field's rules.
#include "model/dynamics/actuator_stage.h"

#include <catch2/catch.hpp>
#include <cmath>
#include <vector>

#include "kernel/reference.h"
#include "model/validate.h"

using namespace platoon;

namespace {

//! Follower `i`'s acceleration after each step k = 1..K of one reference run.
std::vector<double> accelerations(const Scenario& s, int i, double D0 = 7.0) {
  std::vector<double> out;
  ReferenceHooks hooks;
  hooks.observer = [&](std::int64_t, const auto&, const auto&, const auto& a) {
    out.push_back(a[static_cast<std::size_t>(i)]);
  };
  std::vector<FollowerParams> f(static_cast<std::size_t>(s.followers),
                                FollowerParams{8.0, s.tau_s, true});
  for (FollowerParams& p : f) p.dead_steps = ActuatorStage::make(s).dead_steps;
  reference_run(s, D0, f, 1, 0, hooks);
  return out;
}

}  // namespace

TEST_CASE("dead time: the delay gives back each command D pushes later, 0 before", "[dynamics][actuator]") {
  ActuatorStage::Delay none(0);
  CHECK(none.push(-3.0) == -3.0);
  ActuatorStage::Delay three(3);
  std::vector<double> out;
  for (int k = 0; k < 8; ++k) out.push_back(three.push(-1.0 - k));
  CHECK(out == std::vector<double>{0, 0, 0, -1, -2, -3, -4, -5});
  Scenario s;
  s.brakes.dead_time_s = 0.3;
  const ActuatorStage::Params p = ActuatorStage::make(s);
  CHECK(p.dead_steps == 30);
  CHECK(p.truck_dead_steps == 30);  // without trucks every follower has the cars' dead time
  CHECK(p.slots() == 31);
  CHECK_FALSE(p.identity());
  s.trucks.members = TruckMembers::share;
  s.trucks.share = 0.2;
  s.trucks.dead_time_s = 0.5;
  CHECK(ActuatorStage::make(s).truck_dead_steps == 50);
  CHECK(ActuatorStage::make(s).per_class());
  CHECK(ActuatorStage::make(Scenario{}).identity());
}

TEST_CASE("dead time: a coordinated follower's lag integrates the command of D steps ago",
          "[dynamics][actuator]") {
  Scenario s;
  s.followers = 2;
  s.d_m = 30;
  s.T_s = 3;
  const std::vector<double> prompt = accelerations(s, 1);
  s.brakes.dead_time_s = 0.25;  // 25 steps
  const std::vector<double> late = accelerations(s, 1);
  // The lag sees 0 for the first 25 steps: the follower cruises, then brakes as the prompt one
  // did, 25 steps later (not the same values: it reacts to a leader that is further ahead then).
  for (int k = 0; k < 25; ++k) CHECK(late[static_cast<std::size_t>(k)] == 0.0);
  CHECK(late[25] < 0.0);
  CHECK(prompt[0] < 0.0);
  // Its first braking step integrates the prompt follower's first command from a = 0.
  CHECK(late[25] == Approx(prompt[0]).epsilon(1e-12));
}

TEST_CASE("dead time: without coordination a follower brakes at -D_i from step D on",
          "[dynamics][actuator]") {
  Scenario s;
  s.coordination = Coordination::none;
  s.followers = 1;
  s.d_m = 30;
  s.T_s = 2;
  s.brakes.dead_time_s = 0.4;
  std::vector<double> v;
  ReferenceHooks hooks;
  hooks.observer = [&](std::int64_t, const auto&, const auto& speed, const auto&) {
    v.push_back(speed[1]);
  };
  FollowerParams f{8.0, s.tau_s, true};
  f.dead_steps = 40;
  reference_run(s, 7.0, {f}, 1, 0, hooks);
  for (int k = 0; k < 40; ++k) CHECK(v[static_cast<std::size_t>(k)] == 25.0);  // cruising
  CHECK(v[40] == Approx(25.0 - 0.08));  // braking at -8 from step 40
}

TEST_CASE("dead time: its field's rules", "[dynamics][actuator][validate]") {
  Experiment e;
  for (double bad : {-0.1, 0.015, 51.0, std::nan("")}) {
    e.scenario.brakes.dead_time_s = bad;
    INFO(bad);
    CHECK_THROWS_WITH(validate(e, "t"), Catch::Contains("brakes.dead_time"));
  }
  e.scenario.brakes.dead_time_s = 0.5;
  CHECK_NOTHROW(validate(e, "t"));
  // The ring it needs is bounded: (D + 1) commands of N + 1 vehicles per lane.
  e.scenario.followers = 100000;
  e.scenario.brakes.dead_time_s = 20;
  CHECK_THROWS_WITH(validate(e, "t"), Catch::Contains("brakes.dead_time") && Catch::Contains("at most"));
}
