// Target precision: each (job, D0) samples blocks until its confidence sequence is narrow enough.
// Every point ends at or under the target, with fewer samples than the fixed n that guarantees it
// everywhere; the n each point stops at does not depend on the thread count; a second run
// computes nothing and a finer target extends the blocks already there.

#include "sweep/run/precision_target.h"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "model/validate.h"
#include "stats/confidence_sequence.h"
#include "stats/metrics.h"
#include "sweep/cache/shard_merge.h"
#include "sweep/output/aggregator.h"
#include "sweep/plan/sweep_plan.h"
#include "sweep/run/sweep_runner.h"
#include "sweep/spec/sweep_spec.h"
#include "sweep/sweep_run_util.h"
#include "sweep/sweep_test_util.h"

using namespace platoon;
using nlohmann::json;
namespace fs = std::filesystem;

namespace {

json precision_sweep(double halfwidth, const std::string& metric = "p_collision") {
  json j = json::parse(R"({"name": "precise",
    "base": {"coordination": "cacc", "followers": 4, "T": 6, "h": 0.02, "d": 2},
    "axes": [{"field": "r", "values": [1, 2]},
             {"field": "D0", "values": [4.75, 5.75, 6.75, 7.75, 8.75, 9.75]}],
    "precision": {"max_samples": 60000}, "seed": 5})");
  j["precision"]["halfwidth"] = halfwidth;
  j["precision"]["metric"] = metric;
  return j;
}

//! Checks that reading `j` throws a FieldError naming `field` and the file.
void refused(const json& j, const std::string& field) {
  try {
    sweep_from_json(j, "bad.json");
    FAIL("accepted");
  } catch (const FieldError& e) {
    CHECK(e.field() == field);
    CHECK_THAT(e.what(), Catch::Contains("bad.json"));
  }
}

SweepRunSummary run(const SweepPlan& plan, const fs::path& results, int threads) {
  return sweep_test::run_on_threads(plan, results, threads);
}

}  // namespace

TEST_CASE("a precision target asks for one block at a time until the sequence is narrow",
          "[sweep][precision]") {
  Experiment e;
  e.scenario.followers = 4;
  PrecisionSpec t;
  t.halfwidth = 0.02;  // the sequence at P = 1/2 needs some 6000 samples for it
  t.max_samples = 1200;
  CHECK(precision_samples_wanted(t, e, 6, 0, {}) == 500);
  BlockSums half;  // P = 1/2 in one block: the sequence is wider than 0.02
  half.samples = 500;
  half.collided = 250;
  CHECK(precision_samples_wanted(t, e, 6, 500, {half}) == 1000);
  CHECK(precision_samples_wanted(t, e, 6, 1000, {half, half}) == 1200);        // capped
  CHECK(precision_samples_wanted(t, e, 6, 1200, {half, half, half}) == 1200);  // closed
  BlockSums none;  // P = 0 in 500 samples: the sequence is [0, ~0.016]
  none.samples = 500;
  CHECK(precision_samples_wanted(t, e, 6, 500, {none}) == 500);
  const PrecisionPoint p = precision_point(t, e, 6, {none});
  CHECK(p.reached);
  CHECK(p.stopped_by() == "halfwidth");
  CHECK(p.cs.lo == 0.0);
  CHECK(p.cs.hi <= 0.1);
  CHECK(p.fixed.hi < p.cs.hi);  // the fixed-n Wilson interval is narrower: it is valid at one n
  CHECK(wilson_worst_case_n(0.01, 0.95) == 9604);
  // N lies in [0, followers]; S in +-2 (v0 + Dmax T).
  CHECK(metric_value_range(PrecisionMetric::expected_collisions, e, 6).hi == 4.0);
  const Interval s = metric_value_range(PrecisionMetric::severity, e, 9.75);
  CHECK(s.hi == Approx(2 * (e.scenario.v0_mps + 9.75 * e.scenario.T_s)));
  CHECK(s.lo == -s.hi);
}

