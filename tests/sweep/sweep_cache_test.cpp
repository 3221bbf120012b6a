// The runner's cache: jobs written once, reused by later runs and by other sweeps, damaged files
// recomputed.

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "sweep/job_store.h"
#include "sweep/sweep_plan.h"
#include "sweep/sweep_runner.h"
#include "sweep/sweep_spec.h"
#include "sweep_test_util.h"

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

}  // namespace

TEST_CASE("a second run of a sweep runs nothing and gives the same tallies", "[sweep][cache]") {
  sweep_test::TempDir dir("cache");
  const auto first = run(tiny_sweep("tiny"), dir.path());
  CHECK(first.computed == 4);
  CHECK(first.reused == 0);
  CHECK(sweep_test::job_files(dir.path() / "tiny" / "jobs").size() == 4);
  CHECK(sweep_test::job_files(dir.path() / ".cache" / "jobs").size() == 4);
  const auto second = run(tiny_sweep("tiny"), dir.path());
  CHECK(second.computed == 0);
  CHECK(second.reused == 4);
  REQUIRE(second.records.size() == 4);
  for (std::size_t k = 0; k < 4; ++k) {
    CHECK(second.records[k].reused);
    CHECK(second.records[k].tallies == first.records[k].tallies);
  }
  const auto forced = run(tiny_sweep("tiny"), dir.path(), /*force=*/true);
  CHECK(forced.computed == 4);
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
  CHECK(r.computed == 1);
  CHECK(r.reused == 1);
}

TEST_CASE("a sweep sharing jobs with another costs nothing for them", "[sweep][cache]") {
  sweep_test::TempDir dir("cache");
  run(tiny_sweep("all"), dir.path());
  json subset = tiny_sweep("subset");
  subset.erase("axes");
  subset["axes"] = {{{"field", "D0"}, {"values", {6.25, 9.25}}}};
  subset["groups"] = {{{"fields", {"r", "d"}}, {"values", {{1, 6}, {2, 2}}}}};
  const auto r = run(subset, dir.path());
  CHECK(r.computed == 0);
  CHECK(r.reused == 2);
  CHECK(sweep_test::job_files(dir.path() / "subset" / "jobs").size() == 2);
  // Published by hard link: the same file as the cache's.
  for (const auto& f : sweep_test::job_files(dir.path() / "subset" / "jobs"))
    CHECK(fs::equivalent(f, dir.path() / ".cache" / "jobs" / f.filename()));
}

TEST_CASE("truncated, damaged or foreign job files are recomputed", "[sweep][cache]") {
  sweep_test::TempDir dir("cache");
  const auto first = run(tiny_sweep("tiny"), dir.path());
  const SweepPlan plan = plan_sweep(sweep_from_json(tiny_sweep("tiny"), "tiny.json"));
  const ResultLayout layout{dir.path(), "tiny"};

  SECTION("truncated in place (the cache shares the inode)") {
    const fs::path f = layout.job_file(plan.jobs[1].id);
    const std::string text = sweep_test::read_file(f);
    fs::resize_file(f, text.size() / 2);
    std::string why;
    CHECK_FALSE(read_job_file(f, plan.jobs[1], &why));
    CHECK_THAT(why, Catch::Contains("does not parse"));
  }
  SECTION("emptied") {
    sweep_test::write_file(layout.cache_file(plan.jobs[1].id), "");
  }
  SECTION("another job's file under this id") {
    fs::remove(layout.job_file(plan.jobs[1].id));
    fs::copy_file(layout.cache_file(plan.jobs[2].id), layout.cache_file(plan.jobs[1].id),
                  fs::copy_options::overwrite_existing);
  }
  SECTION("another model version") {
    json doc = json::parse(sweep_test::read_file(layout.cache_file(plan.jobs[1].id)));
    doc["model_version"] = 9999;
    fs::remove(layout.job_file(plan.jobs[1].id));
    sweep_test::write_file(layout.cache_file(plan.jobs[1].id), doc.dump());
  }
  SECTION("a tally that does not match its experiment") {
    json doc = json::parse(sweep_test::read_file(layout.cache_file(plan.jobs[1].id)));
    doc["results"][0]["tally"]["samples"] = 41;
    fs::remove(layout.job_file(plan.jobs[1].id));
    sweep_test::write_file(layout.cache_file(plan.jobs[1].id), doc.dump());
  }
  const auto again = run(tiny_sweep("tiny"), dir.path());
  CHECK(again.computed == 1);
  CHECK(again.reused == 3);
  CHECK(again.records[1].tallies == first.records[1].tallies);
  std::string why;
  CHECK(read_job_file(layout.job_file(plan.jobs[1].id), plan.jobs[1], &why));
  CHECK(read_job_file(layout.cache_file(plan.jobs[1].id), plan.jobs[1], &why));
}

TEST_CASE("job ranges merge into the whole job, bit for bit", "[sweep][runner]") {
  const SweepPlan plan = plan_sweep(sweep_from_json(tiny_sweep("tiny"), "tiny.json"));
  const SweepJob& job = plan.jobs[3];
  RunControl c;
  c.threads = 1;
  std::vector<Tally> whole = run_job_range(job, 0, job.experiment.samples, c);
  std::vector<Tally> parts = run_job_range(job, 0, 13, c);
  const std::vector<Tally> rest = run_job_range(job, 13, job.experiment.samples - 13, c);
  for (std::size_t k = 0; k < parts.size(); ++k) parts[k].merge(rest[k]);
  CHECK(parts == whole);
}

TEST_CASE("a set cancel flag stops the runner with finished jobs kept", "[sweep][runner]") {
  sweep_test::TempDir dir("cache");
  std::atomic<bool> cancel{false};
  struct CancelAfterFirst : SweepProgress {
    std::atomic<bool>* flag;
    void job_end(const SweepJob&, std::size_t, std::size_t, double) override { flag->store(true); }
  } progress;
  progress.flag = &cancel;
  SweepRunOptions o;
  o.results_dir = dir.path();
  o.threads = 1;
  o.cancel = &cancel;
  o.progress = &progress;
  const SweepPlan plan = plan_sweep(sweep_from_json(tiny_sweep("tiny"), "tiny.json"));
  CHECK_THROWS_AS(run_sweep(plan, o), Cancelled);
  CHECK(sweep_test::job_files(dir.path() / "tiny" / "jobs").size() == 1);
}
