//! `platoon run`: one experiment from flags and/or a JSON config, over a list of D0 values; prints
//! a table to stdout and, with --out PREFIX, writes PREFIX.json and PREFIX.csv atomically (with
//! --out DIR, an existing folder, DIR/result.json and DIR/result.csv). Its field flags come from
//! the registry (io/field_registry.h) and are read by cli/flag_parse.h's one rule.

#include <fmt/format.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <climits>
#include <filesystem>
#include <functional>
#include <iostream>
#include <limits>
#include <map>
#include <optional>

#include "cli/command_registry.h"
#include "cli/flag_parse.h"
#include "cli/interrupt.h"
#include "cli/logging.h"
#include "cli/progress.h"
#include "core/parallel.h"
#include "io/atomic_file.h"
#include "io/csv_table.h"
#include "io/experiment_json.h"
#include "io/field_registry.h"
#include "io/json_fields.h"
#include "io/json_text.h"
#include "io/pmf_json.h"
#include "io/provenance.h"
#include "io/result_json.h"
#include "kernel/simulate.h"
#include "model/burst_spelling.h"
#include "model/validate.h"
#include "stability/string_stability_region.h"
#include "stats/metrics.h"
#include "sweep/aggregator.h"
#include "sweep/cache_layout.h"
#include "sweep/grid_search.h"
#include "sweep/precision_table.h"
#include "sweep/precision_target.h"
#include "sweep/threshold_table.h"
#include "sweep/threshold_target.h"

namespace platoon::cli {

namespace {

//! Largest --threads accepted (0 = all cores).
constexpr int kMaxThreads = 4096;
//! What `--out DIR` writes inside an existing folder DIR.
constexpr const char* kResultStem = "result";

//! The command's flags: the registry's fields (io/field_registry.h), one unbound CLI11 option each,
//! read with cli/flag_parse.h's rule, plus the flags about the run itself.
struct RunFlags {
  CLI::App* cmd = nullptr;
  std::map<std::string, CLI::Option*> opt;  //!< by flag name without dashes

