// Merging shard outputs: every job found once, copied unchanged, disagreeing copies refused.
#include "sweep/shard_merge.h"

#include <unistd.h>

#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "io/provenance.h"
#include "sweep/job_store.h"
#include "sweep/sweep_plan.h"
#include "sweep/sweep_runner.h"
#include "sweep/sweep_spec.h"
#include "support/temp_dir.h"

using namespace platoon;
namespace fs = std::filesystem;

namespace {

SweepPlan plan_of_three() {
  const nlohmann::json j = {
      {"name", "merge_me"},
      {"base", {{"coordination", "cacc"}, {"followers", 5}, {"T", 16}, {"h", 0.01}}},
      {"axes", {{{"field", "d"}, {"values", {2, 4, 6}}}, {{"field", "D0"}, {"values", {7.25}}}}},
      {"samples", 20},
      {"seed", 5}};
  return plan_sweep(sweep_from_json(j, "shard_merge_test"));
}

void store(const ResultLayout& layout, const SweepJob& job, std::int64_t first = 0) {
  layout.prepare();
  RunControl control;
  control.threads = 1;
  RunInfo info = start_run(job.experiment.seed, 1);
  const auto tallies = run_job_range(job, first, job.experiment.samples, control);
  finish_run(info);
  store_job_result(layout, job, job_document(job, tallies, info));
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
  const ResultLayout a{tmp.path / "a", plan.spec.name}, b{tmp.path / "b", plan.spec.name};
  store(a, plan.jobs[0]);
  store(a, plan.jobs[2]);
  store(b, plan.jobs[1]);
  const ResultLayout into = layout_for_sweep_dir(tmp.path / "merged" / plan.spec.name);

  SECTION("all found, files copied unchanged") {
    // the three spellings of a shard folder: results folder, sweep folder, jobs folder
    for (const auto& dirs : {std::vector<fs::path>{a.results_dir, b.results_dir},
                             std::vector<fs::path>{a.sweep_dir(), b.jobs_dir()}}) {
      const ShardMergeResult m = merge_shard_outputs(plan, dirs, into);
      REQUIRE(m.missing.empty());
      REQUIRE(m.records.size() == 3);
      for (std::size_t k = 0; k < 3; ++k) CHECK(m.records[k].index == k);
      CHECK(slurp(into.job_file(plan.jobs[1].id)) == slurp(b.job_file(plan.jobs[1].id)));
      CHECK(fs::exists(into.cache_file(plan.jobs[1].id)));
    }
    const ShardMergeResult again = merge_shard_outputs(plan, {a.results_dir, b.results_dir}, into);
    CHECK(again.already_there == 3);
    CHECK(again.copied == 0);
  }
  SECTION("a missing shard is reported, not papered over") {
    const ShardMergeResult m = merge_shard_outputs(plan, {a.results_dir}, into);
    CHECK(m.missing == std::vector<std::size_t>{1});
    CHECK(m.records.empty());
  }
  SECTION("two copies of a job with different tallies are refused") {
    const ResultLayout c{tmp.path / "c", plan.spec.name};
    store(c, plan.jobs[1], /*first=*/1000);  // other samples: another tally under the same id
    std::string why;
    REQUIRE(read_job_file(c.job_file(plan.jobs[1].id), plan.jobs[1], &why)->tallies !=
            read_job_file(b.job_file(plan.jobs[1].id), plan.jobs[1], &why)->tallies);
    CHECK_THROWS_WITH(
        merge_shard_outputs(plan, {a.results_dir, b.results_dir, c.results_dir}, into),
        Catch::Contains("different tallies"));
  }
}
