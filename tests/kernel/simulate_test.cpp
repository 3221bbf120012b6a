// Results do not depend on how the work is split: threads, batch size, chunk size, sample ranges.
#include "kernel/simulate.h"

#include <catch2/catch.hpp>
#include <cmath>
#include <initializer_list>

#include "kernel/batch_kernel.h"
#include "kernel/reference.h"

using namespace platoon;

namespace {

Experiment small_experiment() {
  Experiment e;
  e.scenario.d_m = 2;
  e.scenario.r = 2;
  e.scenario.T_s = 20;
  e.D0_mps2 = {6.25, 9.75};
  e.samples = 700;
  e.seed = 2024;
  return e;
}

//! The tallies of e on one thread, after checking that every thread count, batch size (lanes) and
//! chunk size given gives them bit for bit; the second point must collide.
std::vector<Tally> same_for_any_split(const Experiment& e, std::initializer_list<int> thread_counts,
                                      std::initializer_list<int> lanes,
                                      std::initializer_list<std::int64_t> chunks) {
  RunControl base;
  base.threads = 1;
  const std::vector<Tally> expected = simulate(e, base);
  REQUIRE(expected[1].collided > 0);
  for (int threads : thread_counts)
    for (int l : lanes)
      for (std::int64_t chunk : chunks) {
        RunControl c;
        c.threads = threads;
        c.lanes = l;
        c.chunk_samples = chunk;
        INFO("threads " << threads << " lanes " << l << " chunk " << chunk);
        REQUIRE(simulate(e, c) == expected);
      }
  return expected;
}

}  // namespace

TEST_CASE("tallies are bit-identical for any thread count, batch size and chunk size",
          "[simulate]") {
  same_for_any_split(small_experiment(), {1, 2, 3}, {1, 8, 64, 100}, {64, 333, 5000});
}

TEST_CASE(
    "single precision: tallies are bit-identical for any thread count, batch size and chunk size",
    "[simulate][single]") {
  Experiment e = small_experiment();
  e.scenario.precision = Precision::single_precision;
  const std::vector<Tally> expected = same_for_any_split(e, {1, 2, 3}, {1, 8, 64, 100}, {64, 333});
  std::vector<Tally> parts = simulate_range(e, 0, 123);  // ranks and shards
  const std::vector<Tally> rest = simulate_range(e, 123, e.samples - 123);
  for (std::size_t p = 0; p < parts.size(); ++p) parts[p].merge(rest[p]);
  CHECK(parts == expected);
}

TEST_CASE(
    "single precision on the informed path: tallies are bit-identical for any thread count, batch "
    "size and chunk size",
    "[simulate][single][informed]") {
  // Every per-step draw (loss, noise) and a ring: lanes of a batch are independent in float too.
  Experiment e = small_experiment();
  e.samples = 200;  // the informed path costs more per sample: fewer, and a shorter horizon
  e.scenario.T_s = 10;
  e.scenario.precision = Precision::single_precision;
  e.scenario.comms.beacon_s = 0.05;
  e.scenario.comms.latency_s = 0.03;
  e.scenario.comms.loss = LossModel::gilbert_elliott;
  e.scenario.comms.p_gb = 0.2;
  e.scenario.comms.p_bg = 0.3;
  e.scenario.sensors.gap_noise_m = 0.2;
  e.scenario.vehicles.connected = Connectivity::penetration;
  e.scenario.vehicles.penetration = 0.7;
  // 300 lanes: several blocks of the step body (kernel/block_driver.inc), the last one partial.
  const std::vector<Tally> expected = same_for_any_split(e, {1, 2, 3}, {1, 8, 100, 300}, {64, 333});
  std::vector<Tally> parts = simulate_range(e, 0, 77);
  const std::vector<Tally> rest = simulate_range(e, 77, e.samples - 77);
  for (std::size_t p = 0; p < parts.size(); ++p) parts[p].merge(rest[p]);
  CHECK(parts == expected);
  // Not the double path's tallies: the float loop ran.
  Experiment d = e;
  d.scenario.precision = Precision::double_precision;
  CHECK(simulate(d) != expected);
}

TEST_CASE("sample ranges merge into the whole: the unit of shards and ranks", "[simulate]") {
  const Experiment e = small_experiment();
  const std::vector<Tally> whole = simulate(e);
  std::vector<Tally> parts = simulate_range(e, 0, 123);
  const std::vector<Tally> rest = simulate_range(e, 123, e.samples - 123);
  for (std::size_t p = 0; p < parts.size(); ++p) parts[p].merge(rest[p]);
  CHECK(parts == whole);
}

