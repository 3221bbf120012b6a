// The cross-entropy pilot on the batch kernel (issue 34, item 1): its per-link scores against the
// scalar reference's (kernel/cross_entropy.h: score_platoons_reference), platoon by platoon, in
// every kind of scenario a pilot meets (the paper's, what a follower knows, how vehicles brake,
// trucks by share and by position, a scenario in single precision); the proposals the two tune
// agree to rounding; with trucks each follower is tilted over its own class's pmf, and the
// estimate meets exact enumeration within 4 standard errors. Fixed seeds.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "core/pmf.h"
#include "kernel/cross_entropy.h"
#include "kernel/simulate.h"
#include "model/enumeration.h"
#include "model/validate.h"
#include "stats/metrics.h"

using namespace platoon;

namespace {

struct Case {
  std::string name;
  Scenario scenario;
};

Scenario base() {
  Scenario s;
  s.d_m = 3;  // collisions on some links, near misses on others: scores on both sides of 0
  s.T_s = 12;
  return s;
}

std::vector<Case> pilot_cases() {
  std::vector<Case> out;
  const auto add = [&](const std::string& name, auto&& set) {
    Scenario s = base();
    set(s);
    out.push_back({name, s});
  };
  add("the paper's, r = 1", [](Scenario&) {});
  add("r = 3, leader lag, exact integrator", [](Scenario& s) {
    s.r = 3;
    s.options.leader_lag = true;
    s.options.integrator = Integrator::exact;
  });
  add("no coordination", [](Scenario& s) { s.coordination = Coordination::none; });
  add("Gilbert-Elliott loss, latency, beacons, noise, radar period", [](Scenario& s) {
    s.r = 2;
    s.comms.loss = LossModel::gilbert_elliott;
    s.comms.p_gb = 0.1;
    s.comms.p_bg = 0.4;
    s.comms.beacon_s = 0.1;
    s.comms.latency_s = 0.05;
    s.sensors.gap_noise_m = 0.2;
    s.sensors.rel_speed_noise_mps = 0.1;
    s.sensors.period_s = 0.05;
  });
  add("penetration 0.6, lags uniform", [](Scenario& s) {
    s.vehicles.connected = Connectivity::penetration;
    s.vehicles.penetration = 0.6;
    s.vehicles.lag = LagModel::uniform;
    s.vehicles.tau_min_s = 0.2;
    s.vehicles.tau_max_s = 0.6;
  });
  add("leader jerk and stage, dead time, AEB", [](Scenario& s) {
    s.leader.jerk_mps3 = 10;
    s.leader.stage_time_s = 0.3;
    s.leader.stage_decel_mps2 = 3;
    s.brakes.dead_time_s = 0.2;
    s.brakes.aeb_ttc_s = 1.5;
  });
  add("trucks by share 0.4, their own pmf, lag and dead time", [](Scenario& s) {
    s.trucks.members = TruckMembers::share;
    s.trucks.share = 0.4;
    s.trucks.decel.lower_mps2 = 3.75;
    s.trucks.decel.upper_mps2 = 8.75;
    s.trucks.decel.mean_mps2 = 5.75;
    s.trucks.tau_s = 0.7;
    s.trucks.dead_time_s = 0.3;
  });
  add("precision single (the score is kept in double)",
      [](Scenario& s) { s.precision = Precision::single_precision; });
  return out;
}

//! n platoons' support indices, drawn from a fixed linear congruential sequence.
std::vector<int> indices_for(int n, int followers, int count) {
  std::vector<int> out;
  std::uint64_t x = 12345;
  for (int i = 0; i < n * followers; ++i) {
    x = x * 6364136223846793005ull + 1442695040888963407ull;
    out.push_back(static_cast<int>((x >> 33) % static_cast<std::uint64_t>(count)));
  }
  return out;
}

}  // namespace

TEST_CASE("the pilot's kernel scores match the reference's, platoon by platoon and link by link",
          "[kernel][importance][pilot]") {
  for (const Case& c : pilot_cases()) {
    INFO(c.name);
    const Scenario& s = c.scenario;
    const int n = 300;  // more than one batch of the kernel's 256 lanes
    const std::vector<int> idx = indices_for(n, s.followers, s.decel.count);
    const std::vector<double> kernel = score_platoons(s, 8.25, 3, idx, 1);
    const std::vector<double> reference = score_platoons_reference(s, 8.25, 3, idx, 1);
    REQUIRE(kernel.size() == reference.size());
    int collided = 0, missed = 0;
    for (std::size_t k = 0; k < kernel.size(); ++k) {
      INFO("platoon " << k / static_cast<std::size_t>(s.followers) << " link "
                      << k % static_cast<std::size_t>(s.followers) + 1);
      REQUIRE(std::abs(kernel[k] - reference[k]) <= 1e-9 * (1 + std::abs(reference[k])));
      REQUIRE((kernel[k] >= 0) == (reference[k] >= 0));
      (reference[k] >= 0 ? collided : missed) += 1;
    }
    CHECK(collided > 0);  // both sides of 0 were compared
    CHECK(missed > 0);
    // The threads change no bit.
    CHECK(score_platoons(s, 8.25, 3, idx, 2) == kernel);
  }
}

