//! `platoon run`: one experiment from flags and/or a JSON config, over a list of D0 values; prints
//! a table to stdout and, with --out PREFIX, writes PREFIX.json and PREFIX.csv atomically (with
//! --out DIR, an existing folder, DIR/result.json and DIR/result.csv). Its parts: the flags
//! (run_flags.h), the experiment they describe (experiment_flags.h), the result files
//! (output_files.h), the targets (target_flags.h), the sweep's sample policy run in memory
//! (sweep/run/policy_run.h), what is printed (run_report.h) and the design search
//! (design_search.h).

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>

#include "cli/command_registry.h"
#include "cli/design_search.h"
#include "cli/experiment_flags.h"
#include "cli/flag_parse.h"
#include "cli/interrupt.h"
#include "cli/logging.h"
#include "cli/output_files.h"
#include "cli/progress.h"
#include "cli/run_flags.h"
#include "cli/run_report.h"
#include "cli/target_flags.h"
#include "io/atomic_file.h"
#include "io/csv_table.h"
#include "io/experiment_json.h"
#include "io/field_registry.h"
#include "io/json_fields.h"
#include "io/provenance.h"
#include "io/result_json.h"
#include "kernel/simulate.h"
#include "model/validate.h"
#include "stability/string_stability_region.h"
#include "sweep/output/precision_table.h"
#include "sweep/output/threshold_table.h"
#include "sweep/run/policy_run.h"
#include "sweep/run/precision_target.h"

namespace platoon::cli {

namespace {

//! Largest --threads accepted (0 = all cores).
constexpr int kMaxThreads = 4096;

int run(const RunFlags& f) {
  reject_extras(*f.cmd);
  auto log = spdlog::get(kLoggerName);
  if (switch_given(f.opt.at("list-fields"), "list-fields")) {
    std::cout << field_table_text() << std::flush;
    return 0;
  }
  const bool dump = switch_given(f.opt.at("dump-default"), "dump-default");
  int threads = 0;
  if (const std::string* t = f.value("threads"))
    threads = static_cast<int>(parse_integer_flag("threads", *t, 0, kMaxThreads));
  const std::string* out = f.value("out");
  std::string where, config_text, pmf_text;
  Origins origins;
  const std::optional<PrecisionSpec> target = precision_flags(f);
  const std::optional<ThresholdSpec> threshold = threshold_flags(f);
  Experiment e = build_experiment(f, where, config_text, origins, pmf_text);
  if (target) e.samples = target->max_samples;  // n is at most the cap
  if (threshold) e.samples = threshold->max_samples;
  std::optional<SearchFlags> search = search_flags(f, threshold.has_value());
  validate_with_origins(e, where, config_text, origins, pmf_text);
  if (search) check_search(e, *search);
  if (target && e.scenario.sampling.importance())
    if (const std::string why = importance_precision_refusal(*target); !why.empty())
      throw FieldError("sampling.method", kCommandLine, why);
  if (dump) {
    std::cout << experiment_json_with_docs(e).dump(2) << '\n';
    return 0;
  }
  std::optional<OutputFiles> files;
  if (out) files = check_outputs(*out);

  for (const auto& w : warnings(e)) log->warn("{}", w);
  std::optional<bool> stable;
  if (e.scenario.coordination == Coordination::cacc) {
    const Scenario& s = e.scenario;
    stable = inside_region(s.r, s.ka, s.kv, s.kp, s.hw_s, s.tau0_s);
    if (!*stable)
      log->warn(
          "gains (ka, kv, kp) = ({}, {}, {}) lie outside the string-stability region for r = {} "
          "(hw = {} s, tau0 = {} s); running anyway: the region is a sufficient condition",
          s.ka, s.kv, s.kp, s.r, s.hw_s, s.tau0_s);
  }

  RunInfo info = start_run(e.seed, threads);
  Progress progress("run", e.samples * static_cast<std::int64_t>(e.D0_mps2.size()), "samples");
  if (target) progress.set_total_kind(TotalKind::at_most);  // e.samples is the cap
  RunControl control;
  control.threads = threads;
  control.cancel = &interrupt_flag();
  control.on_samples_done = [&progress](std::int64_t n) { progress.add(n); };
  if (search) {
    CsvTable probes({"D0", "probe", search->field->key, "verdict", "met", "n", "cs_lo", "cs_hi",
                     "answer", "sequence"});
    nlohmann::json doc = {{"search", run_search(e, *search, *threshold, control, probes)}};
    progress.finish();
    finish_run(info);
    doc["experiment"] = experiment_to_json(e);
    doc["provenance"] = provenance_to_json(info);
    if (files) {
      write_file_atomically(files->json, doc.dump(2) + "\n");
      write_file_atomically(files->csv, probes.to_string());
      log->info("wrote {} and {}", files->json, files->csv);
    }
    return 0;
  }
  // The sweep's sample policy: FixedSamples, or one more block until the target is met.
  const PolicyRun sampled = run_under_policy(e, *sample_policy_for(target, threshold), control);
  const std::vector<Tally>& tallies = sampled.tallies;
  const std::vector<std::vector<BlockSums>>& blocks = sampled.blocks;
  progress.finish();
  finish_run(info);

  // A threshold target's sequences are those of its view (threshold_table.h): P untuned.
  const std::optional<PrecisionSpec> sequences =
      target      ? target
      : threshold ? std::optional<PrecisionSpec>(threshold_sequence_view(*threshold))
                  : std::nullopt;
  for (std::size_t p = 0; p < tallies.size(); ++p)
    if (const std::string w = importance_warning(summarize(tallies[p])); !w.empty())
      spdlog::get(kLoggerName)->warn("D0 = {:g}: {}", e.D0_mps2[p], w);
  std::cout << table_text(e, tallies, sequences, blocks) << std::flush;
  nlohmann::json precision = nullptr;
  const CsvTable csv = target      ? precision_experiment_table(*target, e, tallies, blocks)
                       : threshold ? threshold_experiment_table(*threshold, e, tallies, blocks)
                                   : experiment_table(e, tallies);
  if (target) precision = report_precision(e, *target, blocks);
  nlohmann::json threshold_json = nullptr;
  if (threshold) threshold_json = report_threshold(e, *threshold, blocks);
  if (files) {
    nlohmann::json doc = result_to_json(e, tallies, info);
    doc["string_stable_region"] = stable ? nlohmann::json(*stable) : nlohmann::json(nullptr);
    if (target) doc["precision"] = precision;
    if (threshold) doc["threshold"] = threshold_json;
    write_file_atomically(files->json, doc.dump(2) + "\n");
    write_file_atomically(files->csv, csv.to_string());
    log->info("wrote {} and {}", files->json, files->csv);
  }
  return 0;
}

RegisterCommand register_run{"run", 10, [](CLI::App& app) -> std::function<int()> {
                      auto* cmd = app.add_subcommand(
                          "run", "simulate one experiment over a list of D0 values");
                      cmd->footer(
                          "Every field is a JSON key of --config and a flag (run --list-fields); "
                          "numbers are decimal in JSON syntax, lists one comma-separated value, "
                          "and a flag may be given once. Exit status: 0 done, 2 bad input "
                          "(nothing written), 130/143 interrupted.");
                      auto flags = std::make_shared<RunFlags>();
                      add_run_flags(cmd, *flags);
                      return [flags] { return run(*flags); };
                    }};

}  // namespace

}  // namespace platoon::cli
