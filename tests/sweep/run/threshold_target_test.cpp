// Threshold targets: each (job, D0) samples blocks until the sequence of P excludes p0, or the
// cap. Every point's verdict agrees with its sequence; a decided point stopped at the first block
// whose sequence excludes p0; the n and the table do not depend on the thread count; the verdicts
// are right where P is far from p0 (known from a fixed-n run of many samples); bad targets are
// refused when the sweep is read.

#include "sweep/run/threshold_target.h"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "model/validate.h"
#include "stats/confidence_sequence.h"
#include "sweep/output/aggregator.h"
#include "sweep/output/threshold_table.h"
#include "sweep/plan/sweep_plan.h"
#include "sweep/run/sweep_runner.h"
#include "sweep/spec/sweep_spec.h"
#include "sweep/sweep_run_util.h"
#include "sweep/sweep_test_util.h"

using namespace platoon;
using nlohmann::json;
namespace fs = std::filesystem;

namespace {

json threshold_sweep(const char* side, double p0) {
  json j = json::parse(R"({"name": "decide",
    "base": {"coordination": "cacc", "followers": 4, "T": 6, "h": 0.02, "d": 2},
    "axes": [{"field": "r", "values": [1, 2]},
             {"field": "D0", "values": [4.75, 5.75, 6.75, 7.75, 8.75, 9.75]}],
    "threshold": {"max_samples": 20000}, "seed": 5})");
  j["threshold"][side] = p0;
  return j;
}

SweepRunSummary run(const SweepPlan& plan, const fs::path& results, int threads) {
  return sweep_test::run_on_threads(plan, results, threads);
}

BlockSums block(std::int64_t samples, std::int64_t collided) {
  BlockSums b;
  b.samples = samples;
  b.collided = collided;
  return b;
}

}  // namespace

TEST_CASE("a threshold target asks for one block at a time until p0 is excluded",
          "[sweep][threshold]") {
  ThresholdSpec t;
  t.p0 = 0.01;
  t.max_samples = 1200;
  CHECK(threshold_samples_wanted(t, 0, {}) == 500);
  // P near p0: 5 collisions in 500 samples cannot exclude 0.01.
  CHECK(threshold_samples_wanted(t, 500, {block(500, 5)}) == 1000);
  CHECK(threshold_samples_wanted(t, 1000, {block(500, 5), block(500, 5)}) == 1200);  // capped
  const ThresholdPoint capped = threshold_point(t, {block(500, 5), block(500, 5), block(200, 2)});
  CHECK(capped.verdict == ThresholdVerdict::undecided);
  CHECK(capped.stopped_by() == "max_samples");
  CHECK(!capped.met(t));
  CHECK(threshold_samples_wanted(t, 1200, {block(500, 5), block(500, 5), block(200, 2)}) == 1200);
  // 0 collisions in 1000: the Jeffreys sequence's upper end is about 0.007, below 0.01 (the
  // issue's case: a half-width target would have gone on to thousands of samples); in 500 it is
  // still about 0.013.
  CHECK(threshold_point(t, {block(500, 0)}).verdict == ThresholdVerdict::undecided);
  t.max_samples = 5000;
  CHECK(threshold_samples_wanted(t, 500, {block(500, 0)}) == 1000);
  const ThresholdPoint zero = threshold_point(t, {block(500, 0), block(500, 0)});
  CHECK(zero.cs.hi < 0.01);
  CHECK(zero.verdict == ThresholdVerdict::below);
  CHECK(zero.met(t));
  CHECK(zero.stopped_by() == "decided");
  CHECK(threshold_samples_wanted(t, 1000, {block(500, 0), block(500, 0)}) == 1000);
  // 40 in 500: above 0.01; met only for at_least.
  const ThresholdPoint many = threshold_point(t, {block(500, 40)});
  CHECK(many.verdict == ThresholdVerdict::above);
  CHECK(!many.met(t));
  ThresholdSpec least = t;
  least.side = ThresholdSide::at_least;
  CHECK(threshold_point(least, {block(500, 40)}).met(least));
}