TEST_CASE("the pilot's indices pick D from each follower's class's pmf",
          "[kernel][importance][pilot]") {
  // Trucks whose pmf is a narrow band far below the cars': the same indices give trucks much
  // weaker brakes, so the trucks' links collide where the cars' do not.
  Scenario s = base();
  s.d_m = 6;
  s.trucks.members = TruckMembers::positions;
  s.trucks.positions = {2, 4};
  s.trucks.decel.lower_mps2 = 2;
  s.trucks.decel.upper_mps2 = 3;
  s.trucks.decel.mean_mps2 = 2.5;
  const std::vector<int> idx(static_cast<std::size_t>(50 * s.followers), 5);
  const std::vector<double> got = score_platoons(s, 9.75, 1, idx, 1);
  const std::vector<double> reference = score_platoons_reference(s, 9.75, 1, idx, 1);
  REQUIRE(got.size() == reference.size());
  for (std::size_t k = 0; k < got.size(); ++k)
    REQUIRE(std::abs(got[k] - reference[k]) <= 1e-9 * (1 + std::abs(reference[k])));
  Scenario cars = s;
  cars.trucks = TruckSpec{};
  const std::vector<double> plain = score_platoons(cars, 9.75, 1, idx, 1);
  // Follower 2 is a truck: its link closes more than the cars-only platoon's.
  CHECK(got[1] > plain[1]);
  CHECK(got[1] >= 0);
}

TEST_CASE("the kernel's and the reference's pilots tune the same proposal, to rounding",
          "[kernel][importance][pilot]") {
  for (const Case& c : pilot_cases()) {
    INFO(c.name);
    Scenario s = c.scenario;
    s.d_m = 10;  // a rarer event, so the pilot runs several rounds
    s.sampling.method = SamplingMethod::importance;
    s.sampling.pilot_samples = 600;
    const CrossEntropyResult k = tune_cross_entropy(s, 8.25, 7, 2, nullptr, PilotScorer::kernel);
    const CrossEntropyResult r =
        tune_cross_entropy(s, 8.25, 7, 1, nullptr, PilotScorer::reference);
    REQUIRE(k.table.size() == r.table.size());
    REQUIRE(k.levels.size() == r.levels.size());
    CHECK(k.pilot_samples == r.pilot_samples);
    CHECK(k.reached == r.reached);
    for (std::size_t i = 0; i < k.levels.size(); ++i)
      CHECK(std::abs(k.levels[i] - r.levels[i]) <= 1e-9 * (1 + std::abs(r.levels[i])));
    for (std::size_t i = 0; i < k.table.size(); ++i)
      REQUIRE(std::abs(k.table[i] - r.table[i]) <= 1e-12);
  }
}

TEST_CASE("importance sampling with trucks tilts each follower over its class's pmf",
          "[kernel][importance][pilot][enumeration]") {
  // Trucks at fixed positions, so exact enumeration gives P; the cross-entropy estimate must meet
  // it within 4 standard errors on each of three seeds.
  Scenario s;
  s.followers = 4;
  s.d_m = 12;
  s.T_s = 15;
  s.decel.count = 5;
  s.decel.sigma_mps2 = 0.4;
  s.trucks.members = TruckMembers::positions;
  s.trucks.positions = {2};
  s.trucks.decel.count = 5;
  s.trucks.decel.lower_mps2 = 4.75;
  s.trucks.decel.upper_mps2 = 8.75;
  s.trucks.decel.mean_mps2 = 6.75;
  s.trucks.decel.sigma_mps2 = 0.4;
  s.trucks.tau_s = 0.6;
  const double D0 = 8.25;
  const auto run = [&](SamplingMethod m, std::int64_t n, std::uint64_t seed) {
    Experiment e;
    e.scenario = s;
    e.scenario.sampling.method = m;
    e.D0_mps2 = {D0};
    e.samples = n;
    e.seed = seed;
    resolve_enumeration(e);
    validate(e, "test");
    return summarize(simulate(e).front());
  };
  const Metrics exact = run(SamplingMethod::exact, 0, 1);
  INFO("exact P = " << exact.p_collision.mean);
  REQUIRE(exact.p_collision.mean > 0);
  REQUIRE(exact.p_collision.mean < 1e-3);  // rare enough that the tilt matters
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    const Metrics is = run(SamplingMethod::importance, 4000, seed);
    INFO("seed " << seed << ": P = " << is.p_collision.mean << " se " << is.p_collision.se);
    REQUIRE(is.p_collision.se > 0);
    CHECK(std::abs(is.p_collision.mean - exact.p_collision.mean) <= 4 * is.p_collision.se);
  }
}
