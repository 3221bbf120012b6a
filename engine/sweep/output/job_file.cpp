#include "sweep/output/job_file.h"

#include <fmt/format.h>

#include <set>
#include <system_error>

#include "io/atomic_file.h"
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
  for (const JobRecord& rec : records) {
    if (cancel && cancel->load(std::memory_order_relaxed)) throw Cancelled();
    const SweepJob& job = plan.jobs.at(rec.index);
    // Not flushed: job files are rebuilt from the cache by every run.
    write_file_atomically(layout.job_file(job.id).string(),
                          job_document(job, rec, info).dump(1) + "\n", Durability::unflushed);
    keep.insert(job.id + ".json");
  }
  remove_stale_temporaries(layout.jobs_dir());
  std::error_code ec;
  std::size_t removed = 0;
  for (fs::directory_iterator it(layout.jobs_dir(), ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (!is_job_file_name(name) || keep.count(name)) continue;
    std::error_code rec;
    if (fs::remove(it->path(), rec)) ++removed;
  }
  if (removed > 0)
    sweep_log().info("{}: removed {} job file(s) that are no longer jobs of the sweep",
                     layout.jobs_dir().string(), removed);
}

}  // namespace platoon
