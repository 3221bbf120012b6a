//! `platoon sweep FILE`: expands a sweep file into jobs, runs those without a result yet (all
//! cores each), writes every job as soon as it is done, then the table, the summary, the asked-for
//! comparisons and the figures under <results>/<name>/ (docs/SWEEPS.md).

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <iostream>
#include <memory>
#include <optional>

#include "cli/command_registry.h"
#include "cli/interrupt.h"
#include "cli/sweep_figures.h"
#include "cli/logging.h"
#include "cli/progress.h"
#include "io/atomic_file.h"
#include "io/json_text.h"
#include "kernel/simulate.h"
#include "model/validate.h"
#include "sweep/aggregator.h"
#include "sweep/figure_script.h"
#include "sweep/mpi_launch.h"
#include "sweep/mpi_sweep.h"
#include "sweep/stability_sweep.h"
#include "sweep/sweep_plan.h"
#include "sweep/sweep_runner.h"
#include "sweep/sweep_spec.h"

namespace platoon::cli {

namespace {

namespace fs = std::filesystem;

constexpr int kMaxThreads = 4096;

struct SweepFlags {
  std::string file;
  std::string results = "results";
  std::string shard;
  bool dry_run = false, force = false, no_figures = false;
  int threads = 0;
  CLI::Option* threads_opt = nullptr;
};

//! Progress on stderr: one bar (or log line) over the samples to compute, and a line per job.
class CommandProgress : public SweepProgress {
 public:
  void begin(std::size_t jobs, std::int64_t samples) override {
    if (jobs > 0) bar_ = std::make_unique<Progress>("sweep", samples, "samples");
  }
  void job_begin(const SweepJob& job, std::size_t k, std::size_t n) override {
    spdlog::get(kLoggerName)->debug("job {}/{} starts: {} ({})", k + 1, n, job.label(), job.id);
  }
  void samples_done(std::int64_t samples) override {
    if (bar_) bar_->add(samples);
  }
  void job_end(const SweepJob& job, std::size_t k, std::size_t n, double wall_s) override {
    const double rate =
        static_cast<double>(job.experiment.samples * job.experiment.D0_mps2.size()) /
        std::max(wall_s, 1e-9);
    spdlog::get(kLoggerName)
        ->info("job {}/{} done: {} ({}) in {:.2f} s, {} samples/s", k + 1, n, job.label(), job.id,
               wall_s, Progress::short_count(rate));
  }
  void end() override {
    if (bar_) bar_->finish();
  }

