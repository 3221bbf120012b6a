#include "cli/search_sweep_run.h"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <chrono>
#include <iostream>

#include "cli/interrupt.h"
#include "cli/logging.h"
#include "cli/sweep_page.h"
#include "io/provenance.h"
#include "model/validate.h"
#include "sweep/mpi/mpi_launch.h"
#include "sweep/output/result_layout.h"
#include "sweep/output/search_table.h"
#include "sweep/run/search_sweep.h"

namespace platoon::cli {

namespace fs = std::filesystem;

int run_search_sweep_command(const SearchSweepFlags& f, const SweepPlan& plan) {
  auto log = spdlog::get(kLoggerName);
  const auto t0 = std::chrono::steady_clock::now();
  const SweepSpec& spec = plan.spec;
  if (f.sharded)
    throw FieldError("shard", "command line",
                     "a search sweep runs in one process (each round's probes depend on the "
                     "verdicts before it); run it without --shard");
  if (detect_mpi_launch().distributed())
    throw FieldError("file", f.file,
                     "a search sweep runs in one process (each round's probes depend on the "
                     "verdicts before it); run it without mpirun");
  std::vector<SearchCase> cases = plan_search_cases(plan);  // every probe experiment checked
  if (f.dry_run) {
    std::cout << describe_plan(plan);
    for (const SearchSpec& s : spec.searches) {
      const int k = search_max_probes(s.grid.size());
      const std::size_t n = plan.jobs.size() * plan.jobs.front().experiment.D0_mps2.size();
      std::cout << fmt::format(
          "search {}: {} on {} values, {} bisection(s) (combination x D0), at most {} probes "
          "each at confidence {:.6g}, at most {} samples per probe\n",
          s.name, s.field, s.grid.size(), n, k, probe_target(s.threshold, s.grid.size()).confidence,
          s.threshold.max_samples);
    }
    std::cout << std::flush;
    return 0;
  }
  const ResultLayout layout{f.results, spec.name};
  layout.prepare(true, sweep_owner_name(f.file), f.force);
  RunInfo info = start_run(spec.base.value("seed", std::uint64_t{0}), f.threads);
  SweepRunOptions options;
  options.results_dir = f.results;
  options.force = f.force;
  options.threads = f.threads;
  options.cancel = &interrupt_flag();
  options.progress = f.progress;
  const SearchSweepRun run = run_search_sweep(plan, std::move(cases), options);
  finish_run(info);
  for (std::size_t k = 0; k < spec.searches.size(); ++k) {
    std::size_t cases_k = 0, answered = 0, none = 0;
    for (const SearchCase& c : run.cases) {
      if (c.search != k) continue;
      ++cases_k;
      answered += c.result.answer ? 1 : 0;
      none += !c.result.answer && c.result.none_shown ? 1 : 0;
      for (const auto& [i, j] : c.result.contradictions)
        log->warn(
            "search {} ({}, D0 = {:g}): probes at {} = {:g} and {:g} contradict the monotone "
            "claim; the answer assumes it",
            spec.searches[k].name, plan.jobs.at(c.job).label(), c.D0, spec.searches[k].field,
            c.result.probes[i].value, c.result.probes[j].value);
    }
    log->info(
        "search {}: an answer at {} of {} (combination, D0), none in the grid at {}, undecided "
        "at {}",
        spec.searches[k].name, answered, cases_k, none, cases_k - answered - none);
  }
  log->info(
      "searches: {} round(s), {} probe job(s), {} samples read by the probes{}, {} computed now "
      "({} block(s) reused) in {:.1f} s",
      run.rounds, run.probe_jobs, run.samples_used,
      run.pilot_platoons > 0 ? fmt::format(" + {} cross-entropy pilot platoons", run.pilot_platoons)
                             : std::string(),
      run.blocks.samples_computed, run.blocks.reused, run.wall_s);
  const fs::path sweep_file = f.file == "-" ? fs::path("sweep.json") : fs::path(f.file);
  write_search_outputs(plan, run, layout, sweep_file.string(), info, f.overrides);
  write_sweep_copy(layout.sweep_dir(), f.copy);
  log->info("wrote {}, probes.csv and search.json", (layout.sweep_dir() / "table.csv").string());
  const int rc = finish_sweep_folder(sweep_file, layout.sweep_dir(), !f.no_figures);
  log->info("sweep {} finished in {:.1f} s wall time", spec.name,
            std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  return rc;
}

}  // namespace platoon::cli
