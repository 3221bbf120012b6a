#pragma once
//! `platoon run --search FIELD --search-values GRID` (issue 20): per D0, the smallest (or largest)
//! grid value of one field at which a threshold target's claim holds, found by bisection
//! (sweep/output/grid_search.h), each probe a threshold run on the same samples.

#include <nlohmann/json_fwd.hpp>
#include <optional>
#include <vector>

#include "cli/run_flags.h"
#include "io/csv_table.h"
#include "io/field_registry.h"
#include "kernel/simulate.h"
#include "model/scenario.h"
#include "sweep/output/grid_search.h"
#include "sweep/spec/threshold_spec.h"

namespace platoon::cli {

//! A design search's flags: the field, the grid and which end, or nullopt without --search.
struct SearchFlags {
  const FieldSpec* field = nullptr;
  std::vector<double> grid;
  SearchWant want = SearchWant::smallest;
  //! The experiment at each grid value (check_search), every D0 of the run's.
  std::vector<Experiment> probes;
};

//! --search and its companions, checked (a companion alone, a search without a threshold target
//! or without its grid, a grid not strictly increasing are refused); nullopt without --search.
std::optional<SearchFlags> search_flags(const RunFlags& f, bool have_threshold);

//! Checks a search against the validated experiment before any work, as a sweep's search is
//! checked (sweep/spec/search_spec.h, sweep/run/search_sweep.h): a field a search may vary
//! (check_search_field: a number of the experiment, not D0, samples or seed), every grid value
//! read and validated as that field's value in `e` (its kind and range, the experiment's rules),
//! and no two values that make one experiment (a field the experiment does not use). Throws
//! FieldError naming --search or --search-values; fills s.probes.
void check_search(const Experiment& e, SearchFlags& s);

//! Runs the search at every D0 of `e` (one D0 at a time, the same seed: common random numbers),
//! prints each answer with its bracket and probes, and returns the result file's "search" and
//! the probes' table.
nlohmann::json run_search(const Experiment& e, const SearchFlags& s, const ThresholdSpec& target,
                          const RunControl& control, CsvTable& probes_csv);

}  // namespace platoon::cli