 private:
  std::unique_ptr<Progress> bar_;
};

std::pair<int, int> parse_shard(const std::string& text) {
  const auto slash = text.find('/');
  int i = -1, k = -1;
  try {
    if (slash != std::string::npos) {
      std::size_t a = 0, b = 0;
      i = std::stoi(text.substr(0, slash), &a);
      k = std::stoi(text.substr(slash + 1), &b);
      if (a != slash || b != text.size() - slash - 1) i = -1;
    }
  } catch (...) {
    i = -1;
  }
  if (i < 0 || k < 1 || i >= k)
    throw FieldError(
        "shard", "command line",
        fmt::format("--shard = {} is not allowed: expected i/K with 0 <= i < K (e.g. 0/4)", text));
  return {i, k};
}

int run_stability_kind(const SweepFlags& f, const nlohmann::json& j) {
  std::string name = fs::path(f.file).stem().string();
  if (j.is_object() && j.contains("name") && j["name"].is_string())
    name = j["name"].get<std::string>();
  StabilitySweepOptions options;
  options.plot = !f.no_figures;
  options.python = kFigurePython;
  if (f.dry_run) {
    std::cout << fmt::format(
        "stability sweep {}: closed-form regions and their numerical check, no jobs\n", name);
    return 0;
  }
  const fs::path out = fs::path(f.results) / name;
  std::error_code ec;
  fs::create_directories(out, ec);
  run_stability_sweep(j, f.file, out, options);
  spdlog::get(kLoggerName)->info("stability sweep {} written to {}", name, out.string());
  return 0;
}

int run(const SweepFlags& f) {
  auto log = spdlog::get(kLoggerName);
  const auto t0 = std::chrono::steady_clock::now();
  if (f.threads_opt->count() > 0 && (f.threads < 1 || f.threads > kMaxThreads))
    throw FieldError("threads", "command line",
                     fmt::format("--threads = {} is not allowed: threads must be in 1..{}",
                                 f.threads, kMaxThreads));
  std::optional<std::pair<int, int>> shard;
  if (!f.shard.empty()) shard = parse_shard(f.shard);

  const nlohmann::json j = parse_json_text(read_text_file(f.file), f.file);
  if (sweep_kind(j, f.file) == "stability")
    return is_secondary_mpi_rank() ? 0 : run_stability_kind(f, j);

  const SweepSpec spec = load_sweep_file(f.file);
  const SweepPlan plan = plan_sweep(spec);
  if (f.dry_run) {
    if (is_secondary_mpi_rank()) return 0;
    std::cout << describe_plan(plan) << std::flush;
    return 0;
  }
  {
    std::error_code ec;
    fs::create_directories(f.results, ec);
    ensure_writable_directory(f.results);
  }

  CommandProgress progress;
  SweepRunOptions options;
  options.results_dir = f.results;
  options.force = f.force;
  options.threads = f.threads_opt->count() > 0 ? f.threads : 0;
  options.cancel = &interrupt_flag();
  options.progress = &progress;
  if (shard) {
    options.only = shard_jobs(plan, shard->first, shard->second);
    if (options.only.empty()) {  // an empty `only` would mean every job
      log->info("shard {}/{}: no jobs (the sweep has {})", shard->first, shard->second, plan.jobs.size());
      return 0;
    }
  }
  // Under mpirun the ranks share the work; only rank 0 gets the summary and writes the outputs.
  const std::optional<SweepRunSummary> distributed = run_sweep_distributed(plan, options);
  if (!distributed) return 0;
  const SweepRunSummary& run = *distributed;
  const ResultLayout layout{f.results, spec.name};
  if (run.computed > 0)
    log->info("sweep {}: {} job(s) computed ({} samples, {:.1f} s), {} reused", spec.name,
              run.computed, run.samples_computed, run.wall_s, run.reused);
  else
    log->info("sweep {}: nothing to compute, all {} job(s) reused", spec.name, run.reused);

  if (shard && shard->second > 1) {
    log->info("shard {}/{}: {} job(s) in {}; run the sweep without --shard to write the table",
              shard->first, shard->second, run.records.size(), layout.jobs_dir().string());
    return 0;
  }
  AggregateOptions agg;
  agg.sweep_file = f.file;
  const AggregateResult out = write_sweep_outputs(plan, run.records, layout, agg);
  log->info("wrote {} and {}", out.table_csv.string(), out.summary_json.string());
  int rc = 0;
  if (!f.no_figures) rc = draw_sweep_figures(f.file, layout.sweep_dir());
  log->info("sweep {} finished in {:.1f} s wall time", spec.name,
            std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  return rc;
}

RegisterCommand reg{
    "sweep", 20, [](CLI::App& app) -> std::function<int()> {
      auto* cmd = app.add_subcommand("sweep", "run a sweep file: jobs, table, summary, figures");
      auto f = std::make_shared<SweepFlags>();
      cmd->add_option("file", f->file, "the sweep file (sweeps/<name>.json)")->required();
      cmd->add_option("--results", f->results, "results folder (results/<name>/ is written)");
      cmd->add_flag("--dry-run", f->dry_run, "list the jobs (id and varying fields), run nothing");
      cmd->add_flag("--force", f->force, "rerun every job even when its result exists");
      f->threads_opt = cmd->add_option("--threads", f->threads, "threads (default: all cores)");
      cmd->add_flag("--no-figures", f->no_figures, "do not run scripts/plot_figures.py");
      cmd->add_option("--shard", f->shard,
                      "run only shard i of K (jobs with index % K == i), e.g. 0/4; no table");
      return [f] { return run(*f); };
    }};

}  // namespace

}  // namespace platoon::cli
