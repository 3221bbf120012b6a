#pragma once
//! The aggregator: a sweep's job results turned into results/<sweep>/table.csv (tidy: one row per
//! job and D0, every parameter, every metric with _se, _lo and _hi, the distributions of the
//! collisions, the per-pair collision counts, the job id and whether its gains lie in the
//! string-stability region; columns empty in every row left out), its data dictionary
//! table.columns.json (io/column_dictionary.h) and provenance table.provenance.json beside it,
//! results/<sweep>/jobs/<id>.json (job_file.h), results/<sweep>/summary.json (provenance, the
//! sweep echoed back, the jobs, the jobs that failed, the tables, the figures to draw, the setup:
//! every field that differs from its default, sweep_setup.h) and, when
//! the sweep asks for "table1_comparison", comparison.md / comparison.csv beside them. All written
//! atomically; jobs/ holds exactly the jobs done.

#include <atomic>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "io/csv_table.h"
#include "io/provenance.h"
#include "studies/table1_comparison.h"
#include "sweep/cache/job_assembly.h"
#include "sweep/output/precision_table.h"
#include "sweep/output/result_layout.h"
#include "sweep/plan/sweep_plan.h"
#include "sweep/run/precision_target.h"

namespace platoon {

//! job_id, job_index, experiment_table_columns(links) (io/csv_table.h), then
//! gains_in_stability_region, stability_lhs1, stability_lhs2 (empty without coordination).
std::vector<std::string> sweep_table_columns(int links);

//! The number of link_collisions_<l> columns of a sweep's table: its largest platoon's followers.
int sweep_link_columns(const SweepPlan& plan);

//! summary.json's "precision": the target, per (job, D0) the n used and the intervals, the
//! samples used in all and (for P) the fixed n that would guarantee the target everywhere; logs
//! the n each point took.
nlohmann::json precision_summary(const SweepPlan& plan, const std::vector<JobRecord>& records);

//! The tidy table of the records (plan order, then the experiment's D0 order), every column of
//! sweep_table_columns(sweep_link_columns(plan)), the empty ones included; with a precision
//! target, the rows as precision_experiment_table makes them (precision_table.h: samples the n
//! used, every _lo/_hi the confidence sequence) and precision_table_columns() at the end.
CsvTable sweep_table(const SweepPlan& plan, const std::vector<JobRecord>& records);

//! The unit and meaning of a column of sweep_table, for the data dictionary (`precision_target`:
//! the table's n was chosen by one, precision_column_doc); throws std::invalid_argument for a name
//! that is not one.
ColumnDoc sweep_column_doc(const std::string& column, bool precision_target = false);

//! The file names written beside table.csv.
inline constexpr const char* kTableDictionaryFile = "table.columns.json";
inline constexpr const char* kTableProvenanceFile = "table.provenance.json";

//! The paper's Table I, found and read before any work starts (so a malformed file fails first).
struct Table1Reference {
  std::optional<nlohmann::json> document;  //!< nullopt: not found (the comparison is skipped)
  std::string file;                        //!< where it was read, for messages
};

struct AggregateOptions {
  std::filesystem::path sweep_file;  //!< to find reference/ beside it (find_reference_file)
  std::optional<std::filesystem::path> reference_file;  //!< overrides find_reference_file
  std::optional<Table1Reference> reference;             //!< read already (load_table1_reference)
  std::vector<JobFailure> failures;           //!< jobs that failed, recorded in summary.json
  std::optional<RunInfo> run;                 //!< the run's facts; stamped now when absent
  const std::atomic<bool>* cancel = nullptr;  //!< set: stop between job files (Cancelled)
  //! What the command line changed in the sweep file ("--seed 7", "--set d=3"), for the summary.
  std::vector<std::string> overrides;
};

//! Finds and reads the reference the sweep's table1_comparison needs (none when it asks for no
//! comparison): a missing file is a warning, a malformed one a ValidationError.
Table1Reference load_table1_reference(const SweepPlan& plan, const AggregateOptions& options);

struct AggregateResult {
  std::filesystem::path table_csv, summary_json;
  std::filesystem::path table_dictionary, table_provenance;  //!< beside table.csv
  std::optional<Table1Comparison> table1;  //!< when asked for and the reference was found
};

//! Writes the job files, table.csv (without the columns empty in every row) with its dictionary
//! and provenance, summary.json and the asked-for comparisons into layout.sweep_dir() (which must
//! exist).
AggregateResult write_sweep_outputs(const SweepPlan& plan, const std::vector<JobRecord>& records,
                                    const ResultLayout& layout, const AggregateOptions& options);

}  // namespace platoon
