#pragma once
//! The planner: a sweep expanded into jobs, each one experiment over the sweep's D0 list, with a
//! stable id (job_id.h: the id of the job's cache unit, the same whatever n and the D0 list). The
//! job list is what a runner, a shard or an MPI rank divides.

#include <atomic>
#include <cstddef>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "model/scenario.h"
#include "sweep/spec/sweep_spec.h"

namespace platoon {

struct SweepJob {
  std::size_t index = 0;  //!< position in the plan (the product's order, first axis slowest)
  std::string id;         //!< unit_id(experiment): the job id of tables, the cache unit's key
  Experiment experiment;
  nlohmann::json canonical;  //!< experiment_to_json(experiment)
  nlohmann::json unit;  //!< the unit's identity (unit_identity_json, negative zeros made positive)
  nlohmann::json
      varying;  //!< {field: value} of the axes and groups (D0 excluded), canonical values
  //! "r=2 d=4" (the varying fields), or "base" for a sweep without axes.
  std::string label() const;
};

struct SweepPlan {
  SweepSpec spec;
  std::vector<SweepJob> jobs;
  //! Samples of all jobs together (samples x D0 values, summed).
  std::int64_t total_samples() const;
};

//! Most jobs a sweep may expand into. Found while fuzzing the planner (issue 4): a hand-built 1.2
//! KB file with 12 axes of 10 values asked for 10^12 jobs; the planner grew to 24 GB (deaf to
//! SIGINT) until the OOM killer stopped it. Now it is a ValidationError before anything is
//! expanded.
inline constexpr std::size_t kMaxSweepJobs = 100000;

//! Expands the sweep; every job's experiment is read and validated (errors name the axis or group
//! that set the bad value and the file); two jobs that are the same experiment (the same id: the
//! sweep's jobs share n and the D0 list) are a ValidationError naming both. When `cancel` is set
//! it stops between jobs with Cancelled (kernel/simulate.h).
SweepPlan plan_sweep(const SweepSpec& spec, const std::atomic<bool>* cancel = nullptr);

//! The jobs of shard i of K (0 <= i < K): those with index % K == i.
std::vector<std::size_t> shard_jobs(const SweepPlan& plan, int shard_index, int shard_count);

//! One line per job for --dry-run: index, id, the varying fields and D0 count.
std::string describe_plan(const SweepPlan& plan);
//! The same for the jobs `only` (plan indices) of a part of the sweep named `part` ("shard 0/3").
std::string describe_plan(const SweepPlan& plan, const std::vector<std::size_t>& only,
                          const std::string& part);

}  // namespace platoon
