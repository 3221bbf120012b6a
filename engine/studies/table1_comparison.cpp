#include "studies/table1_comparison.h"

#include <fmt/format.h>

#include <cmath>
#include <cstdlib>
#include <limits>

#include "stats/metrics.h"

namespace platoon {

namespace fs = std::filesystem;

bool Table1Comparison::all_pass() const {
  return passed() == entries.size();
}

std::size_t Table1Comparison::passed() const {
  std::size_t n = 0;
  for (const auto& e : entries) n += e.pass ? 1 : 0;
  return n;
}

std::optional<fs::path> find_reference_file(const fs::path& sweep_file,
                                            const std::string& file_name) {
  std::vector<fs::path> candidates;
  if (const char* dir = std::getenv("PLATOON_REFERENCE_DIR"); dir && *dir)
    candidates.emplace_back(fs::path(dir) / file_name);
  // The paper's Table I committed beside the sweep files (sweeps/reference/), found from the sweep
  // file, else from the working folder: nothing outside the repository (or the image) is read.
  std::error_code ec;
  const fs::path abs = fs::absolute(sweep_file, ec);
  if (!ec) candidates.push_back(abs.parent_path() / "reference" / file_name);
  candidates.push_back(fs::path("sweeps") / "reference" / file_name);
  for (const auto& c : candidates)
    if (fs::is_regular_file(c, ec)) return c;
  return std::nullopt;
}

std::optional<Table1Comparison> compare_table1(const SweepPlan& plan,
                                               const std::vector<JobRecord>& records,
                                               const nlohmann::json& ref,
                                               const std::string& reference_file,
                                               std::string* why) {
  const auto fail = [&](std::string reason) -> std::optional<Table1Comparison> {
    if (why) *why = std::move(reason);
    return std::nullopt;
  };
  if (!ref.is_object() || !ref.contains("D0") || !ref.contains("P") || !ref.contains("N") ||
      !ref.contains("S"))
    return fail(reference_file + " lacks D0, P, N or S");
  const double d = ref.value("d", 6.0);
  const JobRecord* rec = nullptr;
  for (const auto& r : records) {
    const Scenario& s = plan.jobs.at(r.index).experiment.scenario;
    if (s.coordination == Coordination::none && s.d_m == d) {
      rec = &r;
      break;
    }
  }
  if (!rec) return fail(fmt::format("no job without coordination at d = {} to compare with", d));
  const SweepJob& job = plan.jobs.at(rec->index);
  Table1Comparison c;
  c.reference_file = reference_file;
  c.job_id = job.id;
  c.paper_samples = ref.value("n", kPaperSamples);
  const auto& D0 = ref.at("D0");
  for (std::size_t k = 0; k < D0.size(); ++k) {
    const double D = D0[k].get<double>();
    std::size_t j = 0;
    while (j < job.experiment.D0_mps2.size() && std::abs(job.experiment.D0_mps2[j] - D) > 1e-9) ++j;
    if (j == job.experiment.D0_mps2.size())
      return fail(fmt::format("no row at D0 = {} in job {}", D, job.id));
    const Metrics m = summarize(rec->tallies[j]);
    const double n_ours = static_cast<double>(m.samples);
    for (const auto& [name, est] :
         {std::pair{"P", m.p_collision}, std::pair{"N", m.expected_collisions},
          std::pair{"S", m.severity}}) {
      Table1Entry e;
      e.D0 = D;
      e.metric = name;
      e.paper = ref.at(name).at(k).get<double>();
      e.ours = est.mean;
      e.ours_se = est.se;
      const double sd = est.se * std::sqrt(n_ours);
      e.paper_se = sd / std::sqrt(static_cast<double>(c.paper_samples));
      e.combined_se = std::sqrt(e.ours_se * e.ours_se + e.paper_se * e.paper_se);
      const double diff = e.ours - e.paper;
      if (e.combined_se > 0)
        e.z = diff / e.combined_se;
      else
        e.z = diff == 0 ? 0.0 : std::copysign(std::numeric_limits<double>::infinity(), diff);
      e.pass = std::abs(e.z) <= kTable1Tolerance;
      c.entries.push_back(e);
    }
  }
  return c;
}

CsvTable comparison_table(const Table1Comparison& c) {
  CsvTable t({"D0", "metric", "paper", "ours", "ours_se", "paper_se_est", "combined_se", "diff",
              "diff_in_combined_se", "pass"});
  const auto num = CsvTable::number;
  for (const auto& e : c.entries)
    t.add_row({num(e.D0), e.metric, num(e.paper), num(e.ours), num(e.ours_se), num(e.paper_se),
               num(e.combined_se), num(e.ours - e.paper), num(e.z), e.pass ? "pass" : "fail"});
  return t;
}

std::string comparison_markdown(const Table1Comparison& c) {
  std::string s = fmt::format(
      "# Table I: ours beside the paper's\n\n"
      "No coordination, d = 6 m, N = 10. Reference: `{}`; our job: `{}`.\n"
      "z = (ours - paper) / sqrt(se_ours^2 + se_paper^2), with se_paper estimated from our "
      "per-sample\n"
      "standard deviation at the paper's n = {}. A value passes when |z| <= {}.\n\n"
      "**{} of {} values pass.**\n\n"
      "| D0 (m/s^2) | P paper | P ours | z(P) | N paper | N ours (se) | z(N) | S paper (m/s) | S "
      "ours (se) | z(S) | |\n"
      "|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|:---|\n",
      fs::path(c.reference_file).filename().string(), c.job_id, c.paper_samples, kTable1Tolerance,
      c.passed(), c.entries.size());
  for (std::size_t k = 0; k + 2 < c.entries.size(); k += 3) {
    const auto& p = c.entries[k];
    const auto& n = c.entries[k + 1];
    const auto& v = c.entries[k + 2];
    const bool ok = p.pass && n.pass && v.pass;
    s += fmt::format(
        "| {:.2f} | {:.4f} | {:.4f} | {:+.2f} | {:.4f} | {:.4f} ({:.4f}) | {:+.2f} | {:.4f} | "
        "{:.4f} ({:.4f}) | "
        "{:+.2f} | {} |\n",
        p.D0, p.paper, p.ours, p.z, n.paper, n.ours, n.ours_se, n.z, v.paper, v.ours, v.ours_se,
        v.z, ok ? "pass" : "FAIL");
  }
  return s;
}

nlohmann::json comparison_to_json(const Table1Comparison& c) {
  nlohmann::json rows = nlohmann::json::array();
  for (const auto& e : c.entries)
    rows.push_back({{"D0", e.D0},
                    {"metric", e.metric},
                    {"paper", e.paper},
                    {"ours", e.ours},
                    {"ours_se", e.ours_se},
                    {"paper_se_est", e.paper_se},
                    {"combined_se", e.combined_se},
                    {"diff_in_combined_se",
                     std::isfinite(e.z) ? nlohmann::json(e.z) : nlohmann::json(nullptr)},
                    {"pass", e.pass}});
  return {{"reference_file", c.reference_file},
          {"job_id", c.job_id},
          {"paper_samples", c.paper_samples},
          {"tolerance_combined_se", kTable1Tolerance},
          {"passed", c.passed()},
          {"total", c.entries.size()},
          {"all_pass", c.all_pass()},
          {"entries", rows}};
}

}  // namespace platoon
