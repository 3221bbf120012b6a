// model/dynamics/aeb_stage.h: automatic emergency braking, triggered when the radar's closing
// speed c > 0 and gap g < ttc c, latched, -D_i through the dead time and the lag, at rest for good;
// an AEB that brakes a car hard can get it rear-ended; its field's rules.
#include "model/dynamics/aeb_stage.h"

#include <catch2/catch.hpp>
#include <cmath>
#include <vector>

#include "kernel/reference.h"
#include "model/validate.h"

using namespace platoon;

TEST_CASE("AEB: the trigger is c > 0 and g < ttc c", "[dynamics][aeb]") {
  CHECK(AebStage::triggers(1.5, 10.0, -8.0));       // closing at 8 m/s, 10 m < 12 m
  CHECK_FALSE(AebStage::triggers(1.5, 13.0, -8.0));  // 13 m > 12 m
  CHECK_FALSE(AebStage::triggers(1.5, 1.0, 0.0));    // not closing
  CHECK_FALSE(AebStage::triggers(1.5, 1.0, 2.0));    // opening
  CHECK(AebStage::command(true, -2.0, 8.0) == -8.0);
  CHECK(AebStage::command(false, -2.0, 8.0) == -2.0);
  Scenario s;
  CHECK(AebStage::make(s).identity());
  s.brakes.aeb_ttc_s = 2;
  CHECK(AebStage::make(s).on());
  s.coordination = Coordination::none;
  CHECK(AebStage::make(s).identity());  // moot without coordination
}

TEST_CASE("AEB: a triggered follower brakes at -D_i to rest and stays there", "[dynamics][aeb]") {
  Scenario s;
  s.followers = 1;
  s.d_m = 3;
  s.T_s = 12;
  s.brakes.aeb_ttc_s = 3;
  std::vector<double> a, v;
  ReferenceHooks hooks;
  hooks.observer = [&](std::int64_t, const auto&, const auto& speed, const auto& acc) {
    v.push_back(speed[1]);
    a.push_back(acc[1]);
  };
  const FollowerParams f{6.0, s.tau_s, true};
  reference_run(s, 9.0, {f}, 1, 0, hooks);
  // The law alone would brake gently at first; once triggered the lag approaches -D = -6.
  double most = 0;
  for (double x : a) most = std::min(most, x);
  CHECK(most < -5.5);
  // At rest for good, with a = 0, once stopped.
  std::size_t stop = 0;
  while (stop < v.size() && v[stop] > 0) ++stop;
  REQUIRE(stop < v.size());
  for (std::size_t k = stop; k < v.size(); ++k) {
    CHECK(v[k] == 0.0);
    CHECK(a[k] == 0.0);
  }
}

TEST_CASE("AEB: a car that brakes hard can be rear-ended by the one behind", "[dynamics][aeb]") {
  // Follower 1 has strong brakes and a tight AEB, follower 2 weak ones: without AEB follower 1
  // follows the leader gently and nothing collides; with it follower 1 brakes at its full 9.75 and
  // follower 2 (4.75) runs into it. The collision AEB causes is the pair (2, 1).
  Scenario s;
  s.followers = 2;
  s.d_m = 4;
  s.T_s = 20;
  const std::vector<FollowerParams> f{{9.75, s.tau_s, true}, {4.75, s.tau_s, true}};
  const SampleOutcome off = reference_run(s, 4.75, f, 1, 0);
  s.brakes.aeb_ttc_s = 2.5;
  const SampleOutcome on = reference_run(s, 4.75, f, 1, 0);
  CHECK_FALSE(off.collided[1]);
  CHECK(on.collided[1]);
  CHECK_FALSE(on.collided[0]);
}

TEST_CASE("AEB: its field's rules", "[dynamics][aeb][validate]") {
  Experiment e;
  for (double bad : {-1.0, std::nan(""), HUGE_VAL}) {
    e.scenario.brakes.aeb_ttc_s = bad;
    INFO(bad);
    CHECK_THROWS_WITH(validate(e, "t"), Catch::Contains("brakes.aeb_ttc"));
  }
  e.scenario.brakes.aeb_ttc_s = 1e300;  // triggers whenever a follower closes in: allowed
  CHECK_NOTHROW(validate(e, "t"));
}
