#pragma once
//! Our Table I (no coordination, d = 6) beside the paper's (reference/paper_table1.json): per D0
//! and metric the paper's value, ours, and their difference in combined standard errors,
//! se_comb = sqrt(se_ours^2 + se_paper^2), where se_paper is estimated from our own per-sample
//! standard deviation at the paper's n (sd / sqrt(n_paper)). A value passes within 4 se_comb.

#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "io/csv_table.h"
#include "sweep/cache/job_assembly.h"
#include "sweep/plan/sweep_plan.h"

namespace platoon {

inline constexpr double kTable1Tolerance = 4.0;      //!< in combined standard errors
inline constexpr std::int64_t kPaperSamples = 2000;  //!< the paper's n, when the reference omits it

struct Table1Entry {
  double D0 = 0;
  std::string metric;  //!< "P", "N" or "S"
  double paper = 0, ours = 0;
  double ours_se = 0, paper_se = 0, combined_se = 0;
  double z = 0;  //!< (ours - paper) / combined_se; 0 when both agree exactly, inf when se is 0 and
                 //!< they differ
  bool pass = false;
};

struct Table1Comparison {
  std::string reference_file;
  std::string job_id;
  std::int64_t paper_samples = kPaperSamples;
  std::vector<Table1Entry> entries;  //!< D0-major, then P, N, S
  bool all_pass() const;
  std::size_t passed() const;
};

//! Where the reference lies: $PLATOON_REFERENCE_DIR, else reference/ beside the sweep file (the
//! copy committed in sweeps/reference/), else sweeps/reference/ from the working folder.
std::optional<std::filesystem::path> find_reference_file(const std::filesystem::path& sweep_file,
                                                         const std::string& file_name);

//! Compares the first job without coordination at the reference's d; nullopt (with `why`) when no
//! job matches or a reference D0 has no row.
std::optional<Table1Comparison> compare_table1(const SweepPlan& plan,
                                               const std::vector<JobRecord>& records,
                                               const nlohmann::json& reference,
                                               const std::string& reference_file, std::string* why);

//! Tidy CSV: D0, metric, paper, ours, ours_se, paper_se_est, combined_se, diff,
//! diff_in_combined_se, pass.
CsvTable comparison_table(const Table1Comparison& c);
//! A Markdown table for README and reviewers, one line per D0.
std::string comparison_markdown(const Table1Comparison& c);
nlohmann::json comparison_to_json(const Table1Comparison& c);

}  // namespace platoon
