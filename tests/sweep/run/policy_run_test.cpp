// An experiment sampled in memory under a sample policy (what `platoon run` does): FixedSamples
// gives exactly simulate()'s tallies; a precision or a threshold target stops every D0 at the n
// the sweep's runner stops it at, with the same tallies and block sums; ranges that do not end on
// a block boundary are cut at each one; nothing depends on the thread count; a set cancel flag
// stops it.

#include "sweep/run/policy_run.h"

#include <atomic>
#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>
#include <set>

#include "sweep/cache/cache_layout.h"
#include "sweep/plan/sweep_plan.h"
#include "sweep/run/precision_target.h"
#include "sweep/run/threshold_target.h"
#include "sweep/spec/sweep_spec.h"
#include "sweep/sweep_run_util.h"
#include "sweep/sweep_test_util.h"

using namespace platoon;
using nlohmann::json;

namespace {

//! A short CACC experiment whose D0 values range from no collision to many.
Experiment short_experiment(std::int64_t samples) {
  Experiment e;
  e.scenario.coordination = Coordination::cacc;
  e.scenario.followers = 4;
  e.scenario.T_s = 6;
  e.scenario.h_s = 0.02;
  e.scenario.d_m = 2;
  e.D0_mps2 = {4.75, 6.75, 9.75};
  e.samples = samples;
  e.seed = 5;
  return e;
}

RunControl on_threads(int threads) {
  RunControl c;
  c.threads = threads;
  return c;
}

//! Asks for the samples in `steps` one after the other, then closes.
class Steps final : public SamplePolicy {
 public:
  explicit Steps(std::vector<std::int64_t> steps) : steps_(std::move(steps)) {}
  std::int64_t samples_wanted(const SweepJob&, std::size_t,
                              const PointAssembly& so_far) const override {
    for (const std::int64_t s : steps_)
      if (s > so_far.done()) return s;
    return so_far.done();
  }

 private:
  std::vector<std::int64_t> steps_;
};

//! The block sums, in order, add up to the tally, and each block holds what it should.
void check_blocks(const Tally& t, const std::vector<BlockSums>& blocks) {
  REQUIRE(static_cast<std::int64_t>(blocks.size()) == blocks_for(t.samples));
  BlockSums all;
  for (std::size_t b = 0; b < blocks.size(); ++b) {
    CHECK(blocks[b].samples == block_count_within(static_cast<std::int64_t>(b), t.samples));
    all.samples += blocks[b].samples;
    all.collided += blocks[b].collided;
    all.collisions += blocks[b].collisions;
    all.severity.merge(blocks[b].severity);
  }
  CHECK(all.samples == t.samples);
  CHECK(all.collided == t.collided);
  CHECK(all.collisions == t.collisions);
  CHECK(all.severity == t.severity);
}

}  // namespace

TEST_CASE("run_under_policy with FixedSamples gives simulate()'s tallies on any threads",
          "[sweep][policy_run]") {
  const Experiment e = short_experiment(1777);  // three whole blocks and a part
  const std::vector<Tally> expected = simulate(e, on_threads(1));
  REQUIRE(expected[2].collided > 0);
  for (const int threads : {1, 2, 3}) {
    RunControl c = on_threads(threads);
    std::atomic<std::int64_t> reported{0};
    c.on_samples_done = [&reported](std::int64_t n) { reported += n; };
    const PolicyRun r = run_under_policy(e, FixedSamples(), c);
    REQUIRE(r.tallies.size() == 3);
    CHECK(reported == 3 * 1777);
    for (std::size_t p = 0; p < 3; ++p) {
      CHECK(r.tallies[p] == expected[p]);
      check_blocks(r.tallies[p], r.blocks[p]);
    }
  }
}

TEST_CASE("run_under_policy cuts a policy's ranges at every block boundary",
          "[sweep][policy_run]") {
  const Experiment e = short_experiment(0);
  const Steps steps({730, 1600, 1601});  // inside block 1, inside block 3, one sample more
  const PolicyRun r = run_under_policy(e, steps, on_threads(2));
  Experiment whole = e;
  whole.samples = 1601;
  const std::vector<Tally> expected = simulate(whole, on_threads(2));
  for (std::size_t p = 0; p < 3; ++p) {
    CHECK(r.tallies[p] == expected[p]);
    check_blocks(r.tallies[p], r.blocks[p]);
  }
}

TEST_CASE("run_under_policy stops each D0 where the sweep's runner does, on any threads",
          "[sweep][policy_run]") {
  json j = json::parse(R"({"name": "policy",
    "base": {"coordination": "cacc", "followers": 4, "T": 6, "h": 0.02, "d": 2, "r": 2},
    "axes": [{"field": "D0", "values": [4.75, 5.75, 6.75, 7.75, 9.75]}], "seed": 5})");
  json precision = j, threshold = j;
  precision["precision"] = {{"halfwidth", 0.03}, {"max_samples", 6000}};
  threshold["threshold"] = {{"at_most", 0.2}, {"max_samples", 6000}};
  for (const json& sweep : {precision, threshold}) {
    const SweepPlan plan = plan_sweep(sweep_from_json(sweep, "policy.json"));
    REQUIRE(plan.jobs.size() == 1);
    sweep_test::TempDir dir("policy-run");
    const SweepRunSummary swept = sweep_test::run_on_threads(plan, dir.path(), 2);
    REQUIRE(swept.records.size() == 1);
    const JobRecord& rec = swept.records[0];
    std::set<std::int64_t> ns;
    for (const Tally& t : rec.tallies) ns.insert(t.samples);
    CHECK(ns.size() > 1);  // the D0 values stop at different n
    const auto policy = sample_policy_for(plan.spec);
    for (const int threads : {1, 3}) {
      const PolicyRun r = run_under_policy(plan.jobs[0].experiment, *policy, on_threads(threads));
      CHECK(r.tallies == rec.tallies);
      CHECK(r.blocks == rec.block_sums);
    }
  }
}

TEST_CASE("run_under_policy stops when its cancel flag is set", "[sweep][policy_run]") {
  std::atomic<bool> cancel{true};
  RunControl c = on_threads(2);
  c.cancel = &cancel;
  CHECK_THROWS_AS(run_under_policy(short_experiment(5000), FixedSamples(), c), Cancelled);
}
