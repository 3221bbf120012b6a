// The early exit (kernel/horizon_bound.h) is sound: every per-sample outcome (flags, impact speeds
// bit for bit, collision steps) equals the full-horizon run's, and it does stop most samples early.
#include <catch2/catch.hpp>
#include <cstring>
#include <string>
#include <vector>

#include "core/parallel.h"
#include "kernel/batch_kernel.h"
#include "kernel/horizon_bound.h"

using namespace platoon;

namespace {

struct Case {
  std::string name;
  Scenario scenario;
  double D0;
  int samples;
};

struct Run {
  std::vector<SampleOutcome> outcomes;
  std::int64_t sample_steps = 0;
  bool completed = true;
};

Run run(const Case& c, int lanes) {
  BatchKernel kernel(c.scenario, c.D0, 1, lanes);
  Run out;
  for (int first = 0; first < c.samples; first += lanes) {
    const int count = std::min(lanes, c.samples - first);
    out.completed = out.completed && kernel.run(static_cast<std::uint64_t>(first),
                                                count);  // (Catch is not thread-safe)
    for (int j = 0; j < count; ++j) out.outcomes.push_back(kernel.outcome(j));
    out.sample_steps += kernel.sample_steps();
  }
  return out;
}

bool same_bits(double a, double b) {
  return std::memcmp(&a, &b, sizeof a) == 0;
}

}  // namespace

TEST_CASE("the early exit changes no per-sample outcome and saves most steps at r = 1",
          "[kernel][horizon]") {
  std::vector<Case> cases;
  for (double d : {2.0, 4.0, 6.0})  // the paper's r = 1 points, n = 2000
    for (double D0 : paper_D0_values()) {
      Scenario s;
      s.d_m = d;
      cases.push_back({"paper d=" + std::to_string(d), s, D0, 2000});
    }
  for (int option = 1; option <= 2; ++option)
    for (double d : {2.0, 6.0})
      for (double D0 : {4.75, 7.25, 9.75}) {
        Scenario s;
        s.d_m = d;
        if (option == 1) s.options.integrator = Integrator::exact;
        if (option == 2) s.options.leader_lag = true;
        cases.push_back(
            {(option == 1 ? "exact d=" : "leader_lag d=") + std::to_string(d), s, D0, 1000});
      }
  // How vehicles brake where the proof still applies: the leader's profile (the bound starts once
  // the leader is at rest for good) and trucks with their own pmf but the cars' lag and dead time.
  for (double D0 : {4.75, 7.25, 9.75}) {
    Scenario jerk;
    jerk.d_m = 4;
    jerk.leader.jerk_mps3 = 8;
    jerk.leader.stage_time_s = 0.3;
    jerk.leader.stage_decel_mps2 = 2;
    cases.push_back({"leader jerk 8, staged", jerk, D0, 1000});
    Scenario trucks;
    trucks.d_m = 4;
    trucks.trucks.members = TruckMembers::share;
    trucks.trucks.share = 0.4;
    trucks.trucks.decel.mean_mps2 = 5.5;
    cases.push_back({"trucks share 0.4, their pmf", trucks, D0, 1000});
  }
  for (const Case& c : cases) REQUIRE(HorizonBound::make(c.scenario).applies());

  // Two passes, each over every case on all threads: the switch is global, so it is flipped
  // between the passes only.
  std::vector<Run> full(cases.size()), early(cases.size());
  force_full_horizon(true);
  parallel_for(static_cast<std::int64_t>(cases.size()), 0,
               [&](std::int64_t i) { full[i] = run(cases[i], 64); });
  force_full_horizon(false);
  parallel_for(static_cast<std::int64_t>(cases.size()), 0,
               [&](std::int64_t i) { early[i] = run(cases[i], 100); });

  std::int64_t steps_full = 0, steps_early = 0, collisions = 0;
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const Case& c = cases[i];
    REQUIRE(full[i].completed);
    REQUIRE(early[i].completed);
    REQUIRE(full[i].outcomes.size() == early[i].outcomes.size());
    for (std::size_t j = 0; j < full[i].outcomes.size(); ++j) {
      const SampleOutcome &f = full[i].outcomes[j], &e = early[i].outcomes[j];
      INFO(c.name << " D0 = " << c.D0 << " sample " << j);
      REQUIRE(e.collided == f.collided);
      REQUIRE(e.collision_step == f.collision_step);
      for (std::size_t l = 0; l < f.rv_mps.size(); ++l)
        REQUIRE(same_bits(e.rv_mps[l], f.rv_mps[l]));
      collisions += f.collisions();
    }
    CHECK(full[i].sample_steps == c.scenario.steps() * c.samples);
    steps_full += full[i].sample_steps;
    steps_early += early[i].sample_steps;
  }
  CHECK(collisions > 0);
  const double saved = 1.0 - static_cast<double>(steps_early) / static_cast<double>(steps_full);
  INFO("the early exit ran " << steps_early << " of " << steps_full << " sample-steps (saved "
                             << saved << ")");
  CHECK(saved > 0.5);  // measured: ~0.65 (most r = 1 samples are certified by 15-20 s of 50)
}

