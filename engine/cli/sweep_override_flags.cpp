#include "cli/sweep_override_flags.h"

#include <fmt/format.h>

#include <CLI/CLI.hpp>

#include "cli/flag_parse.h"
#include "model/validate.h"
#include "sweep/plan/sweep_plan.h"
#include "sweep/spec/json_path.h"

namespace platoon::cli {

OverrideFlags add_override_flags(CLI::App* cmd) {
  OverrideFlags f;
  f.seed = cmd->add_option("--seed",
                           "the sweep's seed (the file's \"seed\" replaced: new job ids, as if "
                           "the file said it)");
  f.seed->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  f.set = cmd->add_option(
      "--set",
      "key=value: a field of the base experiment (d=4, pmf.sigma=1, comms.loss=bernoulli), "
      "samples, or a target's key (threshold.p0=0.01), as if the file said it; repeatable");
  f.set->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  return f;
}

std::vector<SweepOverride> read_override_flags(const OverrideFlags& f) {
  std::vector<SweepOverride> out;
  if (const std::string* seed = single_flag_value(f.seed, "seed"))
    out.push_back(seed_override(*seed));
  if (f.set)
    for (const std::string& s : f.set->results()) out.push_back(parse_set_override(s));
  return out;
}

namespace {

//! Rethrows `e` pointed at the override that set its field, when one did (the last one wins).
[[noreturn]] void rethrow_at_override(const FieldError& e,
                                      const std::vector<SweepOverride>& overrides) {
  for (auto o = overrides.rbegin(); o != overrides.rend(); ++o)
    for (const std::string& path : {o->key, "base." + o->key})
      if (paths_overlap(e.field(), path))
        throw FieldError(e.field(), fmt::format("command line ({})", o->origin), e.detail());
  throw e;
}

}  // namespace

SweepSpec read_sweep(const std::string& text, const nlohmann::json& j,
                     const std::vector<SweepOverride>& overrides, const std::string& where) {
  if (overrides.empty()) return sweep_from_text(text, where);
  const nlohmann::json changed = apply_sweep_overrides(j, overrides, where);
  try {
    return sweep_from_json(changed, where);
  } catch (const FieldError& e) {
    rethrow_at_override(e, overrides);
  }
}

SweepPlan plan_overridden(const SweepSpec& spec, const std::vector<SweepOverride>& overrides,
                          const std::atomic<bool>* cancel) {
  try {
    return plan_sweep(spec, cancel);
  } catch (const FieldError& e) {
    if (overrides.empty()) throw;
    rethrow_at_override(e, overrides);
  }
}

std::vector<std::string> override_origins(const std::vector<SweepOverride>& overrides) {
  std::vector<std::string> out;
  for (const SweepOverride& o : overrides) out.push_back(o.origin);
  return out;
}

}  // namespace platoon::cli
