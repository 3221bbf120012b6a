// The kernel's measured feeds (kernel/kernel_config.h, kernel/law_lanes.inc) against the scalar
// reference in every feature and in combinations, r = 1..4; every ISA the same bits; the ideal
// channel keeps the ideal feed and, through the measured one, the same outcomes.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "kernel/batch_kernel.h"
#include "kernel/reference.h"
#include "model/radar_noise.h"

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

std::vector<Mode> informed_modes() {
  std::vector<Mode> out;
  const auto add = [&](const std::string& name, auto&& set) {
    for (int r = 1; r <= 4; ++r) {
      Scenario s = base(r);
      set(s);
      out.push_back({name + " r=" + std::to_string(r), s});
    }
  };
  add("lag uniform", [](Scenario& s) {
    s.vehicles.lag = LagModel::uniform;
    s.vehicles.tau_min_s = 0.2;
    s.vehicles.tau_max_s = 0.6;
  });
  add("noise", [](Scenario& s) {
    s.sensors.gap_noise_m = 0.3;
    s.sensors.rel_speed_noise_mps = 0.2;
  });
  add("noise, odd N", [](Scenario& s) {  // the last follower has half a draw of its own
    s.followers = 7;
    s.sensors.gap_noise_m = 0.3;
    s.sensors.rel_speed_noise_mps = 0.2;
  });
  add("gap noise only, exact integrator", [](Scenario& s) {
    s.sensors.gap_noise_m = 0.5;
    s.options.integrator = Integrator::exact;
  });
  add("penetration 0.6", [](Scenario& s) {
    s.vehicles.connected = Connectivity::penetration;
    s.vehicles.penetration = 0.6;
  });
  add("list", [](Scenario& s) {
    s.vehicles.connected = Connectivity::list;
    s.vehicles.connected_list = {1, 2, 4, 5, 7, 9};
  });
  // N = r: no follower behind the r-th, so every row is a front one with its own count of terms
  // (informed_followers moves the followers with r terms in one call, the front ones one by one).
  add("N = r, lag uniform, beacon 0.1", [](Scenario& s) {
    s.followers = s.r;
    s.vehicles.lag = LagModel::uniform;
    s.vehicles.tau_min_s = 0.2;
    s.vehicles.tau_max_s = 0.6;
    s.comms.beacon_s = 0.1;
  });
  add("beacon 0.1", [](Scenario& s) { s.comms.beacon_s = 0.1; });
  add("latency 0.05", [](Scenario& s) { s.comms.latency_s = 0.05; });
  // Latencies that are not a multiple of the beacon period: messages of several beacons are in
  // flight at once (L < B: the one sent at the last beacon and the one before it).
  add("beacon 0.1 latency 0.05", [](Scenario& s) {
    s.comms.beacon_s = 0.1;
    s.comms.latency_s = 0.05;
  });
  add("beacon 0.1 latency 0.15", [](Scenario& s) {
    s.comms.beacon_s = 0.1;
    s.comms.latency_s = 0.15;
  });
  add("beacon 0.03 latency 0.07 bernoulli 0.2", [](Scenario& s) {
    s.comms.beacon_s = 0.03;
    s.comms.latency_s = 0.07;
    s.comms.loss = LossModel::bernoulli;
    s.comms.loss_p = 0.2;
  });
  add("beacon 0.05 latency 0.12 degrade 0.1 kinematic", [](Scenario& s) {
    s.comms.beacon_s = 0.05;
    s.comms.latency_s = 0.12;
    s.comms.on_loss = OnLoss::degrade;
    s.comms.max_age_s = 0.1;
    s.comms.compensation = Compensation::kinematic;
  });
  // Fresh delayed messages advanced by their age: once per sender and step (advance_messages).
  add("beacon 0.05 latency 0.08 kinematic", [](Scenario& s) {
    s.comms.beacon_s = 0.05;
    s.comms.latency_s = 0.08;
    s.comms.compensation = Compensation::kinematic;
  });
  add("bernoulli 0.3 hold", [](Scenario& s) {
    s.comms.loss = LossModel::bernoulli;
    s.comms.loss_p = 0.3;
  });
  add("bernoulli 0.5 degrade 0.03", [](Scenario& s) {
    s.comms.loss = LossModel::bernoulli;
    s.comms.loss_p = 0.5;
    s.comms.on_loss = OnLoss::degrade;
    s.comms.max_age_s = 0.03;
  });
  add("gilbert_elliott hold latency 0.03", [](Scenario& s) {
    s.comms.loss = LossModel::gilbert_elliott;
    s.comms.p_gb = 0.1;
    s.comms.p_bg = 0.3;
    s.comms.latency_s = 0.03;
  });
  add("gilbert_elliott e_good/e_bad degrade kinematic beacon 0.02 latency 0.04", [](Scenario& s) {
    s.comms.loss = LossModel::gilbert_elliott;
    s.comms.p_gb = 0.2;
    s.comms.p_bg = 0.2;
    s.comms.e_good = 0.05;
    s.comms.e_bad = 0.9;
    s.comms.on_loss = OnLoss::degrade;
    s.comms.max_age_s = 0.06;
    s.comms.compensation = Compensation::kinematic;
    s.comms.beacon_s = 0.02;
    s.comms.latency_s = 0.04;
  });
  add("bench mode: beacon 0.1 latency 0.1 bernoulli 0.3 noise", [](Scenario& s) {
    s.comms.beacon_s = 0.1;
    s.comms.latency_s = 0.1;
    s.comms.loss = LossModel::bernoulli;
    s.comms.loss_p = 0.3;
    s.sensors.gap_noise_m = 0.2;
    s.sensors.rel_speed_noise_mps = 0.1;
  });
  add("total loss degrade 0", [](Scenario& s) {
    s.comms.loss = LossModel::bernoulli;
    s.comms.loss_p = 1;
    s.comms.on_loss = OnLoss::degrade;
    s.comms.max_age_s = 0;
  });
  // The radar period (model/channel/radar.h): readings held between measurements, alone, with
  // noise (drawn at the measurements only), and beside the message stages and a mixed platoon.
  add("radar period 0.05", [](Scenario& s) { s.sensors.period_s = 0.05; });
  add("radar period 0.05 noise", [](Scenario& s) {
    s.sensors.period_s = 0.05;
    s.sensors.gap_noise_m = 0.3;
    s.sensors.rel_speed_noise_mps = 0.2;
  });
  add("radar period 0.07 noise, odd N, beacon 0.1 latency 0.05 bernoulli 0.2", [](Scenario& s) {
    s.followers = 7;
    s.sensors.period_s = 0.07;
    s.sensors.gap_noise_m = 0.3;
    s.comms.beacon_s = 0.1;
    s.comms.latency_s = 0.05;
    s.comms.loss = LossModel::bernoulli;
    s.comms.loss_p = 0.2;
  });
  add("radar period 0.02 penetration 0.6 exact degrade", [](Scenario& s) {
    s.sensors.period_s = 0.02;
    s.vehicles.connected = Connectivity::penetration;
    s.vehicles.penetration = 0.6;
    s.options.integrator = Integrator::exact;
    s.comms.latency_s = 0.04;
    s.comms.on_loss = OnLoss::degrade;
    s.comms.max_age_s = 0.03;
  });
  add("everything, exact", [](Scenario& s) {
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
    s.vehicles.lag = LagModel::uniform;
    s.vehicles.tau_min_s = 0.3;
    s.vehicles.tau_max_s = 0.5;
    s.vehicles.connected = Connectivity::penetration;
    s.vehicles.penetration = 0.7;
    s.options.integrator = Integrator::exact;
  });
  add("everything, stop at rest and leader lag", [](Scenario& s) {
    s.comms.loss = LossModel::bernoulli;
    s.comms.loss_p = 0.2;
    s.comms.compensation = Compensation::kinematic;
    s.comms.latency_s = 0.03;
    s.sensors.gap_noise_m = 0.2;
    s.vehicles.lag = LagModel::uniform;
    s.vehicles.tau_min_s = 0.1;
    s.vehicles.tau_max_s = 0.5;
    s.vehicles.connected = Connectivity::list;
    s.vehicles.connected_list = {1, 3, 4, 6, 8, 9, 10};
    s.options.followers_stop_at_rest = true;
    s.options.leader_lag = true;
  });
  return out;
}

}  // namespace

