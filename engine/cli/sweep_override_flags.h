#pragma once
//! `--seed N` and `--set key=value` of `platoon sweep` and `platoon merge` (issue 35): the sweep
//! file changed on the command line (sweep/spec/sweep_overrides.h), read as a file saying so would
//! be. A merge takes the same flags as the shards it merges, so that it plans the same jobs.

#include <atomic>
#include <string>
#include <vector>

#include "sweep/plan/sweep_plan.h"
#include "sweep/spec/sweep_overrides.h"
#include "sweep/spec/sweep_spec.h"

namespace CLI {
class App;
class Option;
}  // namespace CLI

namespace platoon::cli {

struct OverrideFlags {
  CLI::Option* seed = nullptr;  //!< --seed N (one value)
  CLI::Option* set = nullptr;   //!< --set key=value, any number of times
};

//! Declares --seed and --set on `cmd`.
OverrideFlags add_override_flags(CLI::App* cmd);

//! The overrides given, in order (--seed first); bad syntax is refused, naming the flag.
std::vector<SweepOverride> read_override_flags(const OverrideFlags& f);

//! The sweep read from its text (`j` its JSON), with the overrides applied: errors point at the
//! file's lines without overrides, name the field with them.
SweepSpec read_sweep(const std::string& text, const nlohmann::json& j,
                     const std::vector<SweepOverride>& overrides, const std::string& where);

//! plan_sweep(spec, cancel), an error in a value an override set pointed at the override.
SweepPlan plan_overridden(const SweepSpec& spec, const std::vector<SweepOverride>& overrides,
                          const std::atomic<bool>* cancel);

//! "--seed 7 --set d=3": what the command line changed, for the summary and the page.
std::vector<std::string> override_origins(const std::vector<SweepOverride>& overrides);

}  // namespace platoon::cli