TEST_CASE("a threshold sweep decides each point on its sequence, the same at any thread count",
          "[sweep][threshold]") {
  sweep_test::TempDir dir("threshold");
  const SweepPlan plan = plan_sweep(sweep_from_json(threshold_sweep("at_most", 0.05), "d.json"));
  REQUIRE(plan.spec.threshold);
  const ThresholdSpec& t = *plan.spec.threshold;
  const SweepRunSummary one = run(plan, dir.path() / "t1", 1);
  int below = 0, above = 0;
  for (const JobRecord& rec : one.records) {
    const SweepJob& job = plan.jobs[rec.index];
    for (std::size_t p = 0; p < job.experiment.D0_mps2.size(); ++p) {
      const ThresholdPoint tp = threshold_point(t, rec.block_sums[p]);
      REQUIRE(tp.samples == rec.tallies[p].samples);
      CHECK(tp.cs.lo == bernoulli_cs(rec.tallies[p].collided, tp.samples, 0.95).lo);
      CHECK(tp.verdict == threshold_verdict(tp.cs, 0.05));
      if (tp.verdict != ThresholdVerdict::undecided) {
        // Stopped at the first block whose sequence excludes p0: one block less did not.
        CHECK(tp.samples % 500 == 0);
        if (tp.samples > 500) {
          std::vector<BlockSums> fewer = rec.block_sums[p];
          fewer.pop_back();
          CHECK(threshold_point(t, fewer).verdict == ThresholdVerdict::undecided);
        }
      } else {
        CHECK(tp.samples == t.max_samples);
      }
      below += tp.verdict == ThresholdVerdict::below;
      above += tp.verdict == ThresholdVerdict::above;
    }
  }
  CHECK(below > 0);  // D0 = 4.75: no collisions
  CHECK(above > 0);  // D0 = 9.75 at d = 2: most platoons collide
  const SweepRunSummary two = run(plan, dir.path() / "t2", 2);
  REQUIRE(two.records.size() == one.records.size());
  for (std::size_t k = 0; k < one.records.size(); ++k)
    CHECK(two.records[k].block_sums == one.records[k].block_sums);
  const CsvTable table = sweep_table(plan, one.records);
  CHECK(table.to_string() == sweep_table(plan, two.records).to_string());
  for (const std::string& c : threshold_table_columns())
    CHECK(std::find(table.columns().begin(), table.columns().end(), c) != table.columns().end());
  // The precision tables' scheme: samples is the n used, P's _lo/_hi the threshold's sequence.
  const std::size_t n_at = table.column_index("samples"),
                    lo_at = table.column_index("p_collision_lo"),
                    hi_at = table.column_index("p_collision_hi");
  for (const auto& row : table.rows()) {
    CHECK(row[n_at] == row[table.column_index("threshold_n")]);
    CHECK(row[lo_at] == row[table.column_index("threshold_cs_lo")]);
    CHECK(row[hi_at] == row[table.column_index("threshold_cs_hi")]);
  }
  // A second run computes nothing.
  CHECK(run(plan, dir.path() / "t1", 2).blocks.computed == 0);
}

TEST_CASE("threshold verdicts are right where P is known to lie far from p0",
          "[sweep][threshold]") {
  // The P of each point from a fixed-n run of 20000 samples (Wilson half-width <= 0.007): where
  // its interval lies clear of p0 by more than that, the sequential verdict must agree.
  sweep_test::TempDir dir("threshold-known");
  json fixed = threshold_sweep("at_least", 0.3);
  fixed.erase("threshold");
  fixed["samples"] = 20000;
  const SweepPlan fplan = plan_sweep(sweep_from_json(fixed, "f.json"));
  const SweepRunSummary truth = run(fplan, dir.path() / "t", 2);
  const SweepPlan plan = plan_sweep(sweep_from_json(threshold_sweep("at_least", 0.3), "d.json"));
  const SweepRunSummary seq = run(plan, dir.path() / "t", 2);
  int checked = 0;
  for (std::size_t k = 0; k < seq.records.size(); ++k)
    for (std::size_t p = 0; p < seq.records[k].tallies.size(); ++p) {
      const Tally& tt = truth.records[k].tallies[p];
      const double P = static_cast<double>(tt.collided) / static_cast<double>(tt.samples);
      const ThresholdPoint tp = threshold_point(*plan.spec.threshold, seq.records[k].block_sums[p]);
      if (P < 0.3 - 0.05) {
        CHECK(tp.verdict == ThresholdVerdict::below);
        ++checked;
      } else if (P > 0.3 + 0.05) {
        CHECK(tp.verdict == ThresholdVerdict::above);
        CHECK(tp.met(*plan.spec.threshold));
        ++checked;
      }
    }
  CHECK(checked >= 6);
}