TEST_CASE("informed kernel matches the reference sample by sample in every mode",
          "[kernel][informed]") {
  const int samples = 256, lanes = 64;
  int mode_index = 0;
  for (const Mode& m : informed_modes()) {
    const Pmf pmf(m.scenario.decel);
    const double D0 = mode_index++ % 2 ? 9.75 : 6.25;
    BatchKernel kernel(m.scenario, D0, 11, lanes);
    INFO(m.name << " D0 = " << D0);
    REQUIRE(kernel.informed());
    int collisions = 0;
    for (int first = 0; first < samples; first += lanes) {
      REQUIRE(kernel.run(static_cast<std::uint64_t>(first), lanes));
      for (int j = 0; j < lanes; ++j) {
        const SampleOutcome ref =
            reference_sample(m.scenario, pmf, D0, 11, static_cast<std::uint64_t>(first + j));
        const SampleOutcome got = kernel.outcome(j);
        INFO("sample " << first + j);
        REQUIRE(got.collided == ref.collided);
        REQUIRE(got.collision_step == ref.collision_step);
        for (std::size_t l = 0; l < ref.rv_mps.size(); ++l)
          REQUIRE(std::abs(got.rv_mps[l] - ref.rv_mps[l]) <= 1e-9);
        collisions += ref.collisions();
      }
    }
    CHECK(collisions > 0);  // the comparison saw collisions, not only empty outcomes
  }
}

