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
#include "cli/flag_lists.h"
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
#include "model/enumeration.h"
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

//! One experiment of the command line, checked: a combination of its lists (flag_lists.h), or
//! the whole line when no flag has a list.
struct PreparedRun {
  Experiment e;
  std::optional<PrecisionSpec> target;
  std::optional<ThresholdSpec> threshold;
  std::optional<SearchFlags> search;
  std::optional<bool> stable;  //!< the gains inside the string-stability region (CACC only)
};

PreparedRun prepare_run(const RunFlags& f) {
  PreparedRun p;
  std::string where, config_text, pmf_text;
  Origins origins;
  p.target = precision_flags(f);
  p.threshold = threshold_flags(f);
  p.e = build_experiment(f, where, config_text, origins, pmf_text);
  if (p.target) p.e.samples = p.target->max_samples;  // n is at most the cap
  if (p.threshold) p.e.samples = p.threshold->max_samples;
  p.search = search_flags(f, p.threshold.has_value());
  validate_with_origins(p.e, where, config_text, origins, pmf_text);
  if (p.search) check_search(p.e, *p.search);
  if ((p.target || p.threshold) && p.e.scenario.sampling.exact())
    throw FieldError("sampling.method", kCommandLine, kExactTargetRefusal);
  if (p.target && p.e.scenario.sampling.draws_proposal())
    if (const std::string why = importance_precision_refusal(*p.target); !why.empty())
      throw FieldError("sampling.method", kCommandLine, why);
  if (p.e.scenario.coordination == Coordination::cacc) {
    const Scenario& s = p.e.scenario;
    p.stable = inside_region(s.r, s.ka, s.kv, s.kp, s.hw_s, s.tau0_s);
  }
  return p;
}

//! The warnings of one experiment (validate.h's, and the gains outside the region).
void log_run_warnings(const PreparedRun& p) {
  auto log = spdlog::get(kLoggerName);
  for (const auto& w : warnings(p.e)) log->warn("{}", w);
  if (p.stable && !*p.stable) {
    const Scenario& s = p.e.scenario;
    log->warn(
        "gains (ka, kv, kp) = ({}, {}, {}) lie outside the string-stability region for r = {} "
        "(hw = {} s, tau0 = {} s); running anyway: the region is a sufficient condition",
        s.ka, s.kv, s.kp, s.r, s.hw_s, s.tau0_s);
  }
}

//! What one experiment's sampling ends with, once reported: its CSV rows and result document.
struct ReportedRun {
  CsvTable csv{{}};
  nlohmann::json doc;
};

//! Samples `p` under its policy (FixedSamples, or one more block until the target is met).
PolicyRun sample_run(const PreparedRun& p, const RunControl& control) {
  return run_under_policy(p.e, *sample_policy_for(p.target, p.threshold), control);
}

//! Prints the table of a sampled run (and a target's lines) on stdout and makes its CSV rows
//! (`links` link columns: the most followers of the run's experiments; -1: its own) and its result
//! document (with `info`'s provenance).
ReportedRun report_run(const PreparedRun& p, const PolicyRun& sampled, const RunInfo& info,
                       int links) {
  const Experiment& e = p.e;
  const std::vector<Tally>& tallies = sampled.tallies;
  const std::vector<std::vector<BlockSums>>& blocks = sampled.blocks;
  // A threshold target's sequences are those of its view (threshold_table.h): P untuned.
  const std::optional<PrecisionSpec> sequences =
      p.target      ? p.target
      : p.threshold ? std::optional<PrecisionSpec>(threshold_sequence_view(*p.threshold))
                    : std::nullopt;
  for (std::size_t j = 0; j < tallies.size(); ++j)
    if (const std::string w = importance_warning(summarize(tallies[j])); !w.empty())
      spdlog::get(kLoggerName)->warn("D0 = {:g}: {}", e.D0_mps2[j], w);
  std::cout << table_text(e, tallies, sequences, blocks) << std::flush;
  ReportedRun out;
  out.csv = p.target      ? precision_experiment_table(*p.target, e, tallies, blocks, links)
            : p.threshold ? threshold_experiment_table(*p.threshold, e, tallies, blocks, links)
                          : experiment_table(e, tallies, links);
  out.doc = result_to_json(e, tallies, info);
  out.doc["string_stable_region"] = p.stable ? nlohmann::json(*p.stable) : nlohmann::json(nullptr);
  if (p.target)
    out.doc["precision"] = report_precision(e, *p.target, blocks, pilot_platoons(tallies));
  if (p.threshold)
    out.doc["threshold"] = report_threshold(e, *p.threshold, blocks, pilot_platoons(tallies));
  return out;
}

