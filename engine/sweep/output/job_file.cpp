#include "sweep/output/job_file.h"

#include <fmt/format.h>

#include <set>
#include <system_error>

#include "io/atomic_file.h"
#include "io/json_text.h"
#include "io/result_json.h"
#include "kernel/simulate.h"
#include "sweep/cache/cache_layout.h"
#include "sweep/sweep_log.h"

namespace platoon {

namespace fs = std::filesystem;

namespace {

bool is_job_file_name(const std::string& name) {
  if (name.size() != 21 || name.compare(16, 5, ".json") != 0) return false;
  for (std::size_t k = 0; k < 16; ++k)
    if (!((name[k] >= '0' && name[k] <= '9') || (name[k] >= 'a' && name[k] <= 'f'))) return false;
  return true;
}

//! Whether `content` is a job file this tool wrote for job `id`: a result document (schema and
//! model versions, provenance with the tool's version) carrying that job_id, its unit and its
//! blocks. What is deleted as a stale job file must be one (issue 36: a 16-hex *.json that was
//! not one of ours was deleted, through a link at jobs/).
bool is_own_job_file(const std::string& content, const std::string& id) {
  const nlohmann::json doc = parse_json_text(content, "job file");
  if (!doc.is_object()) return false;
  const auto job_id = doc.find("job_id");
  const auto blocks = doc.find("blocks");
  const auto provenance = doc.find("provenance");
  return job_id != doc.end() && *job_id == id && doc.contains("schema_version") &&
         doc.contains("unit") && blocks != doc.end() && blocks->is_object() &&
         blocks->contains("layout_version") && provenance != doc.end() && provenance->is_object() &&
         provenance->contains("tool_version");
}

//! A temporary in jobs/ that could be ours: to become a job file, and empty or JSON so far.
bool is_job_temporary(const std::string& target, const std::string& head) {
  return is_job_file_name(target) && (head.empty() || head[0] == '{') &&
         looks_like_own_text(target, head);
}

}  // namespace

nlohmann::json job_document(const SweepJob& job, const JobRecord& record, const RunInfo& info) {
  nlohmann::json doc = result_to_json(job.experiment, record.tallies, info);
  doc["job_id"] = job.id;
  doc["unit"] = job.unit;
  doc["stability"] = job_stability_to_json(record.stability, job.experiment);
  doc["blocks"] = {{"block_samples", kBlockSamples},
                   {"layout_version", kCacheLayoutVersion},
                   {"per_D0", blocks_for(job.experiment.samples)},
                   {"reused", record.blocks.reused},
                   {"computed", record.blocks.computed},
                   {"extended", record.blocks.extended},
                   {"samples_computed", record.blocks.samples_computed},
                   {"cache", fmt::format(".cache/blocks/{}/", job.id)}};
  if (!record.provenance.empty()) doc["provenance"] = record.provenance;
  return doc;
}

void write_job_files(const SweepPlan& plan, const std::vector<JobRecord>& records,
                     const ResultLayout& layout, const RunInfo& info,
                     const std::atomic<bool>* cancel) {
  std::set<std::string> keep;
  // jobs/ opened beneath the results folder: a link there (or above it) is refused, never
  // written through (issue 36).
  const Folder jobs = layout.folder(layout.jobs_dir(), true);
  for (const JobRecord& rec : records) {
    if (cancel && cancel->load(std::memory_order_relaxed)) throw Cancelled();
    const SweepJob& job = plan.jobs.at(rec.index);
    // Not flushed: job files are rebuilt from the cache by every run.
    write_file_atomically(jobs, job.id + ".json", job_document(job, rec, info).dump(1) + "\n",
                          Durability::unflushed);
    keep.insert(job.id + ".json");
  }
  remove_stale_temporaries(jobs, is_job_temporary);
  std::size_t removed = 0;
  for (const std::string& name : jobs.entries()) {
    if (!is_job_file_name(name) || keep.count(name)) continue;
    // Only a job file this tool wrote, by its name and by its content.
    const std::string id = name.substr(0, 16);
    if (remove_own_file(jobs, name, kMaxInputBytes,
                        [&](const std::string& content) { return is_own_job_file(content, id); }))
      ++removed;
  }
  if (removed > 0)
    sweep_log().info("{}: removed {} job file(s) that are no longer jobs of the sweep",
                     layout.jobs_dir().string(), removed);
}

}  // namespace platoon
