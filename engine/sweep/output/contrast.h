#pragma once
//! Paired contrasts (issue 8): two jobs of a sweep compared per D0 on the same samples. Jobs with
//! the same seed draw the same D_i for a sample index (core/rng.h), so they see the same
//! platoons: the collision indicators, counts and severities of sample i are paired, and the
//! differences carry far less noise than two independent estimates. Everything is computed from
//! the per-sample records kept in every cache block (stats/sample_record.h, record_codec.h):
//! never by running a job again.
//!
//! Per contrast and D0: the joint counts of [any collision] and Newcombe's paired interval of
//! P_A - P_B with McNemar's exact p (stats/paired_proportions.h); the paired mean differences of
//! N and S with their normal intervals (stats/paired_mean.h); and, against each margin given, the
//! two one-sided tests (stats/equivalence.h) with their p-values; against each non-inferiority
//! margin, the one-sided test; and every p Holm-adjusted over the contrast's family (stats/holm.h).
//! Each verdict is decided on the p-values its row shows, and names the test it comes from.

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "io/csv_table.h"
#include "stats/interval.h"
#include "stats/p_value.h"
#include "stats/sample_record.h"
#include "sweep/cache/block_store.h"
#include "sweep/cache/job_assembly.h"
#include "sweep/output/result_layout.h"
#include "sweep/plan/sweep_plan.h"
#include "sweep/spec/contrast_spec.h"

namespace platoon {

//! A contrast with its two jobs found in the plan.
struct ResolvedContrast {
  ContrastSpec spec;
  std::size_t a = 0, b = 0;  //!< indices into SweepPlan::jobs
};

//! Finds each contrast's jobs: exactly one job must match each side's field values (numbers
//! compared as numbers), the two must differ, and share the seed, n and D0 list (else they do not
//! see the same samples). Throws FieldError naming "contrasts[k].a" (or .b) and the sweep file.
std::vector<ResolvedContrast> resolve_contrasts(const SweepPlan& plan);

//! The verdicts of one metric's tests, decided on the p-values beside them.
struct ComparisonVerdict {
  //! "equivalent" (TOST rejects both sides: tost_p < alpha), else "a_lower" / "a_higher" (the
  //! difference test's p < alpha, by the sign of A - B), else "inconclusive".
  std::string verdict;
  //! The test(s) the verdict rests on: "tost" for equivalent, the difference test's name for
  //! a_lower / a_higher, and for inconclusive every test asked ("tost+mcnemar_exact", ...).
  std::string verdict_test;
  //! "non_inferior" (ni_p < alpha), "not_shown", or "" without a non-inferiority margin.
  std::string ni_verdict;
};

//! One side of a metric's comparison: the difference A - B, its interval and its tests.
struct PairedComparison {
  double a = 0, b = 0, diff = 0;  //!< the two means and A - B
  Interval ci{0, 0};              //!< two-sided interval of A - B at the contrast's confidence
  //! The two-sided test of A = B: McNemar's exact test for P, the paired z test for N and S.
  PValue diff_p;
  std::string diff_test;         //!< "mcnemar_exact" or "paired_z"
  std::optional<double> margin;  //!< the equivalence margin, when given
  //! TOST p-values of H0: A - B <= -margin and H0: A - B >= margin (NaN without a margin).
  double p_tost_lo = 0, p_tost_hi = 0;
  PValue tost_p;                    //!< TOST's p, max(p_tost_lo, p_tost_hi); NaN without a margin
  std::optional<double> ni_margin;  //!< the non-inferiority margin, when given
  //! The one-sided p of H0: A is worse than B by at least ni_margin (NaN without one).
  PValue ni_p;
  ComparisonVerdict raw;  //!< verdicts at level alpha, each test on its own
  //! The Holm-adjusted p-values (over the contrast's family) and the verdicts they give.
  PValue diff_p_holm, tost_p_holm, ni_p_holm;
  ComparisonVerdict holm;
  //! raw.verdict, the column `<m>_verdict` (kept for the figures).
  const std::string& verdict() const { return raw.verdict; }
};

//! A contrast at one D0.
struct ContrastRow {
  double D0_mps2 = 0;
  std::int64_t n = 0, n11 = 0, n10 = 0, n01 = 0, n00 = 0;  //!< joint counts of [collided]
  double mcnemar_p = 1;                                    //!< p.diff_p.value
  PValue mcnemar{1, 0};      //!< p.diff_p: McNemar's exact p with its log, never underflowing
  PairedComparison p, N, S;  //!< P, N (collisions), S (m/s)
};

//! The verdicts from the p-values of a comparison at level alpha (raw or Holm-adjusted).
ComparisonVerdict comparison_verdict(const PairedComparison& c, const PValue& diff_p,
                                     const PValue& tost_p, const PValue& ni_p, double alpha);

//! Holm-adjusts every p of the rows (one family per metric and test: diff_p, tost_p, ni_p
//! each over all the rows given) and sets their holm verdicts; `alpha[k]` is row k's level.
void adjust_holm(const std::vector<ContrastRow*>& family, const std::vector<double>& alpha);

//! Compares the records of the two sides sample by sample (equal lengths; throws
//! std::invalid_argument otherwise).
ContrastRow compare_samples(const std::vector<SampleRecord>& a, const std::vector<SampleRecord>& b,
                            const ContrastSpec& spec, double D0_mps2);

//! The columns of contrasts.csv.
std::vector<std::string> contrast_table_columns();

//! Rows of contrasts.csv for one contrast, whose Holm family held `family_size` rows.
void add_contrast_rows(CsvTable& table, const SweepPlan& plan, const ResolvedContrast& c,
                       const std::vector<ContrastRow>& rows, std::size_t family_size);

//! What write_contrasts did: its JSON for summary.json (per contrast the jobs, the file, or an
//! error) and whether every contrast was written.
struct ContrastOutput {
  nlohmann::json summary = nlohmann::json::array();
  bool complete = true;
  std::optional<std::filesystem::path> csv;  //!< contrasts.csv, when any contrast was written
};

//! Computes every contrast of the plan whose two jobs are among `records` from the per-sample
//! records in the store, over the samples both have at each D0 (for a precision target the
//! smaller n), and writes layout.sweep_dir()/contrasts.csv. A contrast whose job failed or whose
//! records cannot be read is logged as an error naming it and what is missing, and skipped.
ContrastOutput write_contrasts(const SweepPlan& plan, const std::vector<JobRecord>& records,
                               const ResultLayout& layout);

}  // namespace platoon