TEST_CASE("the early exit applies only where its proof does", "[kernel][horizon]") {
  Scenario s;
  CHECK(HorizonBound::make(s).applies());
  s.options.integrator = Integrator::exact;
  CHECK(HorizonBound::make(s).applies());
  Scenario r2;
  r2.r = 2;
  CHECK_FALSE(HorizonBound::make(r2).applies());
  Scenario none;
  none.coordination = Coordination::none;
  CHECK_FALSE(HorizonBound::make(none).applies());
  Scenario stop;
  stop.options.followers_stop_at_rest = true;
  CHECK_FALSE(HorizonBound::make(stop).applies());
  // The brakes' stages the linear map does not hold: a dead time (the delayed commands are state
  // the map lacks), AEB (not linear), trucks with a lag or dead time of their own.
  Scenario dead;
  dead.brakes.dead_time_s = 0.2;
  CHECK_FALSE(HorizonBound::make(dead).applies());
  Scenario aeb;
  aeb.brakes.aeb_ttc_s = 1;
  CHECK_FALSE(HorizonBound::make(aeb).applies());
  Scenario lag;
  lag.trucks.members = TruckMembers::positions;
  lag.trucks.positions = {3};
  lag.trucks.tau_s = 0.8;
  CHECK_FALSE(HorizonBound::make(lag).applies());
  Scenario truck_dead = lag;
  truck_dead.trucks.tau_s = lag.tau_s;
  truck_dead.trucks.dead_time_s = 0.2;
  CHECK_FALSE(HorizonBound::make(truck_dead).applies());
  truck_dead.trucks.dead_time_s = 0;  // trucks that brake as the cars do, with their own pmf
  CHECK(HorizonBound::make(truck_dead).applies());
}

TEST_CASE("where the proof does not apply the kernel never stops a sample early",
          "[kernel][horizon]") {
  // A dead time or AEB: an early exit certified on the linear map would be unsound (a delayed
  // command or a trigger still to come changes the platoon after the certificate). The kernel
  // runs them over the full horizon whatever the switch says: the same steps and outcomes.
  for (const bool with_aeb : {false, true}) {
    Scenario s;
    s.d_m = 4;
    if (with_aeb)
      s.brakes.aeb_ttc_s = 2;
    else
      s.brakes.dead_time_s = 0.3;
    const Case c{with_aeb ? "AEB 2" : "dead time 0.3", s, 8.25, 512};
    force_full_horizon(true);
    const Run full = run(c, 64);
    force_full_horizon(false);
    const Run early = run(c, 64);
    INFO(c.name);
    CHECK(full.sample_steps == s.steps() * c.samples);
    CHECK(early.sample_steps == full.sample_steps);  // no sample stopped early
    REQUIRE(full.outcomes.size() == early.outcomes.size());
    for (std::size_t j = 0; j < full.outcomes.size(); ++j)
      REQUIRE(early.outcomes[j].collision_step == full.outcomes[j].collision_step);
  }
}

TEST_CASE("the bound of a huge platoon is built without its dense matrix",
          "[kernel][horizon][robust]") {
  // Issue 21: the 3N x 3N map took 2.6 GB at N = 6000 and bad_alloc at N = 100000. Built a block
  // row at a time it needs O(N) memory; this is N = 20000 (28 GB dense) over T = 1 s.
  Scenario s;
  s.followers = 20000;
  s.T_s = 1;
  const HorizonBound b = HorizonBound::make(s);
  REQUIRE(b.applies());
  // A platoon at rest at its standstill places is certified; one follower rolling back towards
  // the next, into a gap of 1 mm, is not.
  const int n = s.followers + 1;
  std::vector<double> x(n), v(n, 0.0), a(n, 0.0), D(n, 9.0), cs(n, 0.0), z;
  for (int i = 0; i < n; ++i) x[i] = -i * s.d_m;
  CHECK(b.certifies(x.data(), v.data(), a.data(), D.data(), cs.data(), 1, z));
  x[n - 2] = x[n - 1] + 0.001;
  v[n - 2] = -1;
  CHECK_FALSE(b.certifies(x.data(), v.data(), a.data(), D.data(), cs.data(), 1, z));
}

TEST_CASE("the early exit changes no outcome of a long platoon", "[kernel][horizon][robust]") {
  // The sparse build against the full horizon beyond the paper's N = 10, where the rows reach
  // every follower within the horizon (the support tracking). N = 20 is still certified early;
  // at N = 60 the termwise bound is too loose to certify anything by 50 s, and must not either.
  for (const int N : {20, 60})
    for (const Integrator integrator : {Integrator::paper, Integrator::exact}) {
      Case c{"N", {}, 8.75, 64};
      c.scenario.followers = N;
      c.scenario.d_m = 3;
      c.scenario.options.integrator = integrator;
      REQUIRE(HorizonBound::make(c.scenario).applies());
      force_full_horizon(true);
      const Run full = run(c, 64);
      force_full_horizon(false);
      const Run early = run(c, 64);
      INFO("N = " << N << ": " << early.sample_steps << " of " << full.sample_steps << " steps");
      REQUIRE(full.outcomes.size() == early.outcomes.size());
      for (std::size_t j = 0; j < full.outcomes.size(); ++j) {
        const SampleOutcome &f = full.outcomes[j], &e = early.outcomes[j];
        REQUIRE(e.collided == f.collided);
        REQUIRE(e.collision_step == f.collision_step);
        for (std::size_t l = 0; l < f.rv_mps.size(); ++l)
          REQUIRE(same_bits(e.rv_mps[l], f.rv_mps[l]));
      }
      if (N == 20) CHECK(early.sample_steps < full.sample_steps);  // it did stop samples early
    }
}
