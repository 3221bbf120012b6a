// The job life cycle: blocks looked up, computed and stored so that any n, any D0 list, any
// thread count and any order of runs give the tallies of one run from scratch, bit for bit.

#include "sweep/run/work_list.h"

#include <atomic>
#include <catch2/catch.hpp>
#include <map>
#include <nlohmann/json.hpp>

#include "kernel/simulate.h"
#include "sweep/cache/block_store.h"
#include "sweep/cache/job_assembly.h"
#include "sweep/plan/sweep_plan.h"
#include "sweep/run/sweep_runner.h"
#include "sweep/spec/sweep_spec.h"
#include "sweep/sweep_test_util.h"

using namespace platoon;
using nlohmann::json;
namespace fs = std::filesystem;

namespace {

json sweep(std::int64_t samples, std::vector<double> D0 = {6.25, 9.25}) {
  json j = json::parse(R"({"name": "blocks",
    "base": {"coordination": "cacc", "followers": 3, "T": 4, "h": 0.02, "d": 2},
    "axes": [{"field": "r", "values": [1, 2]}], "seed": 4})");
  j["samples"] = samples;
  j["axes"].push_back({{"field", "D0"}, {"values", D0}});
  return j;
}

SweepRunSummary run(const json& s, const fs::path& results, int threads = 1,
                    BlockCompute compute = nullptr) {
  SweepRunOptions o;
  o.results_dir = results;
  o.threads = threads;
  o.compute = std::move(compute);
  return run_sweep(plan_sweep(sweep_from_json(s, "blocks.json")), o);
}

//! The tallies of every job, D0 by D0, computed at once without any cache.
std::vector<std::vector<Tally>> from_scratch(const json& s) {
  const SweepPlan plan = plan_sweep(sweep_from_json(s, "blocks.json"));
  std::vector<std::vector<Tally>> out;
  RunControl c;
  c.threads = 1;
  for (const auto& job : plan.jobs) out.push_back(simulate(job.experiment, c));
  return out;
}

std::vector<std::vector<Tally>> tallies(const SweepRunSummary& r) {
  std::vector<std::vector<Tally>> out;
  for (const auto& rec : r.records) out.push_back(rec.tallies);
  return out;
}

}  // namespace

TEST_CASE("PointAssembly merges ranges in sample order whatever their arrival", "[sweep][work]") {
  Tally a(1), b(1), c(1);
  a.add_sample(1, 2.0);
  b.add_sample(0, 0.0);
  c.add_sample(2, 3.0);
  PointAssembly p(1);
  p.add(2, 3, c);
  CHECK(p.done() == 0);
  CHECK(p.waiting() == 1);
  p.add(0, 1, a);
  CHECK(p.done() == 1);
  CHECK_THROWS(p.add(2, 3, c));  // twice
  CHECK_THROWS(p.add(0, 1, a));  // before what is merged
  p.add(1, 2, b);
  CHECK(p.done() == 3);
  Tally whole(1);
  whole.merge(a);
  whole.merge(b);
  whole.merge(c);
  CHECK(p.tally() == whole);
}