TEST_CASE("the kernel's tally equals one built from reference samples", "[simulate]") {
  const Experiment e = small_experiment();
  const Pmf pmf(e.scenario.decel);
  const std::vector<Tally> got = simulate(e);
  for (std::size_t p = 0; p < e.D0_mps2.size(); ++p) {
    Tally t(e.scenario.followers);
    for (std::int64_t i = 0; i < e.samples; ++i) {
      const SampleOutcome o =
          reference_sample(e.scenario, pmf, e.D0_mps2[p], e.seed, static_cast<std::uint64_t>(i));
      for (std::size_t l = 0; l < o.collided.size(); ++l) t.link_collisions[l] += o.collided[l];
      t.add_sample(o.collisions(), o.severity());
    }
    // Counts exactly; severities to rounding (the kernel runs the paper's RK4 in closed form).
    CHECK(t.samples == got[p].samples);
    CHECK(t.collided == got[p].collided);
    CHECK(t.collisions == got[p].collisions);
    CHECK(t.collisions_sq == got[p].collisions_sq);
    CHECK(t.link_collisions == got[p].link_collisions);
    CHECK(std::abs(t.severity.value() - got[p].severity.value()) <=
          1e-9 * static_cast<double>(e.samples));
    CHECK(std::abs(t.severity_sq.value() - got[p].severity_sq.value()) <=
          1e-7 * static_cast<double>(e.samples));
  }
}

TEST_CASE("a set cancel flag makes simulate throw Cancelled", "[simulate]") {
  std::atomic<bool> cancel{true};
  RunControl c;
  c.cancel = &cancel;
  CHECK_THROWS_AS(simulate(small_experiment(), c), Cancelled);
}

TEST_CASE("simulate_block: records add up to the tally, and a cancel stops a long sample",
          "[kernel]") {
  platoon::Scenario s;
  s.d_m = 2;
  platoon::RunControl control;
  control.lanes = 16;
  const auto b = platoon::simulate_block(s, 8.25, 3, 100, 50, control, true);
  REQUIRE(b.samples.size() == 50);
  std::int64_t collisions = 0, collided = 0;
  platoon::ExactSum severity;
  for (const auto& r : b.samples) {
    collisions += r.collisions;
    collided += r.collided();
    severity.add_fixed(r.severity_units);
  }
  CHECK(collisions == b.tally.collisions);
  CHECK(collided == b.tally.collided);
  CHECK(severity == b.tally.severity);
  CHECK(b.tally.collision_time_s.count() == collisions);
  CHECK(b.tally.impact_speed_mps.count() == collisions);
  CHECK(b.tally.collision_time_s.max() <= s.T_s);

  std::atomic<bool> cancel{true};
  control.cancel = &cancel;
  CHECK_THROWS_AS(platoon::simulate_block(s, 8.25, 3, 0, 4, control, false), platoon::Cancelled);
  // The step loop itself watches the flag (a sample of 2e7 steps would otherwise run to its end).
  s.T_s = 200000;
  platoon::BatchKernel kernel(s, 8.25, 3, 8);
  kernel.set_cancel(&cancel);
  CHECK_FALSE(kernel.run(0, 4));
  cancel = false;
  s.T_s = 1;
  platoon::BatchKernel short_kernel(s, 8.25, 3, 8);
  short_kernel.set_cancel(&cancel);
  CHECK(short_kernel.run(0, 4));
}

TEST_CASE("informed tallies are bit-identical for any thread count, batch size and chunk size",
          "[simulate][informed]") {
  Experiment e = small_experiment();
  e.scenario.comms.loss = platoon::LossModel::gilbert_elliott;
  e.scenario.comms.p_gb = 0.1;
  e.scenario.comms.p_bg = 0.3;
  e.scenario.comms.latency_s = 0.05;
  e.scenario.comms.beacon_s = 0.02;
  e.scenario.comms.on_loss = platoon::OnLoss::degrade;
  e.scenario.sensors.gap_noise_m = 0.2;
  e.scenario.sensors.rel_speed_noise_mps = 0.1;
  e.scenario.vehicles.lag = platoon::LagModel::uniform;
  e.scenario.vehicles.tau_min_s = 0.2;
  e.scenario.vehicles.tau_max_s = 0.5;
  e.scenario.vehicles.connected = platoon::Connectivity::penetration;
  e.scenario.vehicles.penetration = 0.8;
  e.samples = 150;
  // 300 lanes: several blocks of the step body (kernel/block_driver.inc), the last one partial.
  same_for_any_split(e, {1, 2}, {1, 7, 64, 300}, {50, 1000});
}
