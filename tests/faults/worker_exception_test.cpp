// An exception thrown inside one OpenMP worker, on the path `platoon sweep` takes (run_sweep ->
// parallel_for -> a block task), is caught in its worker: a fault while computing fails that job
// alone (reported with its message, the others finished and stored), a fault while storing stops
// the run with its message; no crash, no std::terminate, nothing half-written (issue 4, issue 9).

#include <stdlib.h>

#include <atomic>
#include <catch2/catch.hpp>
#include <filesystem>
#include <stdexcept>
#include <string>

#include "io/json_text.h"
#include "support/temp_dir.h"
#include "sweep/cache/block_store.h"
#include "sweep/plan/sweep_plan.h"
#include "sweep/run/sweep_runner.h"
#include "sweep/spec/sweep_spec.h"

using namespace platoon;
namespace fs = std::filesystem;

namespace {

using TempDir = platoon::test::TempDir;

SweepPlan small_plan() {
  const auto j =
      parse_json_text(R"({"name": "faults", "base": {"coordination": "cacc", "followers": 4,
      "T": 5, "D0": [6.25, 8.25]}, "axes": [{"field": "d", "values": [2, 4, 6, 8]}], "samples": 2048})",
                      "faults.json");
  return plan_sweep(sweep_from_json(j, "faults.json"));
}

void no_temporaries(const fs::path& dir) {
  for (const auto& entry : fs::recursive_directory_iterator(dir))
    CHECK(entry.path().filename().string().find(".tmp.") == std::string::npos);
}

}  // namespace

TEST_CASE("an exception while computing one job fails that job only", "[faults]") {
  TempDir dir;
  const SweepPlan plan = small_plan();
  REQUIRE(plan.jobs.size() == 4);
  SweepRunOptions options;
  options.results_dir = dir.path;
  options.threads = 2;
  options.compute = [](const SweepPlan& p, const BlockTask& t, const RunControl& c) {
    if (t.job == 2 && t.block == 3) throw std::runtime_error("injected fault in a worker");
    return compute_block_task(p, t, c);
  };
  const SweepRunSummary r = run_sweep(plan, options);
  REQUIRE(r.failures.size() == 1);
  CHECK(r.failures[0].index == 2);
  CHECK_THAT(r.failures[0].message, Catch::Contains("injected fault in a worker"));
  CHECK(r.records.size() == 3);
  no_temporaries(dir.path);

  // A run without the fault afterwards computes only what the failing job lacks.
  SweepRunOptions again;
  again.results_dir = dir.path;
  again.threads = 2;
  const SweepRunSummary fixed = run_sweep(plan, again);
  CHECK(fixed.failures.empty());
  CHECK(fixed.jobs_computed == 1);
  CHECK(fixed.jobs_reused == 3);
}

TEST_CASE("an exception while storing stops the sweep with its message", "[faults]") {
  TempDir dir;
  const SweepPlan plan = small_plan();
  struct ThrowingProgress : SweepProgress {
    std::atomic<int> blocks{0};
    void samples_done(std::int64_t) override {
      if (++blocks == 5) throw std::runtime_error("injected fault after a store");
    }
  } progress;
  SweepRunOptions options;
  options.results_dir = dir.path;
  options.threads = 2;
  options.progress = &progress;
  CHECK_THROWS_WITH(run_sweep(plan, options), "injected fault after a store");
  no_temporaries(dir.path);
  // Every block stored before is whole and trusted by the next run.
  SweepRunOptions again;
  again.results_dir = dir.path;
  again.threads = 2;
  const SweepRunSummary r = run_sweep(plan, again);
  CHECK(r.blocks.reused >= 5);
  CHECK(r.failures.empty());
}

TEST_CASE("an exception in a worker of a single run (simulate) is rethrown with its message",
          "[faults]") {
  const SweepPlan plan = small_plan();
  for (int threads : {1, 2}) {
    RunControl control;
    control.threads = threads;
    control.chunk_samples = 256;
    std::atomic<int> calls{0};
    control.on_samples_done = [&](std::int64_t) {
      if (++calls == 5) throw std::logic_error("fault in chunk 5");
    };
    CHECK_THROWS_WITH(simulate(plan.jobs[0].experiment, control), "fault in chunk 5");
  }
}