TEST_CASE("informed kernel matches the reference across sample 2^32", "[kernel][informed]") {
  // The per-step draws put the sample's bits 32..39 in a counter word of their own
  // (kernel/philox_lanes.inc reads them from a row): a batch that straddles 2^32 must still draw
  // what the reference draws for each sample.
  const std::uint64_t first = (std::uint64_t{1} << 32) - 20;
  const int lanes = 48;
  for (const Mode& m : informed_modes()) {
    const auto has = [&](const char* word) { return m.name.find(word) != std::string::npos; };
    if (!has("noise") && !has("bernoulli") && !has("gilbert"))
      continue;  // only the modes with per-step draws
    const Pmf pmf(m.scenario.decel);
    BatchKernel kernel(m.scenario, 7.25, 5, lanes);
    REQUIRE(kernel.run(first, lanes));
    for (int j = 0; j < lanes; ++j) {
      INFO(m.name << " sample " << first + static_cast<std::uint64_t>(j));
      const SampleOutcome ref =
          reference_sample(m.scenario, pmf, 7.25, 5, first + static_cast<std::uint64_t>(j));
      const SampleOutcome got = kernel.outcome(j);
      REQUIRE(got.collided == ref.collided);
      REQUIRE(got.collision_step == ref.collision_step);
      for (std::size_t l = 0; l < ref.rv_mps.size(); ++l)
        REQUIRE(std::abs(got.rv_mps[l] - ref.rv_mps[l]) <= 1e-9);
    }
  }
}

TEST_CASE("a batch of several blocks, the last one partial, matches the reference",
          "[kernel][informed]") {
  // The step body runs a batch block after block (one vector of lanes, kernel/block_layout.h),
  // each block's outcomes into the batch's lanes. A batch of several blocks and 40 lanes past
  // them (a partial block, not a whole number of vectors either) against the reference in each
  // mode at r = 2 and 3, and the float twin's lanes the same bits there as in batches of 13
  // lanes (each a partial block, starting at lanes of the wide batch that are not a block's
  // first).
  const int wide = 6 * kMaxBlockLanes + 40, narrow = 13;
  int checked = 0;
  for (const Mode& m : informed_modes()) {
    if (m.scenario.r != 2 && m.scenario.r != 3) continue;
    if (checked++ % 3) continue;  // every third such mode: each feature at least once
    INFO(m.name);
    const Pmf pmf(m.scenario.decel);
    BatchKernel kernel(m.scenario, 8.25, 7, wide);
    REQUIRE(kernel.run(0, wide));
    for (int j = 0; j < wide; ++j) {
      INFO("sample " << j);
      const SampleOutcome ref =
          reference_sample(m.scenario, pmf, 8.25, 7, static_cast<std::uint64_t>(j));
      const SampleOutcome got = kernel.outcome(j);
      REQUIRE(got.collided == ref.collided);
      REQUIRE(got.collision_step == ref.collision_step);
      for (std::size_t l = 0; l < ref.rv_mps.size(); ++l)
        REQUIRE(std::abs(got.rv_mps[l] - ref.rv_mps[l]) <= 1e-9);
    }
    Scenario single = m.scenario;
    single.precision = Precision::single_precision;
    BatchKernel wide_single(single, 8.25, 7, wide), narrow_single(single, 8.25, 7, narrow);
    REQUIRE(wide_single.run(0, wide));
    for (int first = 0; first < wide; first += narrow) {
      const int count = std::min(narrow, wide - first);
      REQUIRE(narrow_single.run(static_cast<std::uint64_t>(first), count));
      for (int j = 0; j < count; ++j) {
        INFO("single, sample " << first + j);
        const SampleOutcome a = wide_single.outcome(first + j), b = narrow_single.outcome(j);
        REQUIRE(a.collided == b.collided);
        REQUIRE(a.rv_mps == b.rv_mps);  // bit for bit
        REQUIRE(a.collision_step == b.collision_step);
      }
    }
  }
  CHECK(checked > 20);
}

