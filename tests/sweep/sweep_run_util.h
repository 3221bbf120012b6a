#pragma once
//! One helper of the sample-policy tests (precision and threshold targets): a sweep run into a
//! results folder on a given number of threads.

#include <filesystem>

#include "sweep/run/sweep_runner.h"

namespace sweep_test {

//! run_sweep(plan) into `results` with `threads` threads, every other option at its default.
inline platoon::SweepRunSummary run_on_threads(const platoon::SweepPlan& plan,
                                               const std::filesystem::path& results, int threads) {
  platoon::SweepRunOptions o;
  o.results_dir = results;
  o.threads = threads;
  return platoon::run_sweep(plan, o);
}

}  // namespace sweep_test
