// The block cache through the runner: blocks written once, reused by later runs and by other
// sweeps, damaged or foreign block files computed again.

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "sweep/cache/block_store.h"
#include "sweep/plan/sweep_plan.h"
#include "sweep/run/sweep_runner.h"
#include "sweep/spec/sweep_spec.h"
#include "sweep/sweep_test_util.h"

using namespace platoon;
using nlohmann::json;
namespace fs = std::filesystem;

namespace {

json tiny_sweep(const std::string& name) {
  json j = json::parse(R"({
    "base": {"coordination": "cacc", "followers": 3, "T": 12, "h": 0.02},
    "axes": [{"field": "d", "values": [2, 6]}, {"field": "r", "values": [1, 2]},
             {"field": "D0", "values": [6.25, 9.25]}],
    "samples": 40, "seed": 5})");
  j["name"] = name;
  return j;
}

SweepRunSummary run(const json& sweep, const fs::path& results, bool force = false) {
  SweepRunOptions o;
  o.results_dir = results;
  o.force = force;
  o.threads = 1;
  return run_sweep(plan_sweep(sweep_from_json(sweep, "tiny.json")), o);
}

std::size_t block_files(const fs::path& results) {
  std::size_t n = 0;
  for (const auto& e : fs::recursive_directory_iterator(results / ".cache" / "blocks"))
    n += e.is_regular_file() && e.path().extension() == ".json";
  return n;
}

}  // namespace

TEST_CASE("a second run of a sweep computes nothing and gives the same tallies", "[sweep][cache]") {
  sweep_test::TempDir dir("cache");
  const auto first = run(tiny_sweep("tiny"), dir.path());
  CHECK(first.jobs_computed == 4);
  CHECK(first.blocks.computed == 8);  // 4 jobs x 2 D0 x 1 block
  CHECK(block_files(dir.path()) == 8);
  const auto second = run(tiny_sweep("tiny"), dir.path());
  CHECK(second.jobs_computed == 0);
  CHECK(second.jobs_reused == 4);
  CHECK(second.blocks.reused == 8);
  REQUIRE(second.records.size() == 4);
  for (std::size_t k = 0; k < 4; ++k) {
    CHECK(second.records[k].reused);
    CHECK(second.records[k].tallies == first.records[k].tallies);
  }
  const auto forced = run(tiny_sweep("tiny"), dir.path(), /*force=*/true);
  CHECK(forced.blocks.computed == 8);
  CHECK(forced.blocks.reused == 0);
  for (std::size_t k = 0; k < 4; ++k) CHECK(forced.records[k].tallies == first.records[k].tallies);
}

TEST_CASE("changing one field reruns exactly one job", "[sweep][cache]") {
  sweep_test::TempDir dir("cache");
  run(tiny_sweep("tiny"), dir.path());
  json changed = tiny_sweep("tiny");
  changed["axes"][0]["values"] = {2, 4};  // d = 6 -> 4: two jobs change (r = 1, 2) ...
  changed["axes"][1]["values"] = {1};     // ... of which one remains
  changed["axes"].push_back({{"field", "kp"}, {"values", {0.03}}});
  const auto r = run(changed, dir.path());
  CHECK(r.records.size() == 2);
  CHECK(r.jobs_computed == 1);
  CHECK(r.jobs_reused == 1);
}

TEST_CASE("a sweep sharing jobs with another costs nothing for them", "[sweep][cache]") {
  sweep_test::TempDir dir("cache");
  run(tiny_sweep("all"), dir.path());
  json subset = tiny_sweep("subset");
  subset.erase("axes");
  subset["axes"] = {{{"field", "D0"}, {"values", {6.25, 9.25}}}};
  subset["groups"] = {{{"fields", {"r", "d"}}, {"values", {{1, 6}, {2, 2}}}}};
  const auto r = run(subset, dir.path());
  CHECK(r.blocks.computed == 0);
  CHECK(r.jobs_reused == 2);
}

TEST_CASE("truncated, damaged or foreign block files are computed again", "[sweep][cache]") {
  sweep_test::TempDir dir("cache");
  const auto first = run(tiny_sweep("tiny"), dir.path());
  const SweepPlan plan = plan_sweep(sweep_from_json(tiny_sweep("tiny"), "tiny.json"));
  const BlockStore store = BlockStore::of_results(dir.path());
  const fs::path f = store.file(plan.jobs[1].id, 9.25, 0);
  const std::string text = sweep_test::read_file(f);
  std::string expect;

  SECTION("truncated") {
    fs::resize_file(f, text.size() / 2);
    expect = "does not parse";
  }
  SECTION("emptied") {
    sweep_test::write_file(f, "");
    expect = "does not parse";
  }
  SECTION("another D0's block under this name") {
    fs::copy_file(store.file(plan.jobs[1].id, 6.25, 0), f, fs::copy_options::overwrite_existing);
    expect = "not block 0 at D0 = 9.25";
  }
  SECTION("another job's block under this name") {
    fs::copy_file(store.file(plan.jobs[2].id, 9.25, 0), f, fs::copy_options::overwrite_existing);
    expect = "another unit";
  }
  SECTION("one digit of the tally changed") {
    std::string t = text;
    const auto at = t.find("\"collisions\":") + 13;
    t[at] = t[at] == '9' ? '8' : static_cast<char>(t[at] + 1);
    sweep_test::write_file(f, t);
    expect = "checksum";
  }
  std::string why;
  CHECK_FALSE(store.find(plan.jobs[1].id, plan.jobs[1].unit, 9.25, 0, &why));
  CHECK_THAT(why, Catch::Contains(expect));
  const auto again = run(tiny_sweep("tiny"), dir.path());
  CHECK(again.blocks.computed == 1);
  CHECK(again.blocks.reused == 7);
  CHECK(again.records[1].tallies == first.records[1].tallies);
  CHECK(store.find(plan.jobs[1].id, plan.jobs[1].unit, 9.25, 0, &why));
}
