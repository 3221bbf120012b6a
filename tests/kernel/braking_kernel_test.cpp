// How vehicles brake (model/dynamics/stages.h) in the kernel's step body against the scalar
// reference, sample by sample: the leader's profile, the dead time, AEB and trucks, each alone,
// together, on the ideal feed and beside what a follower knows (loss, latency, noise, a radar
// period, a mixed platoon, lags drawn per vehicle), r = 1..4, both integrators and the options;
// every ISA the same bits in double and in float; each stage changes the platoon (the comparison
// is not between two copies of the paper's), and at identity it changes nothing.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <string>
#include <vector>

#include "kernel/batch_kernel.h"
#include "kernel/reference.h"

using namespace platoon;

namespace {

struct Mode {
  std::string name;
  Scenario scenario;
};

Scenario base(int r) {
  Scenario s;
  s.r = r;
  s.d_m = 2;   // many collisions, so flags and impact speeds are really exercised
  s.T_s = 15;  // the collisions of d = 2 happen well before
  return s;
}

void trucks_by_share(Scenario& s, double share) {
  s.trucks.members = TruckMembers::share;
  s.trucks.share = share;
  s.trucks.decel.lower_mps2 = 3.75;  // weaker brakes than the cars'
  s.trucks.decel.upper_mps2 = 8.75;
  s.trucks.decel.mean_mps2 = 5.75;
  s.trucks.tau_s = 0.7;
  s.trucks.dead_time_s = 0.3;
}

//! Every braking mode at r = 1..4 (r <= N).
std::vector<Mode> braking_modes() {
  std::vector<Mode> out;
  const auto add = [&](const std::string& name, auto&& set) {
    for (int r = 1; r <= 4; ++r) {
      Scenario s = base(r);
      set(s);
      if (r > s.followers) continue;
      out.push_back({name + " r=" + std::to_string(r), s});
    }
  };
  // The stages alone, on the ideal feed.
  add("leader jerk 10", [](Scenario& s) { s.leader.jerk_mps3 = 10; });
  add("leader staged 3 m/s^2 for 0.4 s", [](Scenario& s) {
    s.leader.stage_time_s = 0.4;
    s.leader.stage_decel_mps2 = 3;
  });
  add("leader jerk 5 staged 2 for 0.3 s, leader lag, exact", [](Scenario& s) {
    s.leader.jerk_mps3 = 5;
    s.leader.stage_time_s = 0.3;
    s.leader.stage_decel_mps2 = 2;
    s.options.leader_lag = true;
    s.options.integrator = Integrator::exact;
  });
  add("dead time 0.2", [](Scenario& s) { s.brakes.dead_time_s = 0.2; });
  add("dead time 0.37, exact", [](Scenario& s) {
    s.brakes.dead_time_s = 0.37;
    s.options.integrator = Integrator::exact;
  });
  add("AEB 1.5", [](Scenario& s) { s.brakes.aeb_ttc_s = 1.5; });
  add("AEB 3 dead time 0.1 stop at rest", [](Scenario& s) {
    s.brakes.aeb_ttc_s = 3;
    s.brakes.dead_time_s = 0.1;
    s.options.followers_stop_at_rest = true;
  });
  add("trucks by share 0.4 (pmf, lag, dead time)", [](Scenario& s) { trucks_by_share(s, 0.4); });
  add("trucks at 2 and 5, pmf only", [](Scenario& s) {
    s.trucks.members = TruckMembers::positions;
    s.trucks.positions = {2, 5};
    s.trucks.decel.lower_mps2 = 2.75;
    s.trucks.decel.upper_mps2 = 5.75;
    s.trucks.decel.mean_mps2 = 4;
  });
  add("trucks at 3, dead time only (the cars' 0.1)", [](Scenario& s) {
    s.trucks.members = TruckMembers::positions;
    s.trucks.positions = {3};
    s.trucks.dead_time_s = 0.4;
    s.brakes.dead_time_s = 0.1;
  });
  add("all brakes, stop at rest, leader lag", [](Scenario& s) {
    trucks_by_share(s, 0.3);
    s.leader.jerk_mps3 = 12;
    s.brakes.dead_time_s = 0.15;
    s.brakes.aeb_ttc_s = 2;
    s.options.followers_stop_at_rest = true;
    s.options.leader_lag = true;
  });
  // Without coordination: the dead time delays -D_i, AEB is moot.
  for (const char* name : {"none: dead time 0.3", "none: trucks share 0.5"}) {
    Scenario s = base(1);
    s.coordination = Coordination::none;
    if (name[6] == 'd')
      s.brakes.dead_time_s = 0.3;
    else
      trucks_by_share(s, 0.5);
    out.push_back({name, s});
  }
  // Beside what a follower knows.
  add("AEB 1.5 noise 0.3/0.2 radar period 0.05", [](Scenario& s) {
    s.brakes.aeb_ttc_s = 1.5;
    s.sensors.gap_noise_m = 0.3;
    s.sensors.rel_speed_noise_mps = 0.2;
    s.sensors.period_s = 0.05;
  });
  add("dead time 0.2 beacon 0.1 latency 0.05 bernoulli 0.2", [](Scenario& s) {
    s.brakes.dead_time_s = 0.2;
    s.comms.beacon_s = 0.1;
    s.comms.latency_s = 0.05;
    s.comms.loss = LossModel::bernoulli;
    s.comms.loss_p = 0.2;
  });
  add("trucks share 0.3 penetration 0.7 AEB 2 jerk 8", [](Scenario& s) {
    trucks_by_share(s, 0.3);
    s.vehicles.connected = Connectivity::penetration;
    s.vehicles.penetration = 0.7;
    s.brakes.aeb_ttc_s = 2;
    s.leader.jerk_mps3 = 8;
  });
  add("trucks share 0.5 lags uniform (cars)", [](Scenario& s) {
    trucks_by_share(s, 0.5);
    s.vehicles.lag = LagModel::uniform;
    s.vehicles.tau_min_s = 0.2;
    s.vehicles.tau_max_s = 0.6;
  });
  add("everything", [](Scenario& s) {
    trucks_by_share(s, 0.3);
    s.leader.jerk_mps3 = 10;
    s.leader.stage_time_s = 0.2;
    s.leader.stage_decel_mps2 = 2.5;
    s.brakes.dead_time_s = 0.2;
    s.brakes.aeb_ttc_s = 1.8;
    s.comms.loss = LossModel::gilbert_elliott;
    s.comms.p_gb = 0.1;
    s.comms.p_bg = 0.4;
    s.comms.on_loss = OnLoss::degrade;
    s.comms.max_age_s = 0.2;
    s.comms.compensation = Compensation::kinematic;
    s.comms.beacon_s = 0.02;
    s.comms.latency_s = 0.06;
    s.sensors.gap_noise_m = 0.2;
    s.sensors.rel_speed_noise_mps = 0.1;
    s.sensors.period_s = 0.03;
    s.vehicles.connected = Connectivity::penetration;
    s.vehicles.penetration = 0.8;
    s.options.integrator = Integrator::exact;
  });
  return out;
}

//! The scenario without the braking stages: the paper's leader, brakes and one class.
Scenario without_braking(Scenario s) {
  s.leader = LeaderProfileSpec{};
  s.brakes = BrakeSpec{};
  s.trucks = TruckSpec{};
  return s;
}

}  // namespace

