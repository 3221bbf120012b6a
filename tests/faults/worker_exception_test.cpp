// An exception thrown inside one OpenMP worker, on the path `platoon sweep` takes (run_sweep ->
// simulate -> parallel_for), is caught in its worker and rethrown to the caller with its message:
// no crash, no std::terminate, finished jobs kept on disk and nothing half-written (issue 4).

#include <stdlib.h>

#include <atomic>
#include <catch2/catch.hpp>
#include <filesystem>
#include <stdexcept>
#include <string>

#include "io/json_text.h"
#include "sweep/job_store.h"
#include "sweep/sweep_plan.h"
#include "sweep/sweep_runner.h"
#include "sweep/sweep_spec.h"
#include "support/temp_dir.h"

using namespace platoon;
namespace fs = std::filesystem;

namespace {

using TempDir = platoon::test::TempDir;

//! Throws from a worker thread once `after` progress reports arrived (of the third job onwards).
struct ThrowingProgress : SweepProgress {
  std::atomic<int> jobs_started{0}, reports{0};
  void job_begin(const SweepJob&, std::size_t, std::size_t) override { ++jobs_started; }
  void samples_done(std::int64_t) override {
    ++reports;
    if (jobs_started.load() >= 3) throw std::runtime_error("injected fault in a worker");
  }
};

SweepPlan small_plan() {
  const auto j =
      parse_json_text(R"({"name": "faults", "base": {"coordination": "cacc", "followers": 4,
      "T": 5, "D0": [6.25, 8.25]}, "axes": [{"field": "d", "values": [2, 4, 6, 8]}], "samples": 4096})",
                      "faults.json");
  return plan_sweep(sweep_from_json(j, "faults.json"));
}

}  // namespace

TEST_CASE("an exception in one OpenMP worker of a sweep is reported, not a crash", "[faults]") {
  TempDir dir;
  const SweepPlan plan = small_plan();
  REQUIRE(plan.jobs.size() == 4);
  ThrowingProgress progress;
  SweepRunOptions options;
  options.results_dir = dir.path;
  options.threads = 2;
  options.progress = &progress;
  CHECK_THROWS_WITH(run_sweep(plan, options), "injected fault in a worker");
  CHECK(progress.jobs_started.load() == 3);

  // The two jobs finished before the fault are on disk and trusted; the failing one is not there.
  const ResultLayout layout{dir.path, "faults"};
  for (std::size_t k = 0; k < plan.jobs.size(); ++k) {
    std::string why;
    const auto rec = read_job_file(layout.job_file(plan.jobs[k].id), plan.jobs[k], &why);
    INFO("job " << k << ": " << why);
    CHECK(rec.has_value() == (k < 2));
  }
  for (const auto& entry : fs::recursive_directory_iterator(dir.path))
    CHECK(entry.path().filename().string().find(".tmp.") == std::string::npos);

  // A run without the fault afterwards reuses the two and computes the rest.
  SweepRunOptions again;
  again.results_dir = dir.path;
  again.threads = 2;
  const SweepRunSummary summary = run_sweep(plan, again);
  CHECK(summary.reused == 2);
  CHECK(summary.computed == 2);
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
