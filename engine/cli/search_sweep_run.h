#pragma once
//! `platoon sweep FILE` for a sweep with a "search" key (sweep/spec/search_spec.h): the searches run
//! round by round in this process (sweep/run/search_sweep.h), then the answers, the probes, the
//! figure (scripts/plot_search.py) and the page are written under <results>/<name>/.

#include <filesystem>
#include <string>
#include <vector>

#include "sweep/plan/sweep_plan.h"
#include "sweep/run/sweep_progress.h"

namespace platoon::cli {

//! What the sweep command passes on.
struct SearchSweepFlags {
  std::string file;     //!< the sweep file as given ("-": standard input)
  std::string results;  //!< the results folder
  bool dry_run = false, force = false, no_figures = false, sharded = false;
  int threads = 0;
  SweepProgress* progress = nullptr;
  std::string copy;                    //!< what the folder keeps of the sweep file (sweep.json)
  std::vector<std::string> overrides;  //!< what --seed / --set changed, for summary.json
};

//! Runs (or, with dry_run, describes) the searches of `plan`; returns the exit status. Bad input
//! (a shard, mpirun, a probe experiment that is not valid) throws FieldError before any work.
int run_search_sweep_command(const SearchSweepFlags& f, const SweepPlan& plan);

}  // namespace platoon::cli