TEST_CASE("the step body matches the reference in every braking mode, on every feed",
          "[kernel][braking]") {
  const int samples = 192, lanes = 64;
  int mode_index = 0;
  for (const Mode& m : braking_modes()) {
    const Pmf pmf(m.scenario.decel);
    const double D0 = mode_index++ % 2 ? 9.25 : 6.75;
    BatchKernel kernel(m.scenario, D0, 11, lanes);
    const Scenario plain = without_braking(m.scenario);
    INFO(m.name << " D0 = " << D0);
    int collisions = 0, changed = 0;
    for (int first = 0; first < samples; first += lanes) {
      REQUIRE(kernel.run(static_cast<std::uint64_t>(first), lanes));
      for (int j = 0; j < lanes; ++j) {
        const auto sample = static_cast<std::uint64_t>(first + j);
        const SampleOutcome ref = reference_sample(m.scenario, pmf, D0, 11, sample);
        const SampleOutcome got = kernel.outcome(j);
        INFO("sample " << sample);
        REQUIRE(got.collided == ref.collided);
        REQUIRE(got.collision_step == ref.collision_step);
        for (std::size_t l = 0; l < ref.rv_mps.size(); ++l)
          REQUIRE(std::abs(got.rv_mps[l] - ref.rv_mps[l]) <= 1e-9);
        collisions += ref.collisions();
        changed += reference_sample(plain, pmf, D0, 11, sample).collision_step != ref.collision_step;
      }
    }
    CHECK(collisions > 0);  // the comparison saw collisions, not only empty outcomes
    CHECK(changed > 0);     // and the stages changed the platoon
  }
}