TEST_CASE("every ISA's informed kernel gives the same bits, in double and in single",
          "[kernel][informed][isa][single]") {
  const auto isas = available_kernel_isas();
  std::vector<Mode> modes = informed_modes();
  for (const Mode& m : informed_modes()) {  // the float twin (precision single)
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
      REQUIRE(kernel.informed());
      kernel.run(100, 37);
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

TEST_CASE("the ideal channel keeps the fast path and its informed twins give the same platoons",
          "[kernel][informed]") {
  Scenario ideal = base(2);
  CHECK_FALSE(BatchKernel(ideal, 7.25, 1, 8).informed());
  Scenario zero_p = ideal;  // bernoulli with p = 0 is the ideal channel
  zero_p.comms.loss = LossModel::bernoulli;
  CHECK_FALSE(BatchKernel(zero_p, 7.25, 1, 8).informed());
  Scenario period_h = ideal;  // a radar period of one step is every step
  period_h.sensors.period_s = ideal.h_s;
  CHECK_FALSE(BatchKernel(period_h, 7.25, 1, 8).informed());
  Scenario none = ideal;  // without coordination nobody listens
  none.coordination = Coordination::none;
  none.sensors.gap_noise_m = 1;
  CHECK_FALSE(BatchKernel(none, 7.25, 1, 8).informed());

  // Informed, yet the same information: a lag "drawn" from [tau, tau]; a chain that never loses.
  Scenario lag = ideal;
  lag.vehicles.lag = LagModel::uniform;
  lag.vehicles.tau_min_s = lag.vehicles.tau_max_s = lag.tau_s;
  Scenario never_lost = ideal;
  never_lost.comms.loss = LossModel::gilbert_elliott;
  never_lost.comms.p_gb = 0;
  never_lost.comms.e_good = 0;
  const Pmf pmf(ideal.decel);
  for (const Scenario& twin : {lag, never_lost}) {
    BatchKernel fast(ideal, 9.25, 4, 64), informed(twin, 9.25, 4, 64);
    REQUIRE(informed.informed());
    fast.run(0, 64);
    informed.run(0, 64);
    int collisions = 0;
    for (int j = 0; j < 64; ++j) {
      const SampleOutcome a = fast.outcome(j), b = informed.outcome(j);
      INFO("lane " << j);
      REQUIRE(a.collided == b.collided);
      REQUIRE(a.collision_step == b.collision_step);
      for (std::size_t l = 0; l < a.rv_mps.size(); ++l)
        REQUIRE(std::abs(a.rv_mps[l] - b.rv_mps[l]) <= 1e-9);
      // The reference itself gives the ideal platoon's bits through the informed settings.
      const SampleOutcome ra = reference_sample(ideal, pmf, 9.25, 4, static_cast<std::uint64_t>(j));
      const SampleOutcome rb = reference_sample(twin, pmf, 9.25, 4, static_cast<std::uint64_t>(j));
      REQUIRE(ra.rv_mps == rb.rv_mps);
      REQUIRE(ra.collision_step == rb.collision_step);
      collisions += a.collisions();
    }
    CHECK(collisions > 0);
  }
}

TEST_CASE("the informed kernel: total loss with degrade 0 is the radar-only platoon",
          "[kernel][informed]") {
  for (int r = 1; r <= 3; ++r) {
    Scenario lossy = base(r);
    lossy.comms.loss = LossModel::bernoulli;
    lossy.comms.loss_p = 1;
    lossy.comms.on_loss = OnLoss::degrade;
    lossy.comms.max_age_s = 0;
    Scenario radar_only = base(r);
    radar_only.vehicles.connected = Connectivity::list;  // empty: nobody connected
    BatchKernel a(lossy, 8.75, 9, 32), b(radar_only, 8.75, 9, 32);
    a.run(50, 32);
    b.run(50, 32);
    for (int j = 0; j < 32; ++j) {
      INFO("r = " << r << " lane " << j);
      REQUIRE(a.outcome(j).collided == b.outcome(j).collided);
      REQUIRE(a.outcome(j).rv_mps == b.outcome(j).rv_mps);
      REQUIRE(a.outcome(j).collision_step == b.outcome(j).collision_step);
    }
  }
}

TEST_CASE("an informed partial batch leaves the lanes it uses unchanged",
          "[kernel][informed][single]") {
  Scenario s = base(2);
  s.comms.loss = LossModel::gilbert_elliott;
  s.comms.p_gb = 0.1;
  s.comms.p_bg = 0.3;
  s.sensors.gap_noise_m = 0.2;
  for (Precision p : {Precision::double_precision, Precision::single_precision}) {
    s.precision = p;
    BatchKernel full(s, 8.25, 5, 16), partial(s, 8.25, 5, 16);
    full.run(32, 16);
    partial.run(32, 5);
    int collisions = 0;
    for (int j = 0; j < 5; ++j) {
      CHECK(partial.outcome(j).collided == full.outcome(j).collided);
      CHECK(partial.outcome(j).rv_mps == full.outcome(j).rv_mps);
      collisions += full.outcome(j).collisions();
    }
    CHECK(collisions > 0);
  }
}

TEST_CASE("the bench's draw floor draws the step loop's radar noise", "[kernel][informed][bench]") {
  // BatchKernel::draw_floor is what `platoon bench --informed` times as the floor under every
  // noisy run: it must be the draws the reference adds (model/radar_noise.h), for the same
  // (sample, follower, step), not some other work. Summed in another order: equal to 1e-12
  // relative (the sum has about 2e4 terms of order 0.1).
  Scenario s = base(2);
  s.followers = 5;  // two pairs sharing a draw and a last follower with half of one
  s.T_s = 0.5;      // 50 steps
  s.sensors.gap_noise_m = 0.3;
  s.sensors.rel_speed_noise_mps = 0.2;
  const std::uint64_t seed = 11;
  const int lanes = 16, count = 13;  // lanes 13..15 repeat sample first + 12
  // The second batch's samples are past 2^32: the counter's high sample bits are drawn too.
  for (const std::uint64_t first : {std::uint64_t{1000}, (std::uint64_t{1} << 33) + 7}) {
    double expected = 0;
    double expected_uniform_words = 0;
    for (int j = 0; j < lanes; ++j) {
      const std::uint64_t sample = first + static_cast<std::uint64_t>(j < count ? j : count - 1);
      for (std::int64_t k = 0; k < s.steps(); ++k)
        for (int i = 1; i <= s.followers; ++i) {
          const RadarNoise n = radar_noise(s.sensors, seed, sample, i, k);
          expected += n.gap_m + n.rel_speed_mps;
          // The philox floor: the two words follower i's noise reads, each as w 2^-32.
          const auto w = random_words(seed, sample, radar_noise_draw(i), Stream::radar_noise,
                                      static_cast<std::uint64_t>(k));
          const int at = radar_noise_high_words(i) ? 2 : 0;
          expected_uniform_words += s.sensors.gap_noise_m * (w[at] * 0x1.0p-32) +
                                    s.sensors.rel_speed_noise_mps * (w[at + 1] * 0x1.0p-32);
        }
    }
    for (const char* isa : available_kernel_isas()) {
      INFO("ISA " << isa << ", first sample " << first);
      force_kernel_isa(isa);
      BatchKernel k(s, 8.25, seed, lanes);
      CHECK(k.draw_floor(first, count, DrawFloor::radar_noise) == Approx(expected).epsilon(1e-12));
      CHECK(k.draw_floor(first, count, DrawFloor::philox) ==
            Approx(expected_uniform_words).epsilon(1e-12));
      // A different batch of samples draws different noise.
      CHECK(k.draw_floor(first + 16, count, DrawFloor::radar_noise) !=
            Approx(expected).epsilon(1e-6));
    }
    force_kernel_isa("");
  }
  Scenario ideal = base(2);
  BatchKernel fast(ideal, 8.25, seed, lanes);
  CHECK_THROWS_AS(fast.draw_floor(0, 4, DrawFloor::philox), std::logic_error);
}