TEST_CASE(
    "a precision target on a narrower event reads P off that event's samples, merged "
    "shards too",
    "[sweep][precision]") {
  // Crude sampling with event.at_or_behind 2 (r = 1, d = 2 and 2.5, D0 = 6.75): P is a
  // collision of follower 2 or behind, well below any collision's P (threshold_target_test).
  // Both the sequence and the fixed-n Wilson interval count the event's samples; N keeps every
  // collision; two shards merged give the blocks, and so the points, of one run.
  sweep_test::TempDir dir("precision-event");
  for (int from : {1, 2}) {
    json j = json::parse(R"({"name": "event",
      "base": {"coordination": "cacc", "followers": 4, "T": 6, "h": 0.02, "r": 1, "D0": 6.75},
      "axes": [{"field": "d", "values": [2, 2.5]}],
      "precision": {"halfwidth": 0.05, "max_samples": 4000}, "seed": 3})");
    j["base"]["event"] = {{"at_or_behind", from}};
    const SweepPlan plan = plan_sweep(sweep_from_json(j, "event.json"));
    REQUIRE(plan.jobs.size() == 2);
    const fs::path at = dir.path() / ("from" + std::to_string(from));
    const SweepRunSummary whole = run(plan, at / "whole", 2);
    std::vector<fs::path> shards;
    for (std::size_t k : {0, 1}) {
      SweepRunOptions o;
      o.results_dir = at / ("shard" + std::to_string(k));
      o.threads = 2;
      o.only = {k};
      run_sweep(plan, o);
      shards.push_back(o.results_dir);
    }
    const ShardMergeResult merged =
        merge_shard_outputs(plan, shards, ResultLayout{at / "merged", "event"});
    REQUIRE(merged.missing.empty());
    REQUIRE(whole.records.size() == 2);
    REQUIRE(merged.summary.records.size() == 2);
    const PrecisionSpec& t = *plan.spec.precision;
    PrecisionSpec on_n = t;
    on_n.metric = PrecisionMetric::expected_collisions;
    for (std::size_t k = 0; k < 2; ++k) {
      const JobRecord& rec = whole.records[k];
      const SweepJob& job = plan.jobs.at(rec.index);
      const Tally& tally = rec.tallies.at(0);
      const std::vector<BlockSums>& blocks = rec.block_sums.at(0);
      const std::int64_t successes = from == 1 ? tally.collided : tally.weighted.event_samples;
      INFO("event from follower " << from << ", job " << rec.index << ": n " << tally.samples
                                  << ", successes " << successes << " of " << tally.collided);
      REQUIRE(successes > 0);
      if (from == 2) CHECK(successes < tally.collided);
      CHECK(sum_blocks(blocks).p_successes() == successes);
      const PrecisionPoint pp = precision_point(t, job.experiment, 6.75, blocks);
      CHECK(pp.samples == tally.samples);
      const Interval cs =
          bernoulli_cs(successes, tally.samples, t.confidence, precision_tuned_n(t));
      CHECK(pp.cs.lo == cs.lo);
      CHECK(pp.cs.hi == cs.hi);
      const Metrics m = summarize(tally, t.confidence);  // Wilson on the event's count
      CHECK(pp.fixed.lo == m.p_collision.lo);
      CHECK(pp.fixed.hi == m.p_collision.hi);
      const PrecisionPoint pn = precision_point(on_n, job.experiment, 6.75, blocks);
      CHECK(pn.fixed.lo == m.expected_collisions.lo);
      CHECK(pn.fixed.hi == m.expected_collisions.hi);
      // The merged shards: the same blocks, so the same point.
      const JobRecord& again = merged.summary.records[k];
      REQUIRE(again.index == rec.index);
      CHECK(again.tallies == rec.tallies);
      CHECK(again.block_sums == rec.block_sums);
      const PrecisionPoint pm = precision_point(t, job.experiment, 6.75, again.block_sums.at(0));
      CHECK(pm.cs.lo == pp.cs.lo);
      CHECK(pm.cs.hi == pp.cs.hi);
      CHECK(pm.fixed.lo == pp.fixed.lo);
    }
  }
}