TEST_CASE("every ISA gives the same bits in every braking mode, in double and in single",
          "[kernel][braking][isa]") {
  const auto isas = available_kernel_isas();
  std::vector<Mode> modes = braking_modes();
  for (const Mode& m : braking_modes()) {
    Mode single = m;
    single.name += ", single";
    single.scenario.precision = Precision::single_precision;
    modes.push_back(single);
  }
  for (const Mode& m : modes) {
    std::vector<SampleOutcome> first_isa;
    for (const char* isa : isas) {
      force_kernel_isa(isa);
      BatchKernel kernel(m.scenario, 8.25, 3, 40);  // 40: not a multiple of the vector width
      REQUIRE(kernel.run(100, 37));
      for (int j = 0; j < 37; ++j) {
        const SampleOutcome o = kernel.outcome(j);
        if (isa == isas.front()) {
          first_isa.push_back(o);
        } else {
          INFO(m.name << " isa " << isa << " lane " << j);
          REQUIRE(o.collided == first_isa[j].collided);
          REQUIRE(o.rv_mps == first_isa[j].rv_mps);  // bit for bit
          REQUIRE(o.collision_step == first_isa[j].collision_step);
        }
      }
    }
    force_kernel_isa("");
  }
}

TEST_CASE("the braking stages at identity change no bit", "[kernel][braking]") {
  // Each stage switched on in a way that changes nothing must give the paper's platoon bit for
  // bit, on the ideal and a measured feed, in double and in single: trucks that are cars (the
  // cars' pmf, lag and dead time), a share of 0, a stage of 0 s, a jerk limit no deceleration
  // reaches in one step.
  for (const bool measured : {false, true})
    for (const Precision precision : {Precision::double_precision, Precision::single_precision})
      for (int r = 1; r <= 3; ++r) {
        Scenario plain = base(r);
        plain.precision = precision;
        if (measured) plain.comms.beacon_s = 0.05;
        std::vector<std::pair<std::string, Scenario>> twins;
        Scenario cars = plain;
        cars.trucks.members = TruckMembers::positions;
        cars.trucks.positions = {1, 3, 4};
        twins.push_back({"trucks that are cars", cars});
        Scenario none = plain;
        none.trucks.members = TruckMembers::share;
        twins.push_back({"a share of 0", none});
        Scenario stage = plain;
        stage.leader.stage_decel_mps2 = 3;  // with stage_time 0: no stage
        twins.push_back({"a stage of 0 s", stage});
        Scenario jerk = plain;
        jerk.leader.jerk_mps3 = 1e6;  // 1e4 m/s^2 per step: the step to -D0 at once
        twins.push_back({"a jerk limit never reached", jerk});
        for (const auto& [name, twin] : twins) {
          INFO(name << " r = " << r << (measured ? " measured" : " ideal") << " "
                    << (precision == Precision::single_precision ? "single" : "double"));
          BatchKernel a(plain, 8.75, 2, 64), b(twin, 8.75, 2, 64);
          REQUIRE(a.run(0, 64));
          REQUIRE(b.run(0, 64));
          int collisions = 0;
          for (int j = 0; j < 64; ++j) {
            const SampleOutcome x = a.outcome(j), y = b.outcome(j);
            REQUIRE(x.collided == y.collided);
            REQUIRE(x.rv_mps == y.rv_mps);
            REQUIRE(x.collision_step == y.collision_step);
            collisions += x.collisions();
          }
          CHECK(collisions > 0);
        }
      }
}

TEST_CASE("the braking stages: a batch of several blocks and partial ones match the reference",
          "[kernel][braking]") {
  // Blocks of one vector of lanes, the last partial, and the dead time's ring and the AEB latch
  // of a block started afresh for every block: the outcomes of a wide batch and of narrow ones
  // are the reference's.
  Scenario s = base(2);
  trucks_by_share(s, 0.3);
  s.brakes.aeb_ttc_s = 2;
  s.leader.jerk_mps3 = 10;
  const Pmf pmf(s.decel);
  for (const Precision precision : {Precision::double_precision, Precision::single_precision}) {
    s.precision = precision;
    const int wide = 5 * kMaxBlockLanes + 7, narrow = 11;
    BatchKernel w(s, 8.25, 9, wide), n(s, 8.25, 9, narrow);
    REQUIRE(w.run(0, wide));
    for (int first = 0; first < wide; first += narrow) {
      const int count = std::min(narrow, wide - first);
      REQUIRE(n.run(static_cast<std::uint64_t>(first), count));
      for (int j = 0; j < count; ++j) {
        const SampleOutcome a = w.outcome(first + j), b = n.outcome(j);
        INFO("sample " << first + j);
        REQUIRE(a.collided == b.collided);
        REQUIRE(a.rv_mps == b.rv_mps);
        REQUIRE(a.collision_step == b.collision_step);
        if (precision == Precision::double_precision) {
          const SampleOutcome ref =
              reference_sample(s, pmf, 8.25, 9, static_cast<std::uint64_t>(first + j));
          REQUIRE(a.collision_step == ref.collision_step);
        }
      }
    }
  }
}
