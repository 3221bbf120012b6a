// Merging shard outputs: every block found once, copied unchanged, disagreeing copies refused.
#include "sweep/cache/shard_merge.h"

#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "support/temp_dir.h"
#include "sweep/cache/block_store.h"
#include "sweep/plan/sweep_plan.h"
#include "sweep/run/sweep_runner.h"
#include "sweep/spec/sweep_spec.h"

using namespace platoon;
namespace fs = std::filesystem;

namespace {

SweepPlan plan_of_three() {
  const nlohmann::json j = {
      {"name", "merge_me"},
      {"base", {{"coordination", "cacc"}, {"followers", 5}, {"T", 16}, {"h", 0.01}}},
      {"axes", {{{"field", "d"}, {"values", {2, 4, 6}}}, {{"field", "D0"}, {"values", {7.25}}}}},
      {"samples", 620},
      {"seed", 5}};
  return plan_sweep(sweep_from_json(j, "shard_merge_test"));
}

SweepRunSummary run_jobs(const SweepPlan& plan, const fs::path& results,
                         std::vector<std::size_t> only) {
  SweepRunOptions o;
  o.results_dir = results;
  o.threads = 1;
  o.only = std::move(only);
  return run_sweep(plan, o);
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

using TempDir = platoon::test::TempDir;

}  // namespace

TEST_CASE("layout_for_sweep_dir splits results/<sweep>") {
  CHECK(layout_for_sweep_dir("results/smoke").results_dir == "results");
  CHECK(layout_for_sweep_dir("results/smoke/").sweep == "smoke");
  CHECK(layout_for_sweep_dir("smoke").results_dir == ".");
  CHECK_THROWS(layout_for_sweep_dir("."));
}

TEST_CASE("merge_shard_outputs gathers shards written in different folders") {
  TempDir tmp;
  const SweepPlan plan = plan_of_three();
  const fs::path a = tmp.path / "a", b = tmp.path / "b";
  run_jobs(plan, a, {0, 2});
  run_jobs(plan, b, {1});
  const ResultLayout into = layout_for_sweep_dir(tmp.path / "merged" / plan.spec.name);
  const SweepRunSummary whole = run_jobs(plan, tmp.path / "whole", {});

  SECTION("all found, files copied unchanged, tallies those of one run") {
    // the spellings of a shard folder: results folder, cache folder, blocks folder
    for (const auto& dirs : {std::vector<fs::path>{a, b},
                             std::vector<fs::path>{a / ".cache", b / ".cache" / "blocks"}}) {
      const ShardMergeResult m = merge_shard_outputs(plan, dirs, into);
      REQUIRE(m.missing.empty());
      REQUIRE(m.summary.records.size() == 3);
      for (std::size_t k = 0; k < 3; ++k) {
        CHECK(m.summary.records[k].index == k);
        CHECK(m.summary.records[k].tallies == whole.records[k].tallies);
      }
      const BlockStore mine = BlockStore::of_results(into.results_dir);
      const BlockStore theirs = BlockStore::of_results(b);
      CHECK(slurp(mine.file(plan.jobs[1].id, 7.25, 1)) ==
            slurp(theirs.file(plan.jobs[1].id, 7.25, 1)));
    }
    const ShardMergeResult again = merge_shard_outputs(plan, {a, b}, into);
    CHECK(again.already_there == 3 * 2);  // 3 jobs x 2 blocks (500 + 120)
    CHECK(again.imported == 0);
  }
  SECTION("a missing shard is reported, not papered over") {
    const ShardMergeResult m = merge_shard_outputs(plan, {a}, into);
    REQUIRE(m.missing.size() == 1);
    CHECK(m.missing[0].job == 1);
    CHECK(m.missing[0].blocks == 2);
    CHECK(m.summary.records.empty());
  }
  SECTION("two copies of a block with different tallies are refused") {
    // Another seed's block copied under job 1's name, its checksum and identity kept consistent
    // by rewriting it as a block of job 1: the same samples with other numbers.
    const BlockStore theirs = BlockStore::of_results(b);
    std::string why;
    Block other =
        *BlockStore::of_results(a).find(plan.jobs[0].id, plan.jobs[0].unit, 7.25, 0, &why);
    other.unit_id = plan.jobs[1].id;
    other.unit = plan.jobs[1].unit;
    const fs::path c = tmp.path / "c";
    BlockStore::of_results(c).store(other);
    REQUIRE(other.tally != theirs.find(plan.jobs[1].id, plan.jobs[1].unit, 7.25, 0, &why)->tally);
    CHECK_THROWS_WITH(merge_shard_outputs(plan, {a, b, c}, into),
                      Catch::Contains("different tallies"));
  }
}

TEST_CASE("merge copies block files: damage to a shard's copy cannot reach the merged one",
          "[merge][robust]") {
  TempDir tmp;
  const SweepPlan plan = plan_of_three();
  const fs::path a = tmp.path / "a";
  run_jobs(plan, a, {});
  const ResultLayout into = layout_for_sweep_dir(tmp.path / "merged" / plan.spec.name);
  const ShardMergeResult m = merge_shard_outputs(plan, {a}, into);
  REQUIRE(m.missing.empty());
  REQUIRE(m.imported == 3 * 2);
  const fs::path theirs = BlockStore::of_results(a).file(plan.jobs[1].id, 7.25, 0);
  const fs::path mine = BlockStore::of_results(into.results_dir).file(plan.jobs[1].id, 7.25, 0);
  CHECK(fs::hard_link_count(mine) == 1);
  CHECK_FALSE(fs::equivalent(mine, theirs));
  const std::string before = slurp(mine);
  {
    std::fstream f(theirs, std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(10);
    f.put('#');  // the shard's copy damaged in place
  }
  CHECK(slurp(mine) == before);
  std::string why;
  CHECK(BlockStore::of_results(into.results_dir)
            .find(plan.jobs[1].id, plan.jobs[1].unit, 7.25, 0, &why)
            .has_value());
}

TEST_CASE("merge stops between blocks when the cancel flag is set", "[merge][robust]") {
  TempDir tmp;
  const SweepPlan plan = plan_of_three();
  run_jobs(plan, tmp.path / "a", {});
  const ResultLayout into = layout_for_sweep_dir(tmp.path / "merged" / plan.spec.name);
  std::atomic<bool> cancel{true};
  CHECK_THROWS_AS(merge_shard_outputs(plan, {tmp.path / "a"}, into, &cancel), Cancelled);
}