TEST_CASE("threshold targets that cannot be read are refused naming the key",
          "[sweep][threshold]") {
  const auto refused = [](json j, const std::string& field) {
    try {
      sweep_from_json(j, "d.json");
      FAIL("accepted " << j.dump());
    } catch (const FieldError& e) {
      CHECK(e.field() == field);
    }
  };
  json both = threshold_sweep("at_most", 0.05);
  both["threshold"]["at_least"] = 0.01;
  refused(both, "threshold.at_most");
  json none = threshold_sweep("at_most", 0.05);
  none["threshold"].erase("at_most");
  refused(none, "threshold.at_most");
  refused(threshold_sweep("at_most", 0.0), "threshold.at_most");
  refused(threshold_sweep("at_least", 1.0), "threshold.at_least");
  json conf = threshold_sweep("at_most", 0.05);
  conf["threshold"]["confidence"] = 1;
  refused(conf, "threshold.confidence");
  json cap = threshold_sweep("at_most", 0.05);
  cap["threshold"]["max_samples"] = 0;
  refused(cap, "threshold.max_samples");
  json with_samples = threshold_sweep("at_most", 0.05);
  with_samples["samples"] = 1000;
  refused(with_samples, "samples");
  json with_precision = threshold_sweep("at_most", 0.05);
  with_precision["precision"] = {{"halfwidth", 0.01}};
  refused(with_precision, "threshold");
  json unknown = threshold_sweep("at_most", 0.05);
  unknown["threshold"]["p0"] = 0.1;
  refused(unknown, "threshold.p0");
}

TEST_CASE("a threshold test is read where it stops, whatever blocks follow", "[sweep][threshold]") {
  ThresholdSpec t;
  t.p0 = 0.05;
  t.max_samples = 2000;
  // Decided below after the first block (0 of 500): later blocks (another target's) are ignored.
  const ThresholdPoint early = threshold_stop(t, {block(500, 0), block(500, 100), block(500, 100)});
  CHECK(early.samples == 500);
  CHECK(early.verdict == ThresholdVerdict::below);
  // Undecided blocks run to the cap, and no further.
  const std::vector<BlockSums> near = {block(500, 25), block(500, 25), block(500, 25),
                                       block(500, 25), block(500, 25)};
  const ThresholdPoint capped = threshold_stop(t, near);
  CHECK(capped.samples == 2000);
  CHECK(capped.collided == 100);
  CHECK(capped.verdict == ThresholdVerdict::undecided);
  // With the blocks of exactly its own run, it is threshold_point.
  const std::vector<BlockSums> own(near.begin(), near.begin() + 4);
  CHECK(capped.cs.hi == threshold_point(t, own).cs.hi);
  // Fewer blocks than it would take: all of them.
  CHECK(threshold_stop(t, {block(500, 25)}).samples == 500);
  CHECK(threshold_stop(t, {}).samples == 0);
}

TEST_CASE(
    "a threshold sweep under importance sampling decides on the weighted sequence, the "
    "same at any thread count",
    "[sweep][threshold][importance]") {
  sweep_test::TempDir dir("weighted");
  // Three followers, r = 1, sigma 0.4, d = 6: P about 8e-4 at D0 = 7.25; at_most 0.003.
  const json j = json::parse(R"({"name": "rare",
    "base": {"followers": 3, "r": 1, "d": 6, "T": 6, "pmf": {"sigma": 0.4},
             "sampling": {"method": "importance", "proposal": "tilt", "tilt": 3,
                          "alpha": 0.2}},
    "axes": [{"field": "D0", "values": [7.25]}],
    "threshold": {"at_most": 0.003, "max_samples": 20000}, "seed": 9})");
  const SweepPlan plan = plan_sweep(sweep_from_json(j, "rare.json"));
  const ThresholdSpec& t = *plan.spec.threshold;
  const SweepRunSummary one = run(plan, dir.path() / "w1", 1);
  const SweepRunSummary two = run(plan, dir.path() / "w2", 2);
  REQUIRE(one.records.size() == 1);
  CHECK(two.records[0].block_sums == one.records[0].block_sums);
  const ThresholdPoint tp = threshold_point(t, one.records[0].block_sums[0]);
  CHECK(tp.sequence == PSequence::asymptotic_weighted);
  CHECK(tp.verdict == ThresholdVerdict::below);
  CHECK(tp.samples < t.max_samples);
  const CsvTable table = sweep_table(plan, one.records);
  CHECK(table.rows().at(0).at(table.column_index("threshold_sequence")) == "asymptotic-weighted");
  CHECK(table.rows().at(0).at(table.column_index("threshold_verdict")) == "below");
  CHECK(table.to_string() == sweep_table(plan, two.records).to_string());
}

