#pragma once
//! What a search sweep (search_sweep.h) writes into results/<sweep>/: table.csv, one row per
//! search, combination of the axes and D0 (the answer, or "none in the grid", the bracket, the
//! probes in short, the error control, the monotonicity contradictions); probes.csv, one row per
//! probe (value, verdict, sequence, n, job id); each with its data dictionary
//! (<stem>.columns.json); table.provenance.json; search.json (the same, nested: per search and
//! case every probe); summary.json. scripts/plot_search.py draws figures/search_*.png from
//! search.json, scripts/write_page.py the page.

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "io/csv_table.h"
#include "io/provenance.h"
#include "sweep/output/result_layout.h"
#include "sweep/run/search_sweep.h"
#include "sweep/plan/sweep_plan.h"

namespace platoon {

//! The answers: one row per case, in the cases' order.
CsvTable search_answer_table(const SweepPlan& plan, const SearchSweepRun& run);

//! Every probe: one row per probe of every case, in the order the bisections ran them.
CsvTable search_probe_table(const SweepPlan& plan, const SearchSweepRun& run);

//! The dictionary entry of a column of either table (the combination's fields from the field
//! registry); throws std::invalid_argument for a name that is none of theirs.
ColumnDoc search_column_doc(const std::string& column);

//! search.json: per search its target, the error control and every case with its probes.
nlohmann::json search_json(const SweepPlan& plan, const SearchSweepRun& run);

//! Writes the files above into layout.sweep_dir() (which must exist); `sweep_file` as the
//! provenance names it, `info` the run's, `overrides` what the command line changed in the file
//! ("--seed 7"), recorded in summary.json.
void write_search_outputs(const SweepPlan& plan, const SearchSweepRun& run,
                          const ResultLayout& layout, const std::string& sweep_file,
                          const RunInfo& info, const std::vector<std::string>& overrides = {});

}  // namespace platoon
