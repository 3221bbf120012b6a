//! `platoon sweep FILE`: expands a sweep file into jobs, computes the blocks of samples the cache
//! does not hold yet (all cores, or all ranks under mpirun), stores each block as soon as it is
//! done, then writes the job files, the table, the summary, the asked-for comparisons and the
//! figures under <results>/<name>/ (docs/SWEEPS.md). Everything that can be checked is checked
//! before anything is written or computed.

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <iostream>
#include <memory>
#include <optional>

#include "cli/command_registry.h"
#include "cli/flag_parse.h"
#include "cli/interrupt.h"
#include "cli/logging.h"
#include "cli/progress.h"
#include "cli/search_sweep_run.h"
#include "cli/sweep_figures.h"
#include "cli/sweep_override_flags.h"
#include "cli/sweep_page.h"
#include "io/atomic_file.h"
#include "io/json_text.h"
#include "kernel/simulate.h"
#include "model/validate.h"
#include "studies/stability_sweep.h"
#include "sweep/mpi/mpi_launch.h"
#include "sweep/mpi/mpi_sweep.h"
#include "sweep/output/aggregator.h"
#include "sweep/output/contrast.h"
#include "sweep/output/figure_script.h"
#include "sweep/output/result_layout.h"
#include "sweep/plan/sweep_plan.h"
#include "sweep/run/sweep_runner.h"
#include "sweep/run/work_estimate.h"
#include "sweep/run/work_list.h"
#include "sweep/spec/sweep_spec.h"

namespace platoon::cli {

namespace {

namespace fs = std::filesystem;

constexpr int kMaxThreads = 4096;
constexpr std::int64_t kMaxShards = 1'000'000;

struct SweepFlags {
  std::string file;
  std::string results = "results";
  bool dry_run = false, force = false, no_figures = false;
  CLI::Option* threads_opt = nullptr;  //!< --threads, read by the one flag rule (0: all cores)
  CLI::Option* shard_opt = nullptr;    //!< --shard i/K, read by the one flag rule
  OverrideFlags overrides;             //!< --seed, --set
};

//! Progress on stderr: one bar (or log line) over the samples to compute, and a line per job.
//! `open_total`: a precision target, whose later rounds add work, so the bar's total is a lower
//! bound (TotalKind::at_least) and its time left says so.
class CommandProgress : public SweepProgress {
 public:
  explicit CommandProgress(bool open_total) : open_total_(open_total) {}
  void begin(std::size_t blocks, std::int64_t samples) override {
    if (blocks > 0) make_bar(samples);
  }
  void more(std::size_t blocks, std::int64_t samples) override {
    if (!bar_ && blocks > 0) make_bar(0);
    if (bar_) bar_->add_total(samples);
  }
  void samples_done(std::int64_t samples) override {
    if (bar_) bar_->add(samples);
  }
  void job_end(const SweepJob& job, std::size_t k, std::size_t n, double wall_s) override {
    spdlog::get(kLoggerName)
        ->info("job {}/{} done: {} ({}) in {:.2f} s", k + 1, n, job.label(), job.id, wall_s);
  }
  void end() override {
    if (bar_) bar_->finish();
  }

 private:
  void make_bar(std::int64_t samples) {
    bar_ = std::make_unique<Progress>("sweep", samples, "samples");
    if (open_total_) bar_->set_total_kind(TotalKind::at_least);
  }

