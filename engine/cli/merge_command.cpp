//! `platoon merge DIR... --into results/<sweep> --sweep sweeps/<sweep>.json`: gathers the blocks
//! written by shards (`platoon sweep FILE --shard i/K`, e.g. the tasks of a job array) into the
//! cache beside the sweep folder and writes the same table.csv, summary.json, job files,
//! comparisons and figures as a single run of the sweep (docs/CLUSTER.md).

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <iostream>
#include <memory>

#include "cli/command_registry.h"
#include "cli/interrupt.h"
#include "cli/logging.h"
#include "cli/sweep_override_flags.h"
#include "cli/sweep_page.h"
#include "io/json_fields.h"
#include "io/json_text.h"
#include "kernel/simulate.h"
#include "model/validation_error.h"
#include "sweep/cache/shard_merge.h"
#include "sweep/output/aggregator.h"
#include "sweep/output/contrast.h"
#include "sweep/output/figure_script.h"
#include "sweep/output/result_layout.h"
#include "sweep/plan/sweep_plan.h"
#include "sweep/spec/sweep_spec.h"

namespace platoon::cli {

namespace {

namespace fs = std::filesystem;

constexpr std::size_t kMissingListed = 10;

struct MergeFlags {
  std::vector<std::string> dirs;
  std::string into;
  std::string sweep_file;
  bool no_figures = false, force = false;
  OverrideFlags overrides;  //!< --seed, --set: the same as the shards'
};

int run(const MergeFlags& f) {
  auto log = spdlog::get(kLoggerName);
  if (f.sweep_file == "-")
    throw FieldError("sweep", "command line",
                     "--sweep -: pass the sweep file the shards ran (the folder records it)");
  const std::string text = read_text_file(f.sweep_file, kMaxInputBytes, &interrupt_flag());
  const nlohmann::json j = parse_json_text(text, f.sweep_file);
  if (sweep_kind(j, f.sweep_file) == "stability")
    throw FieldError("sweep", f.sweep_file,
                     fmt::format("{} is a stability sweep: it has no jobs to merge", f.sweep_file));
  const std::vector<SweepOverride> overrides = read_override_flags(f.overrides);
  const SweepPlan plan =
      plan_overridden(read_sweep(text, j, overrides, f.sweep_file), overrides, &interrupt_flag());
  resolve_contrasts(plan);  // checked before anything is merged
  for (const auto& d : f.dirs) {
    std::error_code ec;
    if (!fs::is_directory(d, ec))
      throw FieldError("dirs", "command line",
                       fmt::format("{} is not a folder{}", text_excerpt(d),
                                   ec ? " (" + ec.message() + ")" : std::string()));
  }
  ResultLayout layout;
  try {
    layout = layout_for_sweep_dir(f.into);
  } catch (const std::invalid_argument& e) {
    throw FieldError("into", "command line", e.what());
  }
  AggregateOptions agg;
  agg.sweep_file = f.sweep_file;
  agg.cancel = &interrupt_flag();
  agg.overrides = override_origins(overrides);
  agg.reference = load_table1_reference(plan, agg);
  layout.prepare(true, sweep_owner_name(f.sweep_file), f.force);

  std::vector<fs::path> dirs(f.dirs.begin(), f.dirs.end());
  const ShardMergeResult m = merge_shard_outputs(plan, dirs, layout, &interrupt_flag());
  if (!m.missing.empty()) {
    std::vector<MissingBlocks> missing = m.missing;
    std::stable_sort(missing.begin(), missing.end(),
                     [](const MissingBlocks& a, const MissingBlocks& b) { return a.job < b.job; });
    std::string list;
    std::int64_t blocks = 0;
    for (std::size_t k = 0; k < missing.size(); ++k) {
      blocks += missing[k].blocks;
      if (k >= kMissingListed) continue;
      const SweepJob& job = plan.jobs[missing[k].job];
      list += fmt::format("\n  job {} ({}, {}) at D0 = {}: {} block(s)", job.index, job.label(),
                          job.id, missing[k].D0_mps2, missing[k].blocks);
    }
    if (missing.size() > kMissingListed)
      list += fmt::format("\n  ... and {} more (job, D0) pairs", missing.size() - kMissingListed);
    log->error(
        "{} block(s) of sweep {} have no trustworthy copy in the folders given or in {}:{}\n"
        "run their shards again (or `platoon sweep {} --results {}`, which computes only those)",
        blocks, plan.spec.name, layout.blocks_dir().string(), list, f.sweep_file,
        layout.results_dir.string());
    return 1;
  }
  log->info("merge {}: {} job(s), {} block(s) imported from {} folder(s), {} already in {}",
            plan.spec.name, plan.jobs.size(), m.imported, dirs.size(), m.already_there,
            layout.blocks_dir().string());
  if (layout.sweep != plan.spec.name)
    log->warn("--into {} is not named after the sweep ({}): `platoon sweep` would write results/{}",
              f.into, plan.spec.name, plan.spec.name);
  const AggregateResult out = write_sweep_outputs(plan, m.summary.records, layout, agg);
  write_sweep_copy(layout.sweep_dir(), overrides.empty() ? text : plan.spec.source.dump(2) + "\n");
  log->info("wrote {} and {}", out.table_csv.string(), out.summary_json.string());
  return finish_sweep_folder(f.sweep_file, layout.sweep_dir(), !f.no_figures);
}

RegisterCommand register_merge{
    "merge", 25, [](CLI::App& app) -> std::function<int()> {
      auto* cmd = app.add_subcommand(
          "merge", "gather the blocks of shards (sweep --shard i/K) into one table and summary");
      auto f = std::make_shared<MergeFlags>();
      cmd->add_option("dirs", f->dirs,
                      "shard outputs: results folders (with .cache/blocks), .cache folders or "
                      "blocks folders")
          ->required();
      cmd->add_option("--into", f->into, "the sweep folder to write, e.g. results/<sweep>")
          ->required();
      cmd->add_option("--sweep", f->sweep_file,
                      "the sweep file the shards ran (sweeps/<sweep>.json)")
          ->required();
      cmd->add_flag("--no-figures", f->no_figures,
                    "draw no figures (the page is still written, and says so)");
      f->overrides = add_override_flags(cmd);
      cmd->add_flag("--force", f->force,
                    "take over a sweep folder that belongs to another sweep file");
      return [f] { return run(*f); };
    }};

}  // namespace

}  // namespace platoon::cli