//! Every combination of the lists, one after the other, under one progress bar: the tables
//! printed one per combination (headed by it), the CSV rows of all of them (the parameter
//! columns tell them apart), and one result file {"combinations", "runs"}.
int run_combinations(const RunFlags& f, const std::vector<FlagList>& lists,
                     const std::vector<std::map<std::string, std::string>>& combos, int threads) {
  auto log = spdlog::get(kLoggerName);
  if (switch_given(f.opt.at("dump-default"), "dump-default"))
    flag_error(lists.front().flag,
               *single_flag_value(f.opt.at(lists.front().flag), lists.front().flag),
               "--dump-default prints one experiment: give one value");
  std::vector<PreparedRun> runs;
  for (const auto& combo : combos) {  // every combination checked before any work
    RunFlags one = f;
    one.overrides = combo;
    runs.push_back(prepare_run(one));
    if (runs.back().search)
      flag_error(lists.front().flag, combo.at(lists.front().flag),
                 "a design search (--search) runs one experiment: give each flag one value");
  }
  std::optional<OutputFiles> files;
  if (const std::string* out = f.value("out")) files = check_outputs(*out);
  int links = 0;
  std::int64_t total = 0;
  for (const PreparedRun& p : runs) {
    log_run_warnings(p);
    links = std::max(links, p.e.scenario.followers);
    total += p.e.samples * static_cast<std::int64_t>(p.e.D0_mps2.size());
  }
  RunInfo info = start_run(runs.front().e.seed, threads);
  Progress progress("run", total, "samples");
  if (runs.front().target) progress.set_total_kind(TotalKind::at_most);
  RunControl control;
  control.threads = threads;
  control.cancel = &interrupt_flag();
  control.on_samples_done = [&progress](std::int64_t n) { progress.add(n); };
  control.on_warning = [](const std::string& w) { spdlog::get(kLoggerName)->warn("{}", w); };
  std::vector<PolicyRun> sampled;
  for (const PreparedRun& p : runs) sampled.push_back(sample_run(p, control));
  progress.finish();
  finish_run(info);
  std::optional<CsvTable> csv;
  nlohmann::json docs = nlohmann::json::array(), labels = nlohmann::json::array();
  for (std::size_t k = 0; k < runs.size(); ++k) {
    const std::string label = combination_label(lists, combos[k]);
    std::cout << fmt::format("{}# {}\n", k ? "\n" : "", label);
    ReportedRun one = report_run(runs[k], sampled[k], info, links);
    if (!csv) csv.emplace(one.csv.columns());
    for (const auto& row : one.csv.rows()) csv->add_row(row);
    nlohmann::json combination = nlohmann::json::object();
    for (const FlagList& l : lists) combination[l.flag] = combos[k].at(l.flag);
    one.doc["combination"] = combination;
    docs.push_back(std::move(one.doc));
    labels.push_back(label);
  }
  if (files) {
    nlohmann::json flags = nlohmann::json::array();
    for (const FlagList& l : lists) flags.push_back(l.flag);
    const nlohmann::json doc = {{"lists", flags},
                                {"combinations", labels},
                                {"runs", docs},
                                {"provenance", provenance_to_json(info)}};
    write_file_atomically(files->json, doc.dump(2) + "\n");
    write_file_atomically(files->csv, csv->to_string());
    log->info("wrote {} and {}", files->json, files->csv);
  }
  return 0;
}

int run(const RunFlags& f) {
  reject_extras(*f.cmd);
  auto log = spdlog::get(kLoggerName);
  if (switch_given(f.opt.at("list-fields"), "list-fields")) {
    std::cout << field_table_text() << std::flush;
    return 0;
  }
  int threads = 0;
  if (const std::string* t = f.value("threads"))
    threads = static_cast<int>(parse_integer_flag("threads", *t, 0, kMaxThreads));
  const std::vector<FlagList> lists = listed_flags(f);
  if (!lists.empty()) return run_combinations(f, lists, flag_combinations(lists), threads);

  const bool dump = switch_given(f.opt.at("dump-default"), "dump-default");
  const std::string* out = f.value("out");
  const PreparedRun p = prepare_run(f);
  const Experiment& e = p.e;
  if (dump) {
    std::cout << experiment_json_with_docs(e).dump(2) << '\n';
    return 0;
  }
  std::optional<OutputFiles> files;
  if (out) files = check_outputs(*out);
  log_run_warnings(p);

  RunInfo info = start_run(e.seed, threads);
  Progress progress("run", e.samples * static_cast<std::int64_t>(e.D0_mps2.size()), "samples");
  if (p.target) progress.set_total_kind(TotalKind::at_most);  // e.samples is the cap
  RunControl control;
  control.threads = threads;
  control.cancel = &interrupt_flag();
  control.on_samples_done = [&progress](std::int64_t n) { progress.add(n); };
  control.on_warning = [](const std::string& w) { spdlog::get(kLoggerName)->warn("{}", w); };
  if (p.search) {
    CsvTable probes({"D0", "probe", p.search->field->key, "verdict", "met", "n", "cs_lo", "cs_hi",
                     "answer", "sequence", "estimate", "stopped_by", "crude_fallback"});
    nlohmann::json doc = {{"search", run_search(e, *p.search, *p.threshold, control, probes)}};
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
  const PolicyRun sampled = sample_run(p, control);
  progress.finish();
  finish_run(info);
  ReportedRun one = report_run(p, sampled, info, -1);
  if (files) {
    write_file_atomically(files->json, one.doc.dump(2) + "\n");
    write_file_atomically(files->csv, one.csv.to_string());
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
                          "and a flag may be given once. A list on a numeric flag (--d 7,8 "
                          "--followers 3,4) runs every combination, a row per combination and D0. "
                          "Exit status: 0 done, 2 bad input "
                          "(nothing written), 130/143 interrupted.");
                      auto flags = std::make_shared<RunFlags>();
                      add_run_flags(cmd, *flags);
                      return [flags] { return run(*flags); };
                    }};

}  // namespace

}  // namespace platoon::cli
