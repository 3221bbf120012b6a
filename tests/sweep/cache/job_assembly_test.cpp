// Block sums summed (sum_blocks, BlockSums::add of another block): the sums of a point's blocks
// are its tally's, in any grouping, for crude sampling of any collision, of a narrower event and
// under importance sampling; P's successes are the event's samples, counted where the blocks are
// summed, so no reader has to patch them.

#include "sweep/cache/job_assembly.h"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "sweep/plan/sweep_plan.h"
#include "sweep/run/p_sequence.h"
#include "sweep/run/policy_run.h"
#include "sweep/run/sample_policy.h"
#include "sweep/spec/sweep_spec.h"

using namespace platoon;
using nlohmann::json;

namespace {

enum class Kind { any_collision, narrow_event, importance };

//! 1700 samples (three whole blocks and a part) of a 4-follower CACC platoon at D0 = 6.75, where
//! about half the samples collide and fewer of them behind follower 1.
Experiment experiment(Kind kind) {
  json j = json::parse(R"({"name": "sums", "samples": 1700, "seed": 11,
    "base": {"coordination": "cacc", "followers": 4, "T": 6, "h": 0.02, "d": 2, "r": 1,
             "D0": 6.75}})");
  if (kind == Kind::narrow_event) j["base"]["event"] = {{"at_or_behind", 2}};
  if (kind == Kind::importance)
    j["base"]["sampling"] = {{"method", "importance"}, {"proposal", "tilt"}, {"tilt", 1}};
  return plan_sweep(sweep_from_json(j, "sums.json")).jobs.at(0).experiment;
}

}  // namespace

TEST_CASE("summed block sums are the tally's, with the event's successes and weighted sums",
          "[sweep][cache][assembly]") {
  for (const Kind kind : {Kind::any_collision, Kind::narrow_event, Kind::importance}) {
    INFO("kind " << static_cast<int>(kind));
    RunControl c;
    c.threads = 2;
    const PolicyRun run = run_under_policy(experiment(kind), FixedSamples(), c);
    const Tally& t = run.tallies.at(0);
    const std::vector<BlockSums>& blocks = run.blocks.at(0);
    REQUIRE(blocks.size() == 4);
    const BlockSums total = sum_blocks(blocks);
    CHECK(total.samples == t.samples);
    CHECK(total.collided == t.collided);
    CHECK(total.collisions == t.collisions);
    CHECK(total.collisions_sq == t.collisions_sq);
    CHECK(total.severity == t.severity);
    CHECK(total.severity_sq == t.severity_sq);
    CHECK(total.event_samples == t.weighted.event_samples);
    CHECK(total.weighted == (kind == Kind::importance));
    CHECK(total.narrow_event == (kind == Kind::narrow_event));
    // P's successes: the event's samples, fewer than the colliding ones for the narrower event.
    std::int64_t successes = 0;
    for (const BlockSums& b : blocks) successes += b.p_successes();
    CHECK(total.p_successes() == successes);
    if (kind == Kind::narrow_event) {
      CHECK(total.p_successes() == t.weighted.event_samples);
      CHECK(total.p_successes() < t.collided);
    } else {
      CHECK(total.p_successes() == t.collided);
    }
    REQUIRE(t.collided > 0);
    // The same bits as the whole tally added to one block, and in another grouping.
    BlockSums whole;
    whole.add(t);
    CHECK(total == whole);
    BlockSums halves = sum_blocks({blocks[2], blocks[3]});
    halves.add(sum_blocks({blocks[0], blocks[1]}));
    CHECK(halves == total);
    // The weighted sums read off the total are the tally's (kept only under importance
    // sampling: a narrower event's weights are all 1, and its P is its count).
    const WeightedSums w = weighted_sums(blocks);
    CHECK(w.samples == t.samples);
    CHECK(w.event_samples == t.weighted.event_samples);
    if (kind == Kind::narrow_event) {
      CHECK(w.event.is_zero());
      continue;
    }
    CHECK(w.event == t.weighted.event);
    CHECK(w.event_sq == t.weighted.event_sq);
    CHECK(w.collisions == t.weighted.collisions);
    CHECK(w.collisions_sq == t.weighted.collisions_sq);
    CHECK(w.severity == t.weighted.severity);
    CHECK(w.severity_sq == t.weighted.severity_sq);
    if (kind == Kind::importance) CHECK_FALSE(w.event.is_zero());
  }
}