TEST_CASE("a threshold target on a narrower event decides on that event's samples",
          "[sweep][threshold]") {
  // Crude sampling with event.at_or_behind 2: P is a collision of follower 2 or behind, which
  // here (r = 1, d = 2, D0 = 6.75) is about 0.39 while any collision is about 0.48 (fixed-n
  // runs of 4000 samples, half-width 0.016). Against p0 = 0.435 the event is below and any
  // collision above: a test that counted every collision would say "above" for both.
  sweep_test::TempDir dir("threshold-event");
  for (int from : {1, 2}) {
    json j = json::parse(R"({"name": "event",
      "base": {"coordination": "cacc", "followers": 4, "T": 6, "h": 0.02, "d": 2, "r": 1},
      "axes": [{"field": "D0", "values": [6.75]}], "threshold": {"at_most": 0.435, "max_samples": 20000}, "seed": 1})");
    j["base"]["event"] = {{"at_or_behind", from}};
    const SweepPlan plan = plan_sweep(sweep_from_json(j, "event.json"));
    const SweepRunSummary s = run(plan, dir.path() / ("r" + std::to_string(from)), 2);
    REQUIRE(s.records.size() == 1);
    const ThresholdPoint tp = threshold_point(*plan.spec.threshold, s.records[0].block_sums[0]);
    const Tally& t = s.records[0].tallies[0];
    INFO("event from follower " << from << ": n " << tp.samples << ", successes " << tp.collided
                                << ", cs [" << tp.cs.lo << ", " << tp.cs.hi << "]");
    CHECK(tp.verdict == (from == 1 ? ThresholdVerdict::above : ThresholdVerdict::below));
    // The successes are the event's samples: every colliding sample for any collision, the
    // weighted tally's event count (all weights 1) for the narrower event.
    CHECK(tp.collided == (from == 1 ? t.collided : t.weighted.event_samples));
    if (from == 2) CHECK(tp.collided < t.collided);
  }
}

TEST_CASE("under importance sampling a threshold point's collided counts the event's samples",
          "[sweep][threshold][importance]") {
  // The same proposal for both events (tilt 3, d = 2 so that follower 2 and behind collide too);
  // with event.at_or_behind 2 the point's `collided` is the samples in that event, which are
  // fewer than the colliding samples, and for any collision it is every colliding sample.
  sweep_test::TempDir dir("weighted-event");
  for (int from : {1, 2}) {
    json j = json::parse(R"({"name": "rare-event",
      "base": {"followers": 4, "r": 1, "d": 2, "T": 6, "h": 0.02, "pmf": {"sigma": 0.6},
               "sampling": {"method": "importance", "proposal": "tilt", "tilt": 2,
                            "alpha": 0.2}},
      "axes": [{"field": "D0", "values": [7.25]}],
      "threshold": {"at_most": 0.5, "max_samples": 4000}, "seed": 5})");
    j["base"]["event"] = {{"at_or_behind", from}};
    const SweepPlan plan = plan_sweep(sweep_from_json(j, "rare-event.json"));
    const SweepRunSummary s = run(plan, dir.path() / ("e" + std::to_string(from)), 2);
    REQUIRE(s.records.size() == 1);
    const ThresholdPoint tp = threshold_point(*plan.spec.threshold, s.records[0].block_sums[0]);
    CHECK(tp.sequence == PSequence::asymptotic_weighted);
    std::int64_t colliding = 0, in_event = 0;
    for (const Tally& t : s.records[0].tallies) {
      colliding += t.collided;
      in_event += t.weighted.event_samples;
    }
    INFO("event from follower " << from << ": n " << tp.samples << ", collided " << tp.collided
                                << ", colliding samples " << colliding);
    CHECK(tp.collided == in_event);
    if (from == 1) CHECK(tp.collided == colliding);
    if (from == 2) {
      CHECK(tp.collided > 0);
      CHECK(tp.collided < colliding);
    }
  }
}