TEST_CASE("a precision sweep at half-width 0.01 meets it everywhere with fewer samples",
          "[sweep][precision]") {
  sweep_test::TempDir dir("precision");
  const SweepPlan plan = plan_sweep(sweep_from_json(precision_sweep(0.01), "precise.json"));
  const SweepRunSummary one = run(plan, dir.path() / "t1", 1);
  const PrecisionSpec& t = *plan.spec.precision;
  std::int64_t used = 0, points = 0;
  std::vector<std::int64_t> n_per_point;
  for (const JobRecord& rec : one.records) {
    const SweepJob& job = plan.jobs[rec.index];
    for (std::size_t p = 0; p < job.experiment.D0_mps2.size(); ++p) {
      const PrecisionPoint pp =
          precision_point(t, job.experiment, job.experiment.D0_mps2[p], rec.block_sums[p]);
      CHECK(pp.cs.halfwidth() <= 0.01);
      CHECK(pp.stopped_by() == "halfwidth");
      CHECK(pp.samples == rec.tallies[p].samples);
      CHECK(pp.samples % 500 == 0);
      // The sequence covers the estimate and is wider than the fixed-n Wilson interval.
      const double p_hat =
          static_cast<double>(rec.tallies[p].collided) / static_cast<double>(pp.samples);
      CHECK(pp.cs.contains(p_hat));
      CHECK(pp.fixed.lo >= pp.cs.lo);
      CHECK(pp.fixed.hi <= pp.cs.hi);
      used += pp.samples;
      ++points;
      n_per_point.push_back(pp.samples);
    }
  }
  CHECK(points == 12);
  const std::int64_t fixed = wilson_worst_case_n(0.01, 0.95) * points;  // 9604 per point
  CHECK(used < fixed);
  // Not every point stopped at the first block: some needed the sequence to narrow.
  CHECK(*std::max_element(n_per_point.begin(), n_per_point.end()) > 500);

  // The same n and the same bits at 2 threads.
  const SweepRunSummary two = run(plan, dir.path() / "t2", 2);
  REQUIRE(two.records.size() == one.records.size());
  for (std::size_t k = 0; k < one.records.size(); ++k) {
    CHECK(two.records[k].tallies == one.records[k].tallies);
    CHECK(two.records[k].block_sums == one.records[k].block_sums);
  }
  CHECK(sweep_table(plan, one.records).to_string() == sweep_table(plan, two.records).to_string());

  // A second run computes nothing; a finer target extends what is there.
  const SweepRunSummary again = run(plan, dir.path() / "t1", 2);
  CHECK(again.blocks.computed == 0);
  CHECK(again.blocks.extended == 0);
  CHECK(again.records.at(0).tallies == one.records.at(0).tallies);
  const SweepPlan finer = plan_sweep(sweep_from_json(precision_sweep(0.007), "precise.json"));
  const SweepRunSummary more = run(finer, dir.path() / "t1", 2);
  CHECK(more.blocks.reused >= static_cast<std::int64_t>(used / 500));
  CHECK(more.blocks.computed > 0);
  for (std::size_t k = 0; k < more.records.size(); ++k)
    for (std::size_t p = 0; p < more.records[k].tallies.size(); ++p)
      CHECK(more.records[k].tallies[p].samples >= one.records[k].tallies[p].samples);
}

TEST_CASE("a precision target on N stops on its empirical-Bernstein sequence",
          "[sweep][precision]") {
  sweep_test::TempDir dir("precision-n");
  const SweepPlan plan =
      plan_sweep(sweep_from_json(precision_sweep(0.08, "expected_collisions"), "precise.json"));
  const SweepRunSummary r = run(plan, dir.path(), 2);
  for (const JobRecord& rec : r.records) {
    const SweepJob& job = plan.jobs[rec.index];
    for (std::size_t p = 0; p < job.experiment.D0_mps2.size(); ++p) {
      const PrecisionPoint pp = precision_point(*plan.spec.precision, job.experiment,
                                                job.experiment.D0_mps2[p], rec.block_sums[p]);
      CHECK((pp.reached || pp.capped));
      if (pp.reached) CHECK(pp.cs.halfwidth() <= 0.08);
      const double mean =
          static_cast<double>(rec.tallies[p].collisions) / static_cast<double>(pp.samples);
      CHECK(pp.cs.contains(mean));
      CHECK(pp.cs.lo >= 0.0);
      CHECK(pp.cs.hi <= 4.0);
    }
  }
}

TEST_CASE("precision targets that cannot be met are refused when the sweep is read",
          "[sweep][precision]") {
  json j = precision_sweep(0.01);
  j["precision"]["halfwidth"] = 0;
  refused(j, "precision.halfwidth");
  j = precision_sweep(0.6);
  refused(j, "precision.halfwidth");
  j = precision_sweep(0.01);
  j["precision"]["confidence"] = 1.5;
  refused(j, "precision.confidence");
  j = precision_sweep(0.01);
  j["precision"]["metric"] = "speed";
  refused(j, "precision.metric");
  j = precision_sweep(0.01);
  j["precision"]["max_samples"] = 0;
  refused(j, "precision.max_samples");
  j = precision_sweep(0.01);
  j["samples"] = 2000;
  refused(j, "samples");
  j = precision_sweep(0.01);
  j["precision"].erase("halfwidth");
  refused(j, "precision.halfwidth");
}

