#pragma once
//! Where job results live and how they are trusted again.
//!
//! Every finished job is written once, atomically, to the shared cache
//! <results>/.cache/jobs/<id>.json and published (hard link, else copy, then rename) as
//! <results>/<sweep>/jobs/<id>.json. A sweep that shares jobs with another finds them in the cache
//! and costs nothing for them. A job file is trusted only if it parses, is a result document of
//! this schema and model version, carries the job's id and echoes exactly the job's canonical
//! experiment; anything else (truncated, damaged, stale) is logged and treated as missing.

#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "io/provenance.h"
#include "stats/tally.h"
#include "sweep/job_stability.h"
#include "sweep/sweep_plan.h"

namespace platoon {

//! The folders of one sweep's results.
struct ResultLayout {
  std::filesystem::path results_dir;  //!< e.g. "results"
  std::string sweep;                  //!< the sweep's name

  std::filesystem::path sweep_dir() const { return results_dir / sweep; }
  std::filesystem::path jobs_dir() const { return sweep_dir() / "jobs"; }
  std::filesystem::path cache_dir() const { return results_dir / ".cache" / "jobs"; }
  std::filesystem::path job_file(const std::string& id) const {
    return jobs_dir() / (id + ".json");
  }
  std::filesystem::path cache_file(const std::string& id) const {
    return cache_dir() / (id + ".json");
  }
  //! Creates the folders and checks they are writable (ValidationError otherwise).
  void prepare() const;
};

//! One job's outcome, computed now or read back from its file.
struct JobRecord {
  std::size_t index = 0;       //!< into SweepPlan::jobs
  std::vector<Tally> tallies;  //!< one per D0, in the experiment's order
  JobStability stability;
  bool reused = false;        //!< read from a file rather than computed in this run
  nlohmann::json provenance;  //!< of the run that computed it
};

//! The job file's document: io's result document (result_json.h) plus "job_id" and "stability".
nlohmann::json job_document(const SweepJob& job, const std::vector<Tally>& tallies,
                            const RunInfo& info);

//! Reads a job file back; nullopt (with the reason in `why`) when it is missing, truncated, does
//! not parse, or belongs to another id, experiment, schema or model version.
std::optional<JobRecord> read_job_file(const std::filesystem::path& file, const SweepJob& job,
                                       std::string* why);

//! Looks for a trustworthy result of the job: the sweep's own file, then the shared cache; makes
//! sure both places hold it when one does. Damaged files are logged (warn) and ignored.
std::optional<JobRecord> find_job_result(const ResultLayout& layout, const SweepJob& job);

//! Writes a finished job: atomically into the cache, then published into the sweep's jobs folder.
void store_job_result(const ResultLayout& layout, const SweepJob& job,
                      const nlohmann::json& document);

//! Makes `target` the same file as `source` (hard link, else a copy), replacing it atomically.
void publish_file(const std::filesystem::path& source, const std::filesystem::path& target);

}  // namespace platoon
