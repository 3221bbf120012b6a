#include "cli/run_flags.h"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <string>

#include "cli/flag_parse.h"
#include "cli/output_files.h"
#include "io/field_registry.h"
#include "io/json_fields.h"

namespace platoon::cli {

namespace {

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

}  // namespace

const std::string* RunFlags::value(const std::string& name) const {
  const std::string* own = single_flag_value(opt.at(name), name);
  if (const auto it = overrides.find(name); own && it != overrides.end()) return &it->second;
  return own;
}

bool RunFlags::given(const std::string& name) const {
  return opt.at(name)->count() > 0;
}

void add_run_flags(CLI::App* cmd, RunFlags& f) {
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
  o["relative-halfwidth"] = add_value(
      cmd, "--relative-halfwidth",
      "target precision relative to the estimate: as --halfwidth, until the half-width is at "
      "most this fraction of the metric's estimate (0.1: +-10%); works with --sampling "
      "importance (P only)");
  o["precision-metric"] = add_value(
      cmd, "--precision-metric",
      "the metric --halfwidth narrows: p_collision | expected_collisions | severity (p_collision)");
  o["at-most"] = add_value(
      cmd, "--at-most",
      "threshold target: is P <= P0? sample each D0 in blocks of 500 until the anytime-valid "
      "confidence sequence of P excludes P0 (or --max-samples), and say below / above / "
      "undecided; replaces --samples");
  o["at-least"] = add_value(cmd, "--at-least", "threshold target: is P >= P0? (as --at-most)");
  o["zone"] = add_value(
      cmd, "--zone",
      "indifference zone of --at-most / --at-least: a D0 (or search probe) whose sequence lies "
      "inside [P0 - ZONE, P0 + ZONE] stops there, within the zone; in [0, min(P0, 1 - P0)) (0)");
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
    if (const FieldSpelling* sp = find_spelling_of(field.key)) {
      const std::string help = "the same as " + name + " (another spelling)";
      o[sp->flag] = field.kind == FieldKind::boolean ? add_switch(cmd, "--" + sp->flag, help)
                                                     : add_value(cmd, "--" + sp->flag, help);
      o[sp->flag]->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
    }
  }
  for (const char* name : {"config", "out", "threads", "pmf", "halfwidth", "relative-halfwidth",
                           "precision-metric", "max-samples", "target-confidence", "at-most",
                           "at-least", "zone", "search", "search-values", "search-want"})
    o[name]->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  cmd->allow_extras();  // reject_extras names what is left over
}

}  // namespace platoon::cli
