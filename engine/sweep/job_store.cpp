#include "sweep/job_store.h"

#include <fmt/format.h>
#include <unistd.h>

#include <fstream>
#include <sstream>
#include <system_error>

#include "io/atomic_file.h"
#include "io/experiment_json.h"
#include "io/result_json.h"
#include "model/validation_error.h"
#include "sweep/sweep_log.h"

namespace platoon {

namespace fs = std::filesystem;

namespace {

bool read_whole_file(const fs::path& file, std::string& out) {
  std::ifstream in(file, std::ios::binary);
  if (!in) return false;
  std::ostringstream ss;
  ss << in.rdbuf();
  out = ss.str();
  return !in.bad();
}

}  // namespace

void ResultLayout::prepare() const {
  for (const fs::path& dir : {jobs_dir(), cache_dir()}) {
    std::error_code ec;
    fs::create_directories(dir, ec);
    if (ec)
      throw ValidationError(
          fmt::format("{}: cannot create the results folder: {}", dir.string(), ec.message()));
    ensure_writable_directory(dir.string());
  }
}

nlohmann::json job_document(const SweepJob& job, const std::vector<Tally>& tallies,
                            const RunInfo& info) {
  nlohmann::json doc = result_to_json(job.experiment, tallies, info);
  doc["job_id"] = job.id;
  doc["stability"] = job_stability_to_json(job_stability(job.experiment), job.experiment);
  return doc;
}

std::optional<JobRecord> read_job_file(const fs::path& file, const SweepJob& job,
                                       std::string* why) {
  const auto fail = [&](std::string reason) -> std::optional<JobRecord> {
    if (why) *why = std::move(reason);
    return std::nullopt;
  };
  std::error_code ec;
  if (!fs::exists(file, ec)) return fail("missing");
  std::string text;
  if (!read_whole_file(file, text)) return fail("cannot be read");
  const nlohmann::json doc = nlohmann::json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (doc.is_discarded()) return fail("does not parse as JSON (truncated or damaged)");
  if (!doc.is_object()) return fail("is not a result document");
  const auto id = doc.find("job_id");
  if (id == doc.end() || !id->is_string() || id->get<std::string>() != job.id)
    return fail("carries another job id");
  RunResult r;
  try {
    r = result_from_json(doc, file.string());
  } catch (const std::exception& e) {
    return fail(e.what());
  }
  if (experiment_to_json(r.experiment) != job.canonical)
    return fail("holds another experiment than the job's");
  for (std::size_t k = 0; k < r.tallies.size(); ++k)
    if (r.tallies[k].samples != job.experiment.samples)
      return fail(fmt::format("has {} samples at D0 = {} where the job has {}",
                              r.tallies[k].samples, job.experiment.D0_mps2[k],
                              job.experiment.samples));
  JobRecord rec;
  rec.index = job.index;
  rec.tallies = std::move(r.tallies);
  rec.stability = job_stability(job.experiment);
  rec.reused = true;
  if (const auto p = doc.find("provenance"); p != doc.end()) rec.provenance = *p;
  return rec;
}

std::optional<JobRecord> find_job_result(const ResultLayout& layout, const SweepJob& job) {
  const fs::path own = layout.job_file(job.id), shared = layout.cache_file(job.id);
  std::string why;
  if (auto rec = read_job_file(own, job, &why)) {
    std::error_code ec;
    if (!fs::exists(shared, ec)) publish_file(own, shared);
    return rec;
  }
  if (why != "missing") sweep_log().warn("{} {}: treated as missing", own.string(), why);
  if (auto rec = read_job_file(shared, job, &why)) {
    publish_file(shared, own);
    return rec;
  }
  if (why != "missing") sweep_log().warn("{} {}: treated as missing", shared.string(), why);
  return std::nullopt;
}

void publish_file(const fs::path& source, const fs::path& target) {
  std::error_code ec;
  if (fs::exists(target, ec) && fs::equivalent(source, target, ec)) return;
  const fs::path tmp =
      target.parent_path() / fmt::format(".{}.link-{}", target.filename().string(), ::getpid());
  fs::remove(tmp, ec);
  fs::create_hard_link(source, tmp, ec);
  if (ec) {
    ec.clear();
    fs::copy_file(source, tmp, fs::copy_options::overwrite_existing, ec);
    if (ec)
      throw std::runtime_error(
          fmt::format("cannot copy {} to {}: {}", source.string(), tmp.string(), ec.message()));
  }
  fs::rename(tmp, target, ec);
  if (ec) {
    std::error_code ignore;
    fs::remove(tmp, ignore);
    throw std::runtime_error(
        fmt::format("cannot rename {} to {}: {}", tmp.string(), target.string(), ec.message()));
  }
}

void store_job_result(const ResultLayout& layout, const SweepJob& job,
                      const nlohmann::json& document) {
  write_file_atomically(layout.cache_file(job.id).string(), document.dump(1) + "\n");
  publish_file(layout.cache_file(job.id), layout.job_file(job.id));
}

}  // namespace platoon