  const std::string* value(const std::string& name) const {
    return single_flag_value(opt.at(name), name);
  }
  bool given(const std::string& name) const { return opt.at(name)->count() > 0; }
};

//! The help line of a field's flag: its help, what it takes and its default.
std::string flag_help(const FieldSpec& f) {
  const Experiment d;
  std::string def;
  if (f.is_present(d)) {
    const nlohmann::json v = f.get(d);
    def = v.is_string() ? v.get<std::string>() : v.dump();
    if (f.key == "D0") def = "4.75 .. 9.75 by 0.5";
  }
  std::string takes;
  switch (f.kind) {
    case FieldKind::choice:
      for (const auto& c : f.choices) takes += (takes.empty() ? "" : " | ") + c;
      break;
    case FieldKind::integer:
    case FieldKind::unsigned_integer:
      takes = "integer " + integer_range_phrase(f.min_integer, f.max_integer);
      break;
    case FieldKind::number_list:
    case FieldKind::integer_list:
      takes = f.list_size == 2 ? "MIN MAX" : "comma-separated list";
      if (!f.unit.empty() && f.unit != "1") takes += ", " + f.unit;
      break;
    case FieldKind::number:
      if (!f.unit.empty() && f.unit != "1") takes = f.unit;
      break;
    case FieldKind::boolean:
      break;
  }
  std::string h = f.help;
  if (!takes.empty()) h += "; " + takes;
  if (!def.empty() && f.kind != FieldKind::boolean) h += " (" + def + ")";
  if (!f.key.empty() && f.key != f.flag) h += " [" + f.key + "]";
  return h;
}

CLI::Option* add_value(CLI::App* cmd, const std::string& name, const std::string& help) {
  return cmd->add_option(name)->description(help);
}

CLI::Option* add_switch(CLI::App* cmd, const std::string& name, const std::string& help) {
  return cmd->add_flag(name)->description(help);
}

void add_flags(CLI::App* cmd, RunFlags& f) {
  f.cmd = cmd;
  auto& o = f.opt;
  o["config"] = add_value(cmd, "--config", "experiment JSON file (- for stdin); flags override it");
  o["out"] =
      add_value(cmd, "--out",
                "write PREFIX.json and PREFIX.csv (atomically); an existing folder DIR gets DIR/" +
                    std::string(kResultStem) + ".json and DIR/" + kResultStem + ".csv");
  o["dump-default"] = add_switch(
      cmd, "--dump-default",
      "print the experiment (the defaults, with any config and flags) as JSON, with a \"_doc\" "
      "object describing every field, and exit; it reads back with --config");
  o["list-fields"] = add_switch(
      cmd, "--list-fields", "print every field: JSON key, flag, what it takes, default, meaning");
  o["threads"] = add_value(cmd, "--threads", "threads, 0 = all cores (0)");
  o["pmf"] = add_value(cmd, "--pmf", "deceleration pmf JSON file (see --dump-default's pmf)");
  o["halfwidth"] = add_value(
      cmd, "--halfwidth",
      "target precision: sample each D0 in blocks of 500 until the anytime-valid confidence "
      "sequence of --precision-metric has at most this half-width (or --max-samples); replaces "
      "--samples");
  o["precision-metric"] = add_value(
      cmd, "--precision-metric",
      "the metric --halfwidth narrows: p_collision | expected_collisions | severity (p_collision)");
  o["at-most"] = add_value(
      cmd, "--at-most",
      "threshold target: is P <= P0? sample each D0 in blocks of 500 until the anytime-valid "
      "confidence sequence of P excludes P0 (or --max-samples), and say below / above / "
      "undecided; replaces --samples");
  o["at-least"] = add_value(cmd, "--at-least", "threshold target: is P >= P0? (as --at-most)");
  o["search"] = add_value(
      cmd, "--search",
      "design search: the field (a JSON key, e.g. d or hw) whose --search-values are bisected, "
      "per D0, for the smallest (--search-want) value meeting --at-most / --at-least");
  o["search-values"] =
      add_value(cmd, "--search-values", "the search grid: increasing comma-separated values");
  o["search-want"] = add_value(cmd, "--search-want", "smallest | largest (smallest)");
  o["max-samples"] = add_value(
      cmd, "--max-samples",
      "cap on n per D0 under --halfwidth, --at-most or --at-least; integer 1..2^40 (100000)");
  o["target-confidence"] = add_value(
      cmd, "--target-confidence",
      "confidence of the confidence sequence of --halfwidth, --at-most or --at-least (0.95)");
  for (const auto& field : experiment_fields()) {
    if (field.flag.empty()) continue;
    const std::string name = "--" + field.flag;
    if (field.kind == FieldKind::boolean)
      o[field.flag] = add_switch(cmd, name, flag_help(field));
    else if (field.list_size == 2)
      o[field.flag] = add_value(cmd, name, flag_help(field))->expected(1, 2);
    else
      o[field.flag] = add_value(cmd, name, flag_help(field));
    o[field.flag]->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  }
  for (const char* name :
       {"config", "out", "threads", "pmf", "halfwidth", "precision-metric", "max-samples",
        "target-confidence", "at-most", "at-least", "search", "search-values", "search-want"})
    o[name]->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  cmd->allow_extras();  // reject_extras names what is left over
}

//! Where each field's value came from, when not from the config: field path -> origin.
using Origins = std::map<std::string, std::string>;

//! A field's flag value as the JSON value check_field_value() takes.
nlohmann::json flag_json(const FieldSpec& f, const RunFlags& flags) {
  const std::string& name = f.flag;
  if (f.kind == FieldKind::boolean) return switch_given(flags.opt.at(name), name);
  std::string text;
  if (f.list_size == 2) {
    // --tau-range MIN MAX, or MIN,MAX: two numbers in all.
    const auto& r = flags.opt.at(name)->results();
    if (r.size() > 2)
      throw FieldError(name, kCommandLine,
                       fmt::format("--{} is given more than once or with more than two values: "
                                   "give it once, as --{} MIN MAX",
                                   name, name));
    for (const auto& x : r) text += (text.empty() ? "" : ",") + x;
  } else {
    text = *flags.value(name);
  }
  switch (f.kind) {
    case FieldKind::number:
      return parse_number_flag(name, text);
    case FieldKind::integer:
      return parse_integer_flag(name, text, f.min_integer,
                                static_cast<std::int64_t>(std::min<std::uint64_t>(
                                    f.max_integer, std::numeric_limits<std::int64_t>::max())));
    case FieldKind::unsigned_integer:
      return parse_unsigned_flag(name, text, static_cast<std::uint64_t>(f.min_integer),
                                 f.max_integer);
    case FieldKind::choice:
      return f.choices.at(static_cast<std::size_t>(parse_choice_flag(name, text, f.choices)));
    case FieldKind::number_list:
    case FieldKind::integer_list: {
      nlohmann::json list = nlohmann::json::array();
      const auto items = split_list_flag(name, text);
      if (f.list_size && items.size() != f.list_size)
        flag_error(name, text, fmt::format("expected {} numbers, MIN MAX", f.list_size));
      for (const auto& item : items) {
        if (f.kind == FieldKind::number_list) {
          list.push_back(parse_number_flag(name, item));
        } else {
          list.push_back(parse_integer_flag(name, item, f.min_integer,
                                            static_cast<std::int64_t>(f.max_integer)));
        }
      }
      return list;
    }
    case FieldKind::boolean:
      break;
  }
  return nullptr;
}

//! Applies every field flag given over `e`: first the values flags imply (--pmf-values implies
//! pmf.shape = table unless --pmf-shape is given), then the flags' own values.
void apply_field_flags(const RunFlags& flags, Experiment& e, Origins& origins) {
  const auto& fields = experiment_fields();
  std::map<std::string, std::string> set_by;  // key -> the flag that sets it
  for (const auto& f : fields) {
    if (f.flag.empty() || !flags.given(f.flag)) continue;
    std::vector<std::string> keys = f.also_sets;
    if (!f.key.empty()) keys.push_back(f.key);
    for (const auto& k : keys) {
      if (const auto it = set_by.find(k); it != set_by.end())
        throw FieldError(
            f.flag, kCommandLine,
            fmt::format("--{} and --{} both set {}: give one of them", it->second, f.flag, k));
      set_by[k] = f.flag;
    }
  }
  for (const auto& f : fields) {
    if (f.flag.empty() || !flags.given(f.flag)) continue;
    for (const auto& [key, value] : f.implies) {
      if (set_by.count(key)) continue;  // its own flag decides
      const FieldSpec* target = find_field(key);
      target->set(e, value);
      origins[key] = fmt::format("command line (--{} implies {} = {})", f.flag, key,
                                 value.is_string() ? value.get<std::string>() : value.dump());
    }
  }
  for (const auto& f : fields) {
    if (f.flag.empty() || !flags.given(f.flag)) continue;
    const std::string origin = fmt::format("command line (--{})", f.flag);
    nlohmann::json v = flag_json(f, flags);
    if (f.kind == FieldKind::boolean && !v.get<bool>()) continue;
    v = check_field_value(f, v, origin, f.key.empty() ? f.flag : f.key);
    f.set(e, v);
    if (!f.key.empty()) origins[f.key] = origin;
    for (const auto& k : f.also_sets) origins[k] = origin;
  }
  // A flag of another mode (--pmf-sigma with shape table) is refused, naming what the mode takes.
  for (const auto& f : fields) {
    if (f.flag.empty() || !flags.given(f.flag) || f.is_present(e)) continue;
    std::string takes;
    for (const auto& g : fields)
      if (g.present_mode == f.present_mode && g.is_present(e) && !g.flag.empty())
        takes += (takes.empty() ? "--" : ", --") + g.flag;
    const FieldSpec* mode = find_field(f.present_mode);
    std::string words = f.present_mode;
    std::replace(words.begin(), words.end(), '.', ' ');
    throw FieldError(f.flag, kCommandLine,
                     fmt::format("--{} is not used by {} {}: it takes {}", f.flag, words,
                                 mode->get(e).dump(), takes));
  }
}

//! The experiment the flags describe: the config (or the defaults), the --pmf file, then every
//! field flag given.
Experiment build_experiment(const RunFlags& f, std::string& where, std::string& config_text,
                            Origins& origins, std::string& pmf_text) {
  Experiment e;
  where = kCommandLine;
  if (const std::string* config = f.value("config")) {
    where = *config == "-" ? "<stdin>" : *config;
    config_text = read_text_file(*config, kMaxInputBytes, &interrupt_flag());
    e = parse_experiment_text(config_text, where);
  }
  if (const std::string* pmf = f.value("pmf")) {
    if (*pmf == "-" && f.value("config") && *f.value("config") == "-")
      flag_error("pmf", *pmf, "--config already reads standard input");
    const std::string pmf_where = *pmf == "-" ? "<stdin>" : *pmf;
    pmf_text = read_text_file(*pmf, kMaxInputBytes, &interrupt_flag());
    const auto j = parse_json_text(pmf_text, pmf_where);
    try {
      e.scenario.decel = pmf_from_json(j, pmf_where, "pmf");
    } catch (const FieldError& err) {
      throw with_line(err, pmf_text);
    }
    origins["pmf"] = pmf_where;
  }
  apply_field_flags(f, e, origins);
  return e;
}

//! The two result files --out names: PREFIX.json and PREFIX.csv, or inside an existing folder.
struct OutputFiles {
  std::string json, csv;
};

//! Checks --out before any work: the folder accepts files, neither name is a folder, each name
//! fits the file system.
OutputFiles check_outputs(const std::string& out) {
  namespace fs = std::filesystem;
  if (out.empty())
    flag_error("out", out,
               "a path prefix such as results/run1 (PREFIX.json, PREFIX.csv) or a folder");
  std::error_code ec;
  OutputFiles files;
  if (fs::is_directory(out, ec)) {
    const fs::path dir(out);
    files = {(dir / (std::string(kResultStem) + ".json")).string(),
             (dir / (std::string(kResultStem) + ".csv")).string()};
  } else if (out.back() == '/') {
    flag_error("out", out,
               "the folder does not exist: give an existing folder, or a path prefix such as "
               "results/run1 (PREFIX.json, PREFIX.csv)");
  } else {
    files = {out + ".json", out + ".csv"};
  }
  const std::string parent = parent_directory(files.json);
  ensure_writable_directory(parent);
  long name_max = pathconf(parent.c_str(), _PC_NAME_MAX);
  if (name_max <= 0) name_max = 255;
  for (const std::string& file : {files.json, files.csv}) {
    const std::string name = fs::path(file).filename().string();
    if (static_cast<long>(name.size()) > name_max)
      flag_error("out", out,
                 fmt::format("the file name {} is {} bytes long: this file system allows {}",
                             text_excerpt(name), name.size(), name_max));
    if (file.size() >= PATH_MAX)
      flag_error("out", out,
                 fmt::format("the path is {} bytes long: at most {}", file.size(), PATH_MAX - 1));
    if (fs::is_directory(file, ec))
      flag_error("out", out,
                 fmt::format("{} is a folder: the result cannot be written there", file));
    if (fs::exists(file, ec) && !fs::is_regular_file(file, ec))
      flag_error(
          "out", out,
          fmt::format("{} exists and is not a regular file: the result cannot replace it", file));
  }
  return files;
}

//! resolve_burst_spelling() (the channel in seconds to its per-message form, once every flag is
//! in) and validate(), with each error pointed at where its value came from: a flag, a file's line.
void validate_with_origins(Experiment& e, const std::string& where, const std::string& config_text,
                           const Origins& origins, const std::string& pmf_text) {
  try {
    resolve_burst_spelling(e, where);
    validate(e, where);
  } catch (const FieldError& err) {
    std::string key = err.field();
    if (const auto b = key.find('['); b != std::string::npos) key = key.substr(0, b);
    for (const std::string& k : {err.field(), key, key.substr(0, key.find('.'))}) {
      const auto it = origins.find(k);
      if (it == origins.end()) continue;
      if (k == "pmf" && !pmf_text.empty() && it->second.rfind("command line", 0) != 0)
        throw with_line(FieldError(err.field(), it->second, err.detail()), pmf_text);
      throw FieldError(err.field(), it->second, err.detail());
    }
    if (!config_text.empty()) throw with_line(err, config_text);
    throw;
  }
}

//! The precision target of --halfwidth and its companions, or nullopt without --halfwidth (the
//! companions alone are refused, naming the flag).
std::optional<PrecisionSpec> precision_flags(const RunFlags& f) {
  const std::string* h = f.value("halfwidth");
  if (!h) {
    if (const std::string* v = f.value("precision-metric"))
      flag_error("precision-metric", *v,
                 "it goes with --halfwidth H (a precision target); give --halfwidth");
    if (f.given("at-most") || f.given("at-least")) return std::nullopt;  // threshold_flags
    for (const char* name : {"max-samples", "target-confidence"})
      if (const std::string* v = f.value(name))
        flag_error(name, *v,
                   "it goes with --halfwidth H, --at-most P0 or --at-least P0 (a target); give "
                   "one of them");
    return std::nullopt;
  }
  PrecisionSpec p;
  p.halfwidth = parse_number_flag("halfwidth", *h);
  if (const std::string* m = f.value("precision-metric"))
    p.metric = static_cast<PrecisionMetric>(
        parse_choice_flag("precision-metric", *m, precision_metric_names()));
  if (const std::string* c = f.value("target-confidence"))
    p.confidence = parse_number_flag("target-confidence", *c);
  if (const std::string* n = f.value("max-samples"))
    p.max_samples = parse_integer_flag("max-samples", *n, 1, kMaxSamples);
  if (!(p.halfwidth > 0 && (p.metric != PrecisionMetric::p_collision || p.halfwidth < 0.5)))
    flag_error("halfwidth", *h,
               p.metric == PrecisionMetric::p_collision
                   ? "a half-width of P in (0, 0.5)"
                   : "a half-width > 0 in the metric's unit (collisions, m/s)");
  if (!(p.confidence > 0 && p.confidence < 1))
    flag_error("target-confidence", *f.value("target-confidence"), "a confidence in (0, 1)");
  if (f.given("samples"))
    flag_error("samples", *f.value("samples"),
               "--samples and --halfwidth both set n: with --halfwidth n is chosen per D0; cap "
               "it with --max-samples");
  return p;
}

//! The threshold target of --at-most / --at-least and its companions, or nullopt without either.
std::optional<ThresholdSpec> threshold_flags(const RunFlags& f) {
  const std::string* most = f.value("at-most");
  const std::string* least = f.value("at-least");
  if (!most && !least) return std::nullopt;
  const char* name = most ? "at-most" : "at-least";
  const std::string& text = most ? *most : *least;
  if (most && least)
    flag_error("at-least", *least,
               "--at-most and --at-least both given: a threshold target tests one claim");
  if (const std::string* h = f.value("halfwidth"))
    flag_error("halfwidth", *h,
               fmt::format("--halfwidth and --{} both given: a D0 stops either when its interval "
                           "is narrow enough or when it excludes P0; choose one",
                           name));
  if (f.given("samples"))
    flag_error("samples", *f.value("samples"),
               fmt::format("--samples and --{} both set n: with a threshold target n is chosen "
                           "per D0; cap it with --max-samples",
                           name));
  ThresholdSpec t;
  t.side = most ? ThresholdSide::at_most : ThresholdSide::at_least;
  t.p0 = parse_number_flag(name, text);
  if (const std::string* c = f.value("target-confidence"))
    t.confidence = parse_number_flag("target-confidence", *c);
  if (const std::string* n = f.value("max-samples"))
    t.max_samples = parse_integer_flag("max-samples", *n, 1, kMaxSamples);
  if (!(t.p0 > 0 && t.p0 < 1)) flag_error(name, text, "a threshold of P in (0, 1)");
  if (!(t.confidence > 0 && t.confidence < 1))
    flag_error("target-confidence", *f.value("target-confidence"), "a confidence in (0, 1)");
  return t;
}

//! How many samples point p wants after `done`, given its blocks so far (a sample policy).
using WantedSamples =
    std::function<std::int64_t(std::size_t, std::int64_t, const std::vector<BlockSums>&)>;

//! Samples each D0 block by block, in index order, until `wanted` closes it (a precision or a
//! threshold target): every open D0 takes the same block in a round, so the n each stops at
//! depends only on the seed and the experiment, never on --threads. `blocks` gets each D0's
//! block sums.
std::vector<Tally> simulate_in_blocks(const Experiment& e, const WantedSamples& wanted,
                                      const RunControl& control,
                                      std::vector<std::vector<BlockSums>>& blocks) {
  const std::size_t m = e.D0_mps2.size();
  std::vector<Tally> tallies(m, Tally(e.scenario.followers));
  blocks.assign(m, {});
  std::vector<bool> open(m, true);
  for (std::int64_t done = 0;;) {
    Experiment round = e;
    round.D0_mps2.clear();
    std::vector<std::size_t> which;
    std::int64_t want = done;
    for (std::size_t p = 0; p < m; ++p) {
      if (!open[p]) continue;
      const std::int64_t w = wanted(p, done, blocks[p]);
      if (w <= done) {
        open[p] = false;
        continue;
      }
      want = w;  // the same for every open D0: the end of the next block, capped alike
      which.push_back(p);
      round.D0_mps2.push_back(e.D0_mps2[p]);
    }
    if (which.empty()) break;
    const std::vector<Tally> part = simulate_range(round, done, want - done, control);
    for (std::size_t k = 0; k < which.size(); ++k) {
      tallies[which[k]].merge(part[k]);
      blocks[which[k]].emplace_back();
      blocks[which[k]].back().add(part[k]);
    }
    done = want;
  }
  return tallies;
}

//! simulate_in_blocks under a precision target, with each D0's final sequence in `points`.
std::vector<Tally> simulate_to_precision(const Experiment& e, const PrecisionSpec& target,
                                         const RunControl& control,
                                         std::vector<PrecisionPoint>& points,
                                         std::vector<std::vector<BlockSums>>& blocks) {
  const std::vector<Tally> tallies = simulate_in_blocks(
      e,
      [&](std::size_t p, std::int64_t done, const std::vector<BlockSums>& b) {
        return precision_samples_wanted(target, e, e.D0_mps2[p], done, b);
      },
      control, blocks);
  points.clear();
  for (std::size_t p = 0; p < e.D0_mps2.size(); ++p)
    points.push_back(precision_point(target, e, e.D0_mps2[p], blocks[p]));
  return tallies;
}

//! simulate_in_blocks under a threshold target, with each D0's verdict in `points`.
std::vector<Tally> simulate_to_threshold(const Experiment& e, const ThresholdSpec& target,
                                         const RunControl& control,
                                         std::vector<ThresholdPoint>& points,
                                         std::vector<std::vector<BlockSums>>& blocks) {
  const std::vector<Tally> tallies = simulate_in_blocks(
      e,
      [&](std::size_t, std::int64_t done, const std::vector<BlockSums>& b) {
        return threshold_samples_wanted(target, done, b);
      },
      control, blocks);
  points.clear();
  for (const std::vector<BlockSums>& b : blocks) points.push_back(threshold_point(target, b));
  return tallies;
}

//! Prints each D0's threshold verdict; returns the result file's "threshold".
nlohmann::json report_threshold(const Experiment& e, const ThresholdSpec& target,
                                const std::vector<ThresholdPoint>& points) {
  nlohmann::json out = threshold_to_json(target);
  out["points"] = nlohmann::json::array();
  std::int64_t used = 0;
  const char* claim = target.side == ThresholdSide::at_most ? "<=" : ">=";
  for (std::size_t p = 0; p < points.size(); ++p) {
    const ThresholdPoint& tp = points[p];
    used += tp.samples;
    std::cout << fmt::format(
        "# D0 = {:g}: n = {} ({}), P confidence sequence [{:.6g}, {:.6g}]: {} {:g}, so P {} {:g} "
        "is {}\n",
        e.D0_mps2[p], tp.samples, tp.stopped_by(), tp.cs.lo, tp.cs.hi,
        threshold_verdict_name(tp.verdict), target.p0, claim, target.p0,
        tp.met(target)                              ? "met"
        : tp.verdict == ThresholdVerdict::undecided ? "undecided"
                                                    : "not met");
    out["points"].push_back({{"D0", e.D0_mps2[p]},
                             {"n", tp.samples},
                             {"collided", tp.collided},
                             {"cs", {tp.cs.lo, tp.cs.hi}},
                             {"verdict", threshold_verdict_name(tp.verdict)},
                             {"met", tp.met(target)},
                             {"stopped_by", tp.stopped_by()}});
  }
  out["samples_used"] = used;
  std::cout << std::flush;
  spdlog::get(kLoggerName)
      ->info(
          "threshold target: {} samples in all over {} D0 value(s); each verdict is wrong with "
          "probability at most {:g}",
          used, points.size(), 1 - target.confidence);
  return out;
}

//! The run's table as text. `target`: n was chosen per D0 (the header says so and the cap, rather
//! than e.samples, which is only the cap; the rows' n follows), and P's interval is its confidence
//! sequence (blocks[j]: the block sums of D0 j), the one valid at that n.
std::string table_text(const Experiment& e, const std::vector<Tally>& tallies,
                       const std::optional<PrecisionSpec>& target,
                       const std::vector<std::vector<BlockSums>>& blocks) {
  struct Row {
    std::string D0, p, n, s, sc;
  };
  std::vector<Row> rows = {{"D0",
                            target
                                ? fmt::format("P [{:g}% conf. sequence]", 100 * target->confidence)
                                : "P [95% interval]",
                            "N +- se", "S +- se", "S|collision"}};
  for (std::size_t j = 0; j < tallies.size(); ++j) {
    const Metrics m = summarize(tallies[j]);
    const Interval p_interval =
        target ? metric_sequences(*target, e, e.D0_mps2[j], blocks.at(j)).p_collision
               : Interval{m.p_collision.lo, m.p_collision.hi};
    rows.push_back(
        {fmt::format("{:g}", e.D0_mps2[j]),
         fmt::format("{:.4f} [{:.4f}, {:.4f}]", m.p_collision.mean, p_interval.lo, p_interval.hi),
         fmt::format("{:.3f} +- {:.3f}", m.expected_collisions.mean, m.expected_collisions.se),
         fmt::format("{:.3f} +- {:.3f}", m.severity.mean, m.severity.se),
         m.colliding_samples > 0 ? fmt::format("{:.3f}", m.severity_given_collision.mean) : "-"});
  }
  std::size_t w[5] = {};
  for (const auto& r : rows) {
    w[0] = std::max(w[0], r.D0.size()), w[1] = std::max(w[1], r.p.size()),
    w[2] = std::max(w[2], r.n.size());
    w[3] = std::max(w[3], r.s.size()), w[4] = std::max(w[4], r.sc.size());
  }
  const Scenario& s = e.scenario;
  std::string out = fmt::format(
      "# coordination {}{}, followers {}, d = {} m, hw = {} s, v0 = {} m/s, n = {}, seed {}, "
      "semantics {}\n",
      coordination_name(s.coordination),
      s.coordination == Coordination::cacc ? fmt::format(" (r = {})", s.r) : "", s.followers, s.d_m,
      s.hw_s, s.v0_mps,
      target ? fmt::format("chosen per D0 (at most {}, see below)", target->max_samples)
             : std::to_string(e.samples),
      e.seed, semantics_name(s.options));
  for (const auto& r : rows)
    out += fmt::format("{:>{}}  {:<{}}  {:>{}}  {:>{}}  {:>{}}\n", r.D0, w[0], r.p, w[1], r.n, w[2],
                       r.s, w[3], r.sc, w[4]);
  return out;
}

//! A design search's flags: the field, the grid and which end, or nullopt without --search.
struct SearchFlags {
  const FieldSpec* field = nullptr;
  std::vector<double> grid;
  SearchWant want = SearchWant::smallest;
};

std::optional<SearchFlags> search_flags(const RunFlags& f, bool have_threshold) {
  const std::string* name = f.value("search");
  if (!name) {
    for (const char* k : {"search-values", "search-want"})
      if (const std::string* v = f.value(k))
        flag_error(k, *v, "it goes with --search FIELD (a design search); give --search");
    return std::nullopt;
  }
  SearchFlags s;
  s.field = find_field(*name);
  if (!s.field || s.field->kind != FieldKind::number)
    flag_error("search", *name, "a numeric field of the experiment (e.g. d, hw, ka, beacon_hz)");
  if (!have_threshold)
    flag_error("search", *name, "a search needs a threshold target: give --at-most or --at-least");
  const std::string* values = f.value("search-values");
  if (!values) flag_error("search", *name, "a search needs its grid: give --search-values");
  std::string item;
  for (std::size_t i = 0; i <= values->size(); ++i) {
    if (i == values->size() || (*values)[i] == ',') {
      s.grid.push_back(parse_number_flag("search-values", item));
      item.clear();
    } else {
      item += (*values)[i];
    }
  }
  for (std::size_t i = 1; i < s.grid.size(); ++i)
    if (!(s.grid[i - 1] < s.grid[i]))
      flag_error("search-values", *values, "strictly increasing values");
  if (const std::string* w = f.value("search-want"))
    s.want = static_cast<SearchWant>(parse_choice_flag("search-want", *w, {"smallest", "largest"}));
  return s;
}

//! Runs the search at every D0 of `e` (one D0 at a time, the same seed: common random numbers),
//! prints each answer with its bracket and probes, and returns the result file's "search" and
//! the probes' table.
nlohmann::json run_search(const Experiment& e, const SearchFlags& s, const ThresholdSpec& target,
                          const RunControl& control, CsvTable& probes_csv) {
  nlohmann::json out = {{"field", s.field->key},
                        {"grid", s.grid},
                        {"want", search_want_name(s.want)},
                        {"threshold", threshold_to_json(target)},
                        {"max_probes", search_max_probes(s.grid.size())},
                        {"probe_confidence", probe_target(target, s.grid.size()).confidence},
                        {"points", nlohmann::json::array()}};
  const char* claim = target.side == ThresholdSide::at_most ? "<=" : ">=";
  std::cout << fmt::format(
      "# search: the {} {} on [{}] with P {} {:g} at {:g}; at most {} probes per D0, each at "
      "confidence {:.6g} (alpha split evenly), on the same samples (seed {})\n",
      search_want_name(s.want), s.field->key, fmt::join(s.grid, ", "), claim, target.p0,
      target.confidence, search_max_probes(s.grid.size()),
      probe_target(target, s.grid.size()).confidence, e.seed);
  std::int64_t used = 0;
  for (const double D0 : e.D0_mps2) {
    const auto probe = [&](std::size_t i, const ThresholdSpec& t) {
      Experiment one = e;
      one.D0_mps2 = {D0};
      s.field->set(one, s.grid[i]);
      validate(one, fmt::format("--search {} = {:g}", s.field->key, s.grid[i]));
      std::vector<ThresholdPoint> points;
      std::vector<std::vector<BlockSums>> blocks;
      simulate_to_threshold(one, t, control, points, blocks);
      return points.at(0);
    };
    const SearchResult r = bisect_grid(s.grid, s.want, target, probe);
    const auto value = [&](const std::optional<std::size_t>& i) {
      return i ? nlohmann::json(s.grid[*i]) : nlohmann::json(nullptr);
    };
    const auto text = [&](const std::optional<std::size_t>& i) {
      return i ? fmt::format("{:g}", s.grid[*i]) : std::string("none");
    };
    std::cout << fmt::format("# D0 = {:g}: {} = {} (bracket: last failing {}, first passing {})\n",
                             D0, s.field->key, r.answer ? text(r.answer) : "none in the grid",
                             text(r.last_failing), text(r.first_passing));
    nlohmann::json probes = nlohmann::json::array();
    for (std::size_t k = 0; k < r.probes.size(); ++k) {
      const SearchProbe& p = r.probes[k];
      used += p.point.samples;
      std::cout << fmt::format("#   probe {}: {} = {:g}: {} at n = {}, sequence [{:.6g}, {:.6g}]\n",
                               k + 1, s.field->key, p.value,
                               threshold_verdict_name(p.point.verdict), p.point.samples,
                               p.point.cs.lo, p.point.cs.hi);
      probes.push_back({{"value", p.value},
                        {"verdict", threshold_verdict_name(p.point.verdict)},
                        {"met", p.met},
                        {"n", p.point.samples},
                        {"cs", {p.point.cs.lo, p.point.cs.hi}}});
      probes_csv.add_row({CsvTable::number(D0), std::to_string(k + 1), CsvTable::number(p.value),
                          threshold_verdict_name(p.point.verdict), p.met ? "true" : "false",
                          std::to_string(p.point.samples), CsvTable::number(p.point.cs.lo),
                          CsvTable::number(p.point.cs.hi),
                          r.answer ? CsvTable::number(s.grid[*r.answer]) : ""});
    }
    nlohmann::json contradictions = nlohmann::json::array();
    for (const auto& [i, j] : r.contradictions) {
      contradictions.push_back({r.probes[i].value, r.probes[j].value});
      spdlog::get(kLoggerName)
          ->warn(
              "search at D0 = {:g}: probes at {} = {:g} and {:g} contradict the monotone claim "
              "(sequences [{:.6g}, {:.6g}] and [{:.6g}, {:.6g}]): the answer assumes it",
              D0, s.field->key, r.probes[i].value, r.probes[j].value, r.probes[i].point.cs.lo,
              r.probes[i].point.cs.hi, r.probes[j].point.cs.lo, r.probes[j].point.cs.hi);
    }
    out["points"].push_back({{"D0", D0},
                             {"answer", value(r.answer)},
                             {"last_failing", value(r.last_failing)},
                             {"first_passing", value(r.first_passing)},
                             {"probes", probes},
                             {"contradictions", contradictions}});
  }
  out["samples_used"] = used;
  spdlog::get(kLoggerName)
      ->info(
          "search: {} samples in all over {} D0 value(s); with probability at least {:g} no "
          "probe's verdict is wrong",
          used, e.D0_mps2.size(), target.confidence);
  return out;
}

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
  const std::optional<SearchFlags> search = search_flags(f, threshold.has_value());
  validate_with_origins(e, where, config_text, origins, pmf_text);
  if ((target || threshold) && e.scenario.sampling.importance())
    throw FieldError("sampling.method", kCommandLine,
                     "--halfwidth, --at-most and --at-least stop on crude Monte Carlo's confidence "
                     "sequences, which do not hold for importance-weighted samples: give --samples "
                     "with --sampling importance (docs/SWEEPS.md, \"Target precision\")");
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
    CsvTable probes(
        {"D0", "probe", search->field->key, "verdict", "met", "n", "cs_lo", "cs_hi", "answer"});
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
  std::vector<PrecisionPoint> points;
  std::vector<ThresholdPoint> threshold_points;
  std::vector<std::vector<BlockSums>> blocks;
  const std::vector<Tally> tallies =
      target      ? simulate_to_precision(e, *target, control, points, blocks)
      : threshold ? simulate_to_threshold(e, *threshold, control, threshold_points, blocks)
                  : simulate(e, control);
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
  if (target) {
    precision = precision_to_json(*target);
    precision["points"] = nlohmann::json::array();
    std::int64_t used = 0;
    for (std::size_t p = 0; p < points.size(); ++p) {
      const PrecisionPoint& pp = points[p];
      used += pp.samples;
      std::cout << fmt::format(
          "# D0 = {:g}: n = {} ({}), {} confidence sequence [{:.6g}, {:.6g}] (half-width "
          "{:.3g}), fixed-n interval [{:.6g}, {:.6g}]\n",
          e.D0_mps2[p], pp.samples, pp.stopped_by(), precision_metric_name(target->metric),
          pp.cs.lo, pp.cs.hi, pp.cs.halfwidth(), pp.fixed.lo, pp.fixed.hi);
      precision["points"].push_back({{"D0", e.D0_mps2[p]},
                                     {"n_used", pp.samples},
                                     {"cs", {pp.cs.lo, pp.cs.hi}},
                                     {"cs_halfwidth", pp.cs.halfwidth()},
                                     {"fixed", {pp.fixed.lo, pp.fixed.hi}},
                                     {"stopped_by", pp.stopped_by()},
                                     {"sequences", metric_sequences_json(metric_sequences(
                                                       *target, e, e.D0_mps2[p], blocks[p]))}});
    }
    precision["samples_used"] = used;
    std::cout << std::flush;
    log->info("precision target: {} samples in all over {} D0 value(s)", used, points.size());
  }
  nlohmann::json threshold_json = nullptr;
  if (threshold) threshold_json = report_threshold(e, *threshold, threshold_points);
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

RegisterCommand reg{"run", 10, [](CLI::App& app) -> std::function<int()> {
                      auto* cmd = app.add_subcommand(
                          "run", "simulate one experiment over a list of D0 values");
                      cmd->footer(
                          "Every field is a JSON key of --config and a flag (run --list-fields); "
                          "numbers are decimal in JSON syntax, lists one comma-separated value, "
                          "and a flag may be given once. Exit status: 0 done, 2 bad input "
                          "(nothing written), 130/143 interrupted.");
                      auto flags = std::make_shared<RunFlags>();
                      add_flags(cmd, *flags);
                      return [flags] { return run(*flags); };
                    }};

}  // namespace

}  // namespace platoon::cli
