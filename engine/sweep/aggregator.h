#pragma once
//! The aggregator: a sweep's job results turned into results/<sweep>/table.csv (tidy: one row per
//! job and D0, every parameter, every metric with _se, _lo and _hi, the job id and whether its
//! gains lie in the string-stability region), results/<sweep>/summary.json (provenance, the sweep
//! echoed back, the jobs, the tables) and, when the sweep asks for "table1_comparison",
//! comparison.md / comparison.csv beside them. All written atomically.

#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "io/csv_table.h"
#include "sweep/job_store.h"
#include "sweep/sweep_plan.h"
#include "sweep/table1_comparison.h"

namespace platoon {

//! job_id, job_index, experiment_table_columns() (io/csv_table.h), then gains_in_stability_region,
//! stability_lhs1, stability_lhs2 (empty without coordination).
std::vector<std::string> sweep_table_columns();

//! The tidy table of the records (plan order, then the experiment's D0 order).
CsvTable sweep_table(const SweepPlan& plan, const std::vector<JobRecord>& records);

struct AggregateOptions {
  std::filesystem::path sweep_file;  //!< to find ../shared/reference from the repository
  std::optional<std::filesystem::path> reference_file;  //!< overrides find_reference_file
};

struct AggregateResult {
  std::filesystem::path table_csv, summary_json;
  std::optional<Table1Comparison> table1;  //!< when asked for and the reference was found
};

//! Writes table.csv, summary.json and the asked-for comparisons into layout.sweep_dir().
AggregateResult write_sweep_outputs(const SweepPlan& plan, const std::vector<JobRecord>& records,
                                    const ResultLayout& layout, const AggregateOptions& options);

}  // namespace platoon
