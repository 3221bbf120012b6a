// sweep/run/work_estimate.h: `platoon sweep --dry-run` says what is left after the cache, and how
// long it takes at each job's measured kernel rate. A half-cached sweep has half the samples left,
// a shorter estimate and rates from its cached blocks; a fresh one is calibrated; a precision
// target gives the first round and its bound; nothing is written.

#include "sweep/run/work_estimate.h"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>
#include <regex>

#include "sweep/plan/sweep_plan.h"
#include "sweep/run/sweep_runner.h"
#include "sweep/spec/sweep_spec.h"
#include "sweep/sweep_test_util.h"

using namespace platoon;
using namespace sweep_test;
using nlohmann::json;

namespace {

json small_sweep(std::int64_t samples) {
  json j = json::parse(R"({"name": "left",
    "base": {"coordination": "cacc", "followers": 4, "T": 6, "h": 0.02, "d": 2},
    "axes": [{"field": "r", "values": [1, 2]}, {"field": "D0", "values": [6.25, 9.25]}],
    "seed": 2})");
  j["samples"] = samples;
  return j;
}

//! The numbers of the dry run's closing lines.
struct DryRun {
  std::int64_t cached = -1, left = -1;
  double seconds = -1;
  std::string text;
};

DryRun dry_run(const fs::path& dir, const json& sweep, const fs::path& results) {
  write_file(dir / "left.json", sweep.dump());
  const fs::path log = dir / "dry.txt";
  fs::remove(log);
  REQUIRE(run_platoon({"sweep", (dir / "left.json").string(), "--dry-run", "--results",
                       results.string(), "--threads", "2"},
                      log) == 0);
  DryRun d;
  d.text = read_file(log);
  std::smatch m;
  if (std::regex_search(d.text, m,
                        std::regex(R"(reused \((\d+) samples\), \d+ to compute, \d+ to extend: )"
                                   R"((\d+) samples left)"))) {
    d.cached = std::stoll(m[1]);
    d.left = std::stoll(m[2]);
  }
  if (std::regex_search(d.text, m, std::regex(R"(estimated time: (?:at least )?([0-9.e+-]+) s)")))
    d.seconds = std::stod(m[1]);
  return d;
}

}  // namespace

TEST_CASE("dry run: a half-cached sweep has less left than a fresh one, at the cache's rate",
          "[sweep][dry-run]") {
  TempDir dir("dry-left");
  const fs::path results = dir.path() / "results";
  const DryRun fresh = dry_run(dir.path(), small_sweep(2000), results);
  INFO(fresh.text);
  CHECK(fresh.cached == 0);
  CHECK(fresh.left == 2 * 2 * 2000);
  CHECK(fresh.seconds > 0);
  CHECK_THAT(fresh.text, Catch::Contains("from a timed calibration"));
  CHECK_FALSE(fs::exists(results));  // a dry run writes nothing

  // Half of it in the cache: samples 0..999 of every (job, D0).
  write_file(dir.path() / "half.json", small_sweep(1000).dump());
  REQUIRE(run_platoon({"sweep", (dir.path() / "half.json").string(), "--results", results.string(),
                       "--no-figures"},
                      dir.path() / "half.txt") == 0);
  const auto blocks_before = block_files(results).size();
  const DryRun half = dry_run(dir.path(), small_sweep(2000), results);
  INFO(half.text);
  CHECK(half.cached == 2 * 2 * 1000);
  CHECK(half.left == 2 * 2 * 1000);
  CHECK(half.left < fresh.left);
  CHECK(half.seconds > 0);
  CHECK_THAT(half.text, Catch::Contains("from their blocks in the cache"));
  CHECK(block_files(results).size() == blocks_before);
  // All of it in the cache: nothing left.
  const DryRun done = dry_run(dir.path(), small_sweep(1000), results);
  CHECK(done.left == 0);
  CHECK_THAT(done.text, Catch::Contains("nothing to compute"));
  // --force: nothing is reused.
  write_file(dir.path() / "left.json", small_sweep(1000).dump());
  fs::remove(dir.path() / "dry.txt");
  REQUIRE(run_platoon({"sweep", (dir.path() / "left.json").string(), "--dry-run", "--force",
                       "--results", results.string()},
                      dir.path() / "dry.txt") == 0);
  CHECK_THAT(read_file(dir.path() / "dry.txt"), Catch::Contains(": 4000 samples left"));
}