TEST_CASE("a precision sweep's progress is told of every later round, so it ends at its total",
          "[sweep][precision]") {
  struct Counting : SweepProgress {
    std::int64_t planned = 0, done = 0;
    int rounds = 0;
    void begin(std::size_t, std::int64_t samples) override {
      planned += samples;
      ++rounds;
    }
    void more(std::size_t blocks, std::int64_t samples) override {
      CHECK(blocks > 0);
      planned += samples;
      ++rounds;
    }
    void samples_done(std::int64_t samples) override { done += samples; }
  };
  sweep_test::TempDir dir("precision-progress");
  const SweepPlan plan = plan_sweep(sweep_from_json(precision_sweep(0.03), "precise.json"));
  Counting progress;
  SweepRunOptions o;
  o.results_dir = dir.path();
  o.threads = 2;
  o.progress = &progress;
  const SweepRunSummary s = run_sweep(plan, o);
  std::int64_t used = 0;
  for (const JobRecord& rec : s.records)
    for (const Tally& t : rec.tallies) used += t.samples;
  CHECK(progress.rounds > 1);  // some point needed more than its first block
  CHECK(progress.done == used);
  CHECK(progress.planned == progress.done);
}

TEST_CASE("a relative precision target is read, checked and written back as relative",
          "[sweep][precision]") {
  json j = precision_sweep(0.01);
  j["precision"].erase("halfwidth");
  j["precision"]["relative_halfwidth"] = 0.1;
  const SweepSpec spec = sweep_from_json(j, "rel.json");
  REQUIRE(spec.precision);
  CHECK(spec.precision->relative);
  CHECK(spec.precision->halfwidth == 0.1);
  const json back = precision_to_json(*spec.precision);
  CHECK(back.at("relative_halfwidth") == 0.1);
  CHECK_FALSE(back.contains("halfwidth"));
  CHECK(precision_tuned_n(*spec.precision) == 0);  // Jeffreys: no tuning from P's size
  json both = j;
  both["precision"]["halfwidth"] = 0.01;
  refused(both, "precision.relative_halfwidth");
  json big = j;
  big["precision"]["relative_halfwidth"] = 1.0;
  refused(big, "precision.relative_halfwidth");
  // A relative target under crude sampling: reached once the half-width is 10 % of P, never
  // while P's estimate is 0 (D0 = 4.75 has no collision: it runs to the cap).
  sweep_test::TempDir dir("relative");
  j["axes"] = json::parse(R"([{"field": "r", "values": [1]},
                               {"field": "D0", "values": [4.75, 9.75]}])");
  j["precision"]["max_samples"] = 5000;
  const SweepPlan plan = plan_sweep(sweep_from_json(j, "rel.json"));
  const SweepRunSummary s = run(plan, dir.path(), 1);
  const PrecisionSpec& target = *plan.spec.precision;
  for (const JobRecord& rec : s.records)
    for (std::size_t p = 0; p < 2; ++p) {
      const PrecisionPoint pp =
          precision_point(target, plan.jobs[rec.index].experiment,
                          plan.jobs[rec.index].experiment.D0_mps2[p], rec.block_sums[p]);
      CHECK(pp.sequence == PSequence::beta_binomial);
      const double p_hat =
          static_cast<double>(rec.tallies[p].collided) / static_cast<double>(pp.samples);
      if (rec.tallies[p].collided == 0) {
        CHECK_FALSE(pp.reached);
        CHECK(pp.samples == 5000);
      } else if (pp.reached) {
        CHECK(pp.cs.halfwidth() <= 0.1 * p_hat);
      }
    }
}

TEST_CASE("under importance sampling a precision target on N or S is refused naming the metric",
          "[sweep][precision][importance]") {
  for (const char* metric : {"expected_collisions", "severity"}) {
    json j = precision_sweep(0.1, metric);
    j["base"]["sampling"] = {{"method", "importance"}};
    try {
      plan_sweep(sweep_from_json(j, "is.json"));
      FAIL("accepted");
    } catch (const ValidationError& e) {
      CHECK_THAT(e.what(), Catch::Contains("precision.metric p_collision"));
      CHECK_THAT(e.what(), Catch::Contains(metric));
    }
  }
  json ok = precision_sweep(0.01);
  ok["base"]["sampling"] = {{"method", "importance"}};
  CHECK_NOTHROW(plan_sweep(sweep_from_json(ok, "is.json")));
}
