#include "sweep/shard_merge.h"

#include <fmt/format.h>

#include <system_error>

#include "sweep/sweep_log.h"

namespace platoon {

namespace fs = std::filesystem;

std::vector<fs::path> shard_job_candidates(const fs::path& dir, const std::string& sweep,
                                           const std::string& id) {
  const std::string file = id + ".json";
  return {dir / sweep / "jobs" / file, dir / "jobs" / file, dir / file};
}

ResultLayout layout_for_sweep_dir(const fs::path& into) {
  fs::path p = into.lexically_normal();
  if (!p.empty() && p.filename().empty()) p = p.parent_path();  // "results/smoke/"
  if (p.empty() || p.filename() == "." || p.filename() == "..")
    throw std::invalid_argument(
        fmt::format("--into {}: expected a sweep folder such as results/<sweep>", into.string()));
  fs::path parent = p.parent_path();
  if (parent.empty()) parent = ".";
  return ResultLayout{parent, p.filename().string()};
}

ShardMergeResult merge_shard_outputs(const SweepPlan& plan, const std::vector<fs::path>& dirs,
                                     const ResultLayout& target) {
  target.prepare();
  ShardMergeResult out;
  for (const SweepJob& job : plan.jobs) {
    std::optional<JobRecord> kept = find_job_result(target, job);
    fs::path kept_file = target.job_file(job.id);
    const bool there = kept.has_value();
    for (const fs::path& dir : dirs)
      for (const fs::path& file : shard_job_candidates(dir, plan.spec.name, job.id)) {
        std::error_code ec;
        if (!fs::exists(file, ec) ||
            (fs::exists(kept_file, ec) && fs::equivalent(file, kept_file, ec)))
          continue;
        std::string why;
        std::optional<JobRecord> rec = read_job_file(file, job, &why);
        if (!rec) {
          sweep_log().warn("{} {}: ignored", file.string(), why);
          continue;
        }
        if (!kept) {
          kept = std::move(rec);
          kept_file = file;
        } else if (rec->tallies != kept->tallies) {
          throw std::runtime_error(
              fmt::format("{} and {} hold different tallies for job {} ({}): the same job computed "
                          "twice must agree",
                          kept_file.string(), file.string(), job.index, job.id));
        }
      }
    if (!kept) {
      out.missing.push_back(job.index);
      continue;
    }
    if (there) {
      ++out.already_there;
    } else {
      publish_file(kept_file, target.job_file(job.id));
      std::error_code ec;
      if (!fs::exists(target.cache_file(job.id), ec))
        publish_file(target.job_file(job.id), target.cache_file(job.id));
      ++out.copied;
    }
    out.records.push_back(std::move(*kept));
  }
  if (!out.missing.empty()) out.records.clear();
  return out;
}

}  // namespace platoon