TEST_CASE("dry run: the estimate is the samples left over each job's rate and the threads",
          "[sweep][dry-run]") {
  TempDir dir("dry-estimate");
  const SweepPlan plan = plan_sweep(sweep_from_json(small_sweep(1500), "left.json"));
  const WorkEstimate w = estimate_work(plan, {0, 1}, dir.path() / "none", false, 2);
  REQUIRE(w.jobs.size() == 2);
  double one_thread = 0;
  for (const JobWork& jw : w.jobs) {
    CHECK(jw.samples_left == 2 * 1500);
    CHECK(jw.source == RateSource::calibration);
    REQUIRE(jw.samples_per_s > 0);
    one_thread += static_cast<double>(jw.samples_left) / jw.samples_per_s;
  }
  CHECK(w.threads == 2);
  CHECK(w.seconds_left == Approx(one_thread / 2));
  CHECK(w.blocks_to_compute == 2 * 2 * 3);
  // One job selected (a shard): only its work.
  const WorkEstimate one = estimate_work(plan, {1}, dir.path() / "none", false, 2);
  CHECK(one.samples_left == 2 * 1500);
}

TEST_CASE("dry run: under a precision target the first round and the most it can take",
          "[sweep][dry-run]") {
  TempDir dir("dry-target");
  json j = small_sweep(1);
  j.erase("samples");
  j["precision"] = {{"halfwidth", 0.02}, {"max_samples", 6000}};
  const SweepPlan plan = plan_sweep(sweep_from_json(j, "left.json"));
  const WorkEstimate w = estimate_work(plan, {0, 1}, dir.path() / "none", false, 1);
  CHECK(w.precision_target);
  CHECK(w.samples_left == 4 * 500);  // the first block of each of the 4 points
  CHECK(w.samples_at_most == 4 * 6000);
  CHECK(w.seconds_at_most > w.seconds_left);
  const std::string text = describe_work(w);
  CHECK_THAT(text, Catch::Contains("at most 24000 samples") && Catch::Contains("at least"));
}

TEST_CASE("dry run: cross-entropy pilots are counted apart, and a calibration tunes none",
          "[sweep][dry-run][importance]") {
  TempDir dir("dry-pilots");
  json j = small_sweep(1000);
  j["base"]["sampling"] = {{"method", "importance"}, {"pilot_samples", 300}, {"pilot_rounds", 4}};
  const SweepPlan plan = plan_sweep(sweep_from_json(j, "left.json"));
  const WorkEstimate w = estimate_work(plan, {0, 1}, dir.path() / "none", false, 2);
  // 2 jobs x 2 D0, none in the cache: each needs its proposal, at most 4 rounds of 300.
  CHECK(w.proposals_to_tune == 4);
  CHECK(w.pilot_platoons_at_most == 4 * 300 * 4);
  CHECK_THAT(describe_work(w), Catch::Contains("4 cross-entropy proposal(s) to tune first") &&
                                   Catch::Contains("at most 4800 pilot platoons"));
  // The kernel's rate is the samples' rate, not that of a pilot run inside each timing: the
  // same jobs sampled crude are timed within a factor of a few of it, not hundreds.
  json crude = small_sweep(1000);
  const WorkEstimate c = estimate_work(plan_sweep(sweep_from_json(crude, "left.json")), {0, 1},
                                       dir.path() / "none", false, 2);
  REQUIRE(c.seconds_left > 0);
  CHECK(c.proposals_to_tune == 0);
  CHECK(w.seconds_left < 20 * c.seconds_left);

  // Once the sweep ran, its proposals are stored: a second estimate has none to tune.
  write_file(dir.path() / "left.json", j.dump());
  REQUIRE(run_platoon({"sweep", (dir.path() / "left.json").string(), "--results",
                       (dir.path() / "out").string(), "--threads", "2"},
                      dir.path() / "run.txt") == 0);
  const WorkEstimate again = estimate_work(plan, {0, 1}, dir.path() / "out", false, 2);
  CHECK(again.proposals_to_tune == 0);
  CHECK_THAT(read_file(dir.path() / "run.txt"), Catch::Contains("proposal tuned"));
}
