// What the job life cycle (work_list.h) tells a sweep's progress: each job ends once, after its
// last round, as the k-th of n with k < n, under a precision target (many rounds) as with a fixed
// n (one round); a run that finds everything in the cache ends no job.

#include <catch2/catch.hpp>
#include <map>
#include <nlohmann/json.hpp>

#include "sweep/plan/sweep_plan.h"
#include "sweep/run/sweep_progress.h"
#include "sweep/run/sweep_runner.h"
#include "sweep/spec/sweep_spec.h"
#include "sweep/sweep_test_util.h"

using namespace platoon;
using nlohmann::json;

namespace {

struct JobCounter : SweepProgress {
  std::map<std::size_t, int> ended;                        //!< plan index -> times ended
  std::vector<std::pair<std::size_t, std::size_t>> calls;  //!< (k, n)
  int later_rounds = 0;
  void more(std::size_t, std::int64_t) override { ++later_rounds; }
  void job_end(const SweepJob& job, std::size_t k, std::size_t n, double) override {
    ++ended[job.index];
    calls.emplace_back(k, n);
  }
};

json sweep(bool target) {
  json j = json::parse(R"({"name": "counted",
    "base": {"coordination": "cacc", "followers": 4, "T": 6, "h": 0.02, "d": 2},
    "axes": [{"field": "r", "values": [1, 2, 3]},
             {"field": "D0", "values": [4.75, 6.75, 8.75, 9.75]}], "seed": 5})");
  if (target)
    j["precision"] = {{"halfwidth", 0.02}, {"max_samples", 8000}};
  else
    j["samples"] = 1200;
  return j;
}

void check_counts(bool target) {
  sweep_test::TempDir dir("job-progress");
  const SweepPlan plan = plan_sweep(sweep_from_json(sweep(target), "counted.json"));
  JobCounter c;
  SweepRunOptions o;
  o.results_dir = dir.path();
  o.threads = 2;
  o.progress = &c;
  const SweepRunSummary s = run_sweep(plan, o);
  REQUIRE(s.records.size() == 3);
  if (target) CHECK(c.later_rounds > 2);  // the case of the issue: rounds are not jobs
  CHECK(c.ended.size() == 3);
  for (const auto& [job, times] : c.ended) CHECK(times == 1);  // once, not once per round
  REQUIRE(c.calls.size() == 3);
  for (std::size_t i = 0; i < c.calls.size(); ++i) {
    CHECK(c.calls[i].first == i);                 // k counts the jobs ended so far
    CHECK(c.calls[i].first < c.calls[i].second);  // never "job 468/42"
    CHECK(c.calls[i].second == 3);
  }
  // Everything in the cache: nothing computed, no job "done".
  JobCounter again;
  o.progress = &again;
  run_sweep(plan, o);
  CHECK(again.calls.empty());
}

}  // namespace

TEST_CASE("each job ends once as k of n with k < n under a precision target", "[sweep][progress]") {
  check_counts(true);
}

TEST_CASE("each job ends once as k of n with k < n with a fixed n", "[sweep][progress]") {
  check_counts(false);
}
