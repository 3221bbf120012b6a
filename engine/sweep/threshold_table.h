#pragma once
//! What a threshold target (threshold_target.h) adds to a sweep's outputs: the columns of
//! table.csv with their dictionary entries, and summary.json's "threshold".

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "io/csv_table.h"
#include "sweep/job_assembly.h"
#include "sweep/sweep_plan.h"
#include "sweep/threshold_target.h"

namespace platoon {

//! The columns a threshold target adds to a table: the claim, p0, the confidence and the cap,
//! the n used, the sequence of P at that n, the verdict, whether the claim is met, and what
//! stopped the sampling.
std::vector<std::string> threshold_table_columns();

//! A row's cells for threshold_table_columns(): `point` under `target`.
std::vector<std::string> threshold_table_cells(const ThresholdSpec& target,
                                               const ThresholdPoint& point);

//! The dictionary entry of one of threshold_table_columns(), or nullopt for another column.
std::optional<ColumnDoc> threshold_column_doc(const std::string& column);

//! summary.json's "threshold": the target, per (job, D0) the n, sequence and verdict, and the
//! counts of each verdict; logs each job's verdicts.
nlohmann::json threshold_summary(const SweepPlan& plan, const std::vector<JobRecord>& records);

}  // namespace platoon