  bool open_total_;
  std::unique_ptr<Progress> bar_;
};

//! --shard i/K by the one flag rule (flag_parse.h): two integers in decimal digits around one '/',
//! nothing else ("+0/3", " 0/3", "0/3 " and "0x1/3" are refused), 0 <= i < K.
std::pair<int, int> parse_shard(const std::string& text) {
  const std::string allowed = "expected i/K with 0 <= i < K (e.g. 0/4), each a whole number";
  const auto slash = text.find('/');
  if (slash == std::string::npos || text.find('/', slash + 1) != std::string::npos)
    flag_error("shard", text, allowed);
  const std::string a = text.substr(0, slash), b = text.substr(slash + 1);
  const auto digits = [](const std::string& t) {
    return !t.empty() && t.find_first_not_of("0123456789") == std::string::npos;
  };
  if (!digits(a) || !digits(b)) flag_error("shard", text, allowed);
  std::int64_t i = 0, k = 0;
  try {
    i = parse_integer_flag("shard", a, 0, kMaxShards - 1);
    k = parse_integer_flag("shard", b, 1, kMaxShards);
  } catch (const FieldError&) {
    flag_error("shard", text, fmt::format("{} and K <= {}", allowed, kMaxShards));
  }
  if (i >= k) flag_error("shard", text, allowed);
  return {static_cast<int>(i), static_cast<int>(k)};
}

int run_stability_kind(const SweepFlags& f, const nlohmann::json& j, const std::string& where,
                       const std::string& text) {
  std::string name = f.file == "-" ? "stability" : fs::path(f.file).stem().string();
  if (j.is_object() && j.contains("name") && j["name"].is_string())
    name = j["name"].get<std::string>();
  StabilitySweepOptions options;
  options.plot = !f.no_figures;
  options.python = kFigurePython;
  options.cancel = &interrupt_flag();
  if (f.dry_run) {
    std::cout << fmt::format(
        "stability sweep {}: closed-form regions and their numerical check, no jobs\n", name);
    return 0;
  }
  // The sweep is read and checked before its folder is made (run_stability_sweep).
  const fs::path out = fs::path(f.results) / name;
  run_stability_sweep(j, where, out, options);
  write_sweep_copy(out, text);
  spdlog::get(kLoggerName)->info("stability sweep {} written to {}", name, out.string());
  return finish_sweep_folder(f.file == "-" ? fs::path("sweep.json") : fs::path(f.file), out,
                             !f.no_figures);
}

void log_run(const SweepPlan& plan, const SweepRunSummary& run) {
  auto log = spdlog::get(kLoggerName);
  const BlockCounts& b = run.blocks;
  if (b.computed + b.extended > 0)
    log->info("sweep {}: {} block(s) computed, {} extended, {} reused ({} samples in {:.1f} s)",
              plan.spec.name, b.computed, b.extended, b.reused, b.samples_computed, run.wall_s);
  else
    log->info("sweep {}: nothing to compute, all {} block(s) reused", plan.spec.name, b.reused);
  for (const JobFailure& fail : run.failures) {
    const SweepJob& job = plan.jobs.at(fail.index);
    log->error("job {} ({}, {}) failed: {}", job.index, job.label(), job.id, fail.message);
  }
}

int run(const SweepFlags& f) {
  auto log = spdlog::get(kLoggerName);
  const auto t0 = std::chrono::steady_clock::now();
  int threads = 0;  // all cores, as in `platoon run`
  if (const std::string* t = single_flag_value(f.threads_opt, "threads"))
    threads = static_cast<int>(parse_integer_flag("threads", *t, 0, kMaxThreads));
  std::optional<std::pair<int, int>> shard;
  if (const std::string* v = single_flag_value(f.shard_opt, "shard")) shard = parse_shard(*v);
  if (f.file == "-" && detect_mpi_launch().distributed())
    throw FieldError("file", "command line",
                     "sweep -: under MPI only rank 0 could read standard input; pass a sweep file");

  // Read once (standard input cannot be read twice), then checked whole before anything else.
  const std::string where = f.file == "-" ? kStandardInputName : f.file;
  const std::string text = read_text_file(f.file, kMaxInputBytes, &interrupt_flag());
  const nlohmann::json j = parse_json_text(text, where);
  const std::vector<SweepOverride> overrides = read_override_flags(f.overrides);
  if (sweep_kind(j, where) == "stability") {
    if (!overrides.empty())
      throw FieldError(overrides.front().key, "command line",
                       fmt::format("{}: a stability sweep has no seed nor experiment fields to "
                                   "set; --seed and --set change Monte Carlo sweeps",
                                   overrides.front().origin));
    return is_secondary_mpi_rank() ? 0 : run_stability_kind(f, j, where, text);
  }

  const SweepSpec spec = read_sweep(text, j, overrides, where);
  // What the results folder keeps of the sweep file: the file itself, or the sweep as the
  // command line changed it.
  const std::string copy = overrides.empty() ? text : spec.source.dump(2) + "\n";
  const SweepPlan plan = plan_overridden(spec, overrides, &interrupt_flag());
  resolve_contrasts(plan);       // a contrast that selects no job, or two, fails before any work
  if (!spec.searches.empty()) {  // design searches: rounds of probes in this process
    if (is_secondary_mpi_rank()) return 0;
    CommandProgress progress(true);
    return run_search_sweep_command(
        {f.file, f.results, f.dry_run, f.force, f.no_figures, shard.has_value(), threads, &progress,
         copy, override_origins(overrides)},
        plan);
  }
  if (f.dry_run) {
    if (is_secondary_mpi_rank()) return 0;
    // A shard's dry run lists that shard's jobs (the ones it would compute), not the sweep's.
    std::cout << (shard ? describe_plan(plan, shard_jobs(plan, shard->first, shard->second),
                                        fmt::format("shard {}/{}", shard->first, shard->second))
                        : describe_plan(plan))
              << std::flush;
    // What is left after the cache, and the time it takes at the kernel's rate for each job: in
    // the log, as a run reports its cache, so that stdout stays the job listing scripts read.
    const std::vector<std::size_t> selected =
        shard ? shard_jobs(plan, shard->first, shard->second) : selected_jobs(plan, {});
    const std::string work = describe_work(
        estimate_work(plan, selected, f.results, f.force, threads, &interrupt_flag()));
    for (std::size_t a = 0, b; a < work.size(); a = b + 1) {
      b = work.find('\n', a);
      if (b == std::string::npos) b = work.size();
      if (b > a) log->info("sweep {}: {}", spec.name, work.substr(a, b - a));
    }
    return 0;
  }

  CommandProgress progress(spec.precision.has_value());
  SweepRunOptions options;
  options.results_dir = f.results;
  options.force = f.force;
  options.threads = threads;
  options.cancel = &interrupt_flag();
  options.progress = &progress;
  // A hook for the fault tests (tests/faults): computing the job with this id throws, so that a
  // failing job can be watched through the real binary (no valid input makes one fail today).
  if (const char* id = std::getenv("PLATOON_TEST_FAIL_JOB"); id && *id)
    options.compute = [id = std::string(id)](const SweepPlan& p, const BlockTask& t,
                                             const RunControl& c) {
      if (p.jobs.at(t.job).id == id)
        throw std::runtime_error("injected fault (PLATOON_TEST_FAIL_JOB)");
      return compute_block_task(p, t, c);
    };
  const bool sweep_outputs = !shard || shard->second == 1;
  if (shard) {
    options.only = shard_jobs(plan, shard->first, shard->second);
    if (options.only.empty()) {  // an empty `only` would mean every job
      log->info("shard {}/{}: no jobs (the sweep has {})", shard->first, shard->second,
                plan.jobs.size());
      return 0;
    }
  }
  // Outputs are checked (and the reference of a comparison read) before any work: bad input or an
  // unusable folder fails now, with nothing written. Under mpirun only rank 0 writes.
  const ResultLayout layout{f.results, spec.name};
  AggregateOptions agg;
  agg.sweep_file = f.file == "-" ? fs::path("sweep.json") : fs::path(f.file);
  agg.cancel = &interrupt_flag();
  agg.overrides = override_origins(overrides);
  if (!is_secondary_mpi_rank()) {
    if (sweep_outputs) agg.reference = load_table1_reference(plan, agg);
    layout.prepare(sweep_outputs, sweep_owner_name(f.file), f.force);
  }

  const std::optional<SweepRunSummary> distributed = run_sweep_distributed(plan, options);
  if (!distributed) return 0;
  const SweepRunSummary& run = *distributed;
  log_run(plan, run);
  const auto computed = std::chrono::steady_clock::now();
  const int failed = run.failures.empty() ? 0 : 1;
  if (!sweep_outputs) {
    log->info(
        "shard {}/{}: {} job(s) done, blocks in {}; `platoon merge` (or the sweep without "
        "--shard on the same --results) writes the table",
        shard->first, shard->second, run.records.size(), layout.blocks_dir().string());
    return failed;
  }
  agg.failures = run.failures;
  const AggregateResult out = write_sweep_outputs(plan, run.records, layout, agg);
  write_sweep_copy(layout.sweep_dir(), copy);
  log->info("wrote {} and {}", out.table_csv.string(), out.summary_json.string());
  const auto written = std::chrono::steady_clock::now();
  const int rc = finish_sweep_folder(agg.sweep_file, layout.sweep_dir(), !f.no_figures);
  const auto seconds = [](auto a, auto b) { return std::chrono::duration<double>(b - a).count(); };
  const auto end = std::chrono::steady_clock::now();
  log->info(
      "sweep {} finished in {:.1f} s wall time: {:.1f} s to read and compute, {:.1f} s to write "
      "the tables, {:.1f} s for the figures and the page",
      spec.name, seconds(t0, end), seconds(t0, computed), seconds(computed, written),
      seconds(written, end));
  if (failed)
    log->error(
        "sweep {}: {} of {} job(s) failed (named above and in {}); the table holds the "
        "others; a rerun computes only what is missing",
        spec.name, run.failures.size(), plan.jobs.size(), out.summary_json.string());
  return failed ? 1 : rc;
}

RegisterCommand register_sweep{
    "sweep", 20, [](CLI::App& app) -> std::function<int()> {
      auto* cmd = app.add_subcommand("sweep", "run a sweep file: jobs, table, summary, figures");
      auto f = std::make_shared<SweepFlags>();
      cmd->add_option("file", f->file, "the sweep file (sweeps/<name>.json), or - for stdin")
          ->required();
      cmd->add_option("--results", f->results, "results folder (results/<name>/ is written)");
      cmd->add_flag("--dry-run", f->dry_run, "list the jobs (id and varying fields), run nothing");
      cmd->add_flag("--force", f->force,
                    "compute every block again, and take over a results folder of another sweep "
                    "file with the same name");
      f->threads_opt = cmd->add_option("--threads", "threads, 0 = all cores (0)");
      cmd->add_flag("--no-figures", f->no_figures,
                    "draw no figures (the page is still written, and says so)");
      f->overrides = add_override_flags(cmd);
      f->shard_opt = cmd->add_option(
          "--shard", "run only shard i of K (jobs with index % K == i), e.g. 0/4; no table");
      return [f] { return run(*f); };
    }};

}  // namespace

}  // namespace platoon::cli