TEST_CASE("raising n computes only the new samples and equals a run from scratch",
          "[sweep][work]") {
  sweep_test::TempDir dir("work");
  const auto first = run(sweep(1200), dir.path());
  CHECK(first.blocks.computed == 2 * 2 * 3);  // 2 jobs x 2 D0 x 3 blocks (500, 500, 200)
  CHECK(tallies(first) == from_scratch(sweep(1200)));

  // 1200 -> 2600: blocks 0 and 1 reused, block 2 extended from 200 to 500, blocks 3..5 new.
  const auto second = run(sweep(2600), dir.path(), 2);
  CHECK(second.blocks.reused == 2 * 2 * 2);
  CHECK(second.blocks.extended == 2 * 2);
  CHECK(second.blocks.computed == 2 * 2 * 3);
  CHECK(second.blocks.samples_computed == 2 * 2 * (2600 - 1200));
  CHECK(tallies(second) == from_scratch(sweep(2600)));
  // The extended block is the block a fresh run writes, records and all.
  const SweepPlan plan = plan_sweep(sweep_from_json(sweep(2600), "blocks.json"));
  const BlockStore store = BlockStore::of_results(dir.path());
  std::string why;
  const auto extended = store.find(plan.jobs[1].id, plan.jobs[1].unit, 9.25, 2, &why);
  REQUIRE(extended);
  CHECK(extended->count == 500);
  const BlockOutcome fresh =
      simulate_block(plan.jobs[1].experiment.scenario, 9.25, 4, 1000, 500, RunControl{}, true);
  CHECK(extended->tally == fresh.tally);
  CHECK(extended->records == fresh.samples);

  // Going back down: whole blocks reused; a smaller last block computed but not stored.
  const auto down = run(sweep(1100), dir.path());
  CHECK(down.blocks.reused == 2 * 2 * 2);
  CHECK(down.blocks.computed == 2 * 2);
  CHECK(tallies(down) == from_scratch(sweep(1100)));
  CHECK(store.find(plan.jobs[1].id, plan.jobs[1].unit, 9.25, 2, &why)->count == 500);

  // The per-sample records of a D0 read back in order, for contrasts.
  const auto records = load_sample_records(store, plan.jobs[0], 0, 2600);
  REQUIRE(records.size() == 2600);
  std::int64_t collisions = 0;
  for (const auto& r : records) collisions += r.collisions;
  CHECK(collisions == second.records[0].tallies[0].collisions);
  CHECK_THROWS(load_sample_records(store, plan.jobs[0], 0, 3001));
}

TEST_CASE("adding a D0 computes only that D0", "[sweep][work]") {
  sweep_test::TempDir dir("work");
  run(sweep(700), dir.path());
  const auto more = run(sweep(700, {6.25, 7.75, 9.25}), dir.path());
  CHECK(more.blocks.reused == 2 * 2 * 2);
  CHECK(more.blocks.computed == 2 * 2);
  CHECK(more.blocks.samples_computed == 2 * 700);
  CHECK(tallies(more) == from_scratch(sweep(700, {6.25, 7.75, 9.25})));
}

TEST_CASE("the thread count does not change a bit", "[sweep][work]") {
  sweep_test::TempDir a("work"), b("work");
  CHECK(tallies(run(sweep(1600), a.path(), 1)) == tallies(run(sweep(1600), b.path(), 3)));
}

TEST_CASE("a job that fails while computing fails alone, and a rerun computes only it",
          "[sweep][work]") {
  sweep_test::TempDir dir("work");
  const SweepPlan plan = plan_sweep(sweep_from_json(sweep(1200), "blocks.json"));
  std::atomic<int> calls_of_failing{0};
  const auto failing = [&](const SweepPlan& p, const BlockTask& t, const RunControl& c) {
    if (t.job == 1 && t.block == 1) {
      ++calls_of_failing;
      throw std::runtime_error("injected fault");
    }
    return compute_block_task(p, t, c);
  };
  const auto r = run(sweep(1200), dir.path(), 2, failing);
  REQUIRE(r.failures.size() == 1);
  CHECK(r.failures[0].index == 1);
  CHECK_THAT(r.failures[0].message, Catch::Contains("injected fault"));
  CHECK_THAT(r.failures[0].message, Catch::Contains("samples 500..999"));
  REQUIRE(r.records.size() == 1);
  CHECK(r.records[0].index == 0);
  CHECK(r.records[0].tallies == from_scratch(sweep(1200))[0]);
  CHECK(calls_of_failing >= 1);
  // The rerun reuses every block stored, the failing job's included.
  const auto again = run(sweep(1200), dir.path());
  CHECK(again.failures.empty());
  CHECK(again.blocks.computed + r.blocks.computed == 2 * 2 * 3);
  CHECK(tallies(again) == from_scratch(sweep(1200)));
}

TEST_CASE("an error while storing stops the run", "[sweep][work]") {
  sweep_test::TempDir dir("work");
  sweep_test::write_file(dir.path() / ".cache", "a file where the cache folder goes");
  CHECK_THROWS_WITH(run(sweep(600), dir.path()), Catch::Contains(".cache"));
}

