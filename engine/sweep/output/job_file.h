#pragma once
//! The per-job result files of a sweep, <results>/<sweep>/jobs/<id>.json, for people and scripts:
//! the result document of `platoon run --out` (io/result_json.h: schema and model versions,
//! provenance, the experiment echoed, per D0 the metrics and the lossless tally) plus "job_id",
//! "unit" (the identity the id hashes), "stability" and "blocks" (how many of its blocks were
//! reused, computed and extended, and where they are). They are written from the blocks at the end
//! of every run; the cache, not these files, is what later runs trust, so they are never read back.

#include <atomic>
#include <nlohmann/json.hpp>
#include <vector>

#include "io/provenance.h"
#include "sweep/cache/job_assembly.h"
#include "sweep/output/result_layout.h"
#include "sweep/plan/sweep_plan.h"

namespace platoon {

//! The document of one job.
nlohmann::json job_document(const SweepJob& job, const JobRecord& record, const RunInfo& info);

//! Writes jobs/<id>.json for every record (atomically) and removes every other job file from
//! jobs/ (jobs of an earlier version of the sweep, of failed jobs) and the temporaries of writers
//! that are gone, so the folder holds exactly the plan's jobs that are done. When `cancel` is set
//! it stops between files with Cancelled (the next run writes them all again).
void write_job_files(const SweepPlan& plan, const std::vector<JobRecord>& records,
                     const ResultLayout& layout, const RunInfo& info,
                     const std::atomic<bool>* cancel = nullptr);

}  // namespace platoon
