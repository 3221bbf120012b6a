//! libFuzzer target: the sweep file reader (sweep_spec.h) and the planner (sweep_plan.h), the path
//! `platoon sweep FILE` and `--dry-run` take before any work starts (issue 4).
//!
//! Properties checked on every input:
//!  - bad input is reported only as a ValidationError (exit 2 in the command); any other exception
//!    escapes, aborts, and is a finding;
//!  - no sanitizer report; no hang or unbounded memory (libFuzzer's -timeout and -rss_limit_mb);
//!  - a plan's jobs have distinct ids and shards partition them.
//! Stability sweeps ("kind": "stability") write files, so only their kind is read here.

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <set>
#include <string>

#include "io/json_text.h"
#include "model/validate.h"
#include "model/validation_error.h"
#include "sweep/plan/sweep_plan.h"
#include "sweep/spec/sweep_spec.h"

namespace {

constexpr std::size_t kMaxPlannedJobs = 2000;  //!< larger legal plans are skipped (time per input)

[[noreturn]] void fail(const char* what, const std::string& detail) {
  std::fprintf(stderr, "sweep_fuzzer: %s\n%s\n", what, detail.c_str());
  std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace platoon;
  const std::string text(reinterpret_cast<const char*>(data), size);
  const std::string where = "fuzz.json";
  try {
    const nlohmann::json j = parse_json_text(text, where);
    if (sweep_kind(j, where) == "stability") return 0;
    SweepSpec spec;
    try {
      spec = sweep_from_json(j, where);  // as load_sweep_file does, from text instead of a file
    } catch (const FieldError& e) {
      throw with_line(e, text);
    }
    // A fuzzing budget, not a rule of the tool: plans above kMaxSweepJobs must be refused at once,
    // plans up to it are legal but too slow to expand for every input.
    std::size_t jobs = 1;
    for (const auto& axis : spec.axes)
      jobs = std::min(jobs * axis.values.size(), kMaxSweepJobs + 1);
    if (jobs > kMaxPlannedJobs && jobs <= kMaxSweepJobs) return 0;
    const SweepPlan plan = plan_sweep(spec);
    if (jobs > kMaxSweepJobs)
      fail("a sweep above kMaxSweepJobs was expanded", std::to_string(plan.jobs.size()));
    (void)describe_plan(plan);
    std::set<std::string> ids;
    for (const auto& job : plan.jobs) {
      if (!ids.insert(job.id).second) fail("two jobs of a plan share an id", job.id);
      (void)job.label();
    }
    std::size_t sharded = 0;
    for (int i = 0; i < 3; ++i) sharded += shard_jobs(plan, i, 3).size();
    if (sharded != plan.jobs.size()) fail("shards do not partition the jobs", spec.name);
  } catch (const ValidationError&) {
    return 0;
  }
  return 0;
}