TEST_CASE("a set cancel flag stops the runner with the blocks done kept", "[sweep][work]") {
  sweep_test::TempDir dir("work");
  std::atomic<bool> cancel{false};
  struct CancelAfterTwo : SweepProgress {
    std::atomic<bool>* flag;
    int blocks = 0;
    void samples_done(std::int64_t) override {
      if (++blocks == 2) flag->store(true);
    }
  } progress;
  progress.flag = &cancel;
  SweepRunOptions o;
  o.results_dir = dir.path();
  o.threads = 1;
  o.cancel = &cancel;
  o.progress = &progress;
  const SweepPlan plan = plan_sweep(sweep_from_json(sweep(1200), "blocks.json"));
  CHECK_THROWS_AS(run_sweep(plan, o), Cancelled);
  const auto resumed = run(sweep(1200), dir.path());
  CHECK(resumed.blocks.reused == 2);
  CHECK(tallies(resumed) == from_scratch(sweep(1200)));
}

TEST_CASE("planning 2^40 samples costs O(jobs): blocks stay implicit", "[sweep][work][robust]") {
  // Issue 21: 2^40 samples are 2.2e9 blocks per (job, D0); the planner walked every one of them
  // (150 s) before anything ran. Now a run of absent blocks is one queued range.
  const json s = sweep(std::int64_t{1} << 40);
  const SweepPlan plan = plan_sweep(sweep_from_json(s, "blocks.json"));
  sweep_test::TempDir tmp("robust-plan");
  const BlockStore store(tmp.path());
  const FixedSamples policy;
  WorkList work(plan, selected_jobs(plan, {}), store, policy, false, nullptr);
  const std::int64_t blocks = blocks_for(std::int64_t{1} << 40);
  CHECK(work.plan_round() == static_cast<std::size_t>(4 * blocks));  // 2 jobs x 2 D0
  const WorkList::Queued q = work.queued();
  CHECK(q.samples == 4 * (std::int64_t{1} << 40));
  const std::vector<WorkList::QueuedPoint> points = work.queued_points();
  REQUIRE(points.size() == 4);
  for (const auto& p : points) CHECK(p.tasks == blocks);
  // Issue 36: what is left per point, without taking 2.2e9 tasks (the dry run's count).
  for (const auto& p : points) CHECK(p.samples == std::int64_t{1} << 40);
  const std::optional<BlockTask> t = work.take();
  REQUIRE(t.has_value());
  CHECK(t->block == 0);
  CHECK(t->count == kBlockSamples);
}

TEST_CASE("blocks stored between absent ones are reused, the gaps computed",
          "[sweep][work][robust]") {
  // The ranges around stored blocks: a cache holding blocks 1 and 3 of 5 (n = 2300).
  sweep_test::TempDir tmp("robust-gaps");
  const json small = sweep(2300, {6.25});
  const SweepRunSummary whole = run(small, tmp.path() / "whole");
  const auto blocks_dir = tmp.path() / "whole" / ".cache" / "blocks";
  for (const auto& e : fs::recursive_directory_iterator(blocks_dir)) {
    const std::string name = e.path().filename().string();
    if (e.is_regular_file() && name != "1.json" && name != "3.json") fs::remove(e.path());
  }
  {
    // What each point has left is what its tasks compute: blocks 0, 2 and 4 (500 + 500 + 300).
    const SweepPlan plan = plan_sweep(sweep_from_json(small, "blocks.json"));
    const BlockStore store = BlockStore::of_results(tmp.path() / "whole");
    const FixedSamples policy;
    WorkList work(plan, selected_jobs(plan, {}), store, policy, false, nullptr);
    REQUIRE(work.plan_round() == 6);
    const std::vector<WorkList::QueuedPoint> points = work.queued_points();
    REQUIRE(points.size() == 2);
    std::map<std::size_t, std::int64_t> taken;
    while (const std::optional<BlockTask> t = work.take()) taken[t->job] += t->samples();
    for (const auto& p : points) {
      CHECK(p.samples == 1300);
      CHECK(taken[p.job] == p.samples);
    }
  }
  const SweepRunSummary again = run(small, tmp.path() / "whole");
  CHECK(again.blocks.reused == 2 * 2);    // 2 jobs x blocks 1 and 3
  CHECK(again.blocks.computed == 2 * 3);  // blocks 0, 2 and 4
  CHECK(tallies(again) == tallies(whole));
}
