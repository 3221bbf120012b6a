#include "cli/command_line.h"

#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <sstream>

#include "cli/command_registry.h"
#include "core/version.h"
#include "io/json_fields.h"
#include "kernel/simulate.h"

namespace platoon::cli {

std::vector<CommandEntry>& command_registry() {
  static std::vector<CommandEntry> registry;
  return registry;
}

ParsedCommand::ParsedCommand() = default;
ParsedCommand::ParsedCommand(ParsedCommand&&) noexcept = default;
ParsedCommand& ParsedCommand::operator=(ParsedCommand&&) noexcept = default;
ParsedCommand::~ParsedCommand() = default;

ParsedCommand parse_command_line(const std::vector<std::string>& args, const std::string& program) {
  ParsedCommand out;
  out.app = std::make_unique<CLI::App>(
      "platoon: Monte Carlo safety of CACC / CACC+ platoons in emergency braking", program);
  CLI::App& app = *out.app;
  app.require_subcommand(1);
  app.set_version_flag(
      "--version", fmt::format("platoon {} (git {}, {}, kernel {})", tool_version(), git_commit(),
                               compiler_id(), kernel_isa()));
  app.add_option("--log-level", out.log_level, "trace, debug, info, warn, error, critical or off")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error", "critical", "off"}));

  auto& registry = command_registry();
  std::stable_sort(registry.begin(), registry.end(),
                   [](const auto& a, const auto& b) { return a.order < b.order; });
  std::vector<std::function<int()>> actions;
  for (auto& entry : registry) actions.push_back(entry.factory(app));

  // The first word that is not a global option must be a subcommand: name it when it is not one
  // (CLI11 would only say that a subcommand is required).
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a == "--log-level") {
      ++i;
      continue;
    }
    if (a.rfind("-", 0) == 0) continue;
    std::vector<std::string> names;
    for (const auto& entry : registry) names.push_back(entry.name);
    if (std::find(names.begin(), names.end(), a) != names.end()) break;
    std::string list;
    for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
    out.early_status = 2;
    out.early_text = fmt::format(
        "platoon: unknown subcommand \"{}\" (did you mean \"{}\"?); the subcommands are {}; see "
        "platoon --help\n",
        text_excerpt(a), nearest_key(a, names), list);
    return out;
  }
  // CLI11 takes the arguments in reverse order, without the program's name.
  std::vector<std::string> reversed(args.rbegin(), args.rend());
  try {
    app.parse(reversed);
  } catch (const CLI::ParseError& e) {
    std::ostringstream text, err;
    const int rc = app.exit(e, text, err);
    out.early_status = rc == 0 ? 0 : 2;  // usage errors exit 2, like the validation errors
    out.early_text = rc == 0 ? text.str() : err.str() + text.str();
    return out;
  }
  for (std::size_t i = 0; i < registry.size(); ++i)
    if (app.got_subcommand(registry[i].name)) {
      out.action = actions[i];
      out.subcommand = registry[i].name;
    }
  return out;
}

std::vector<std::string> subcommand_flags(const std::string& subcommand) {
  CLI::App app;
  std::vector<std::string> out;
  for (auto& entry : command_registry()) {
    if (entry.name != subcommand) continue;
    entry.factory(app);
    for (const CLI::Option* o : app.get_subcommand(subcommand)->get_options())
      for (const auto& n : o->get_lnames())
        if (n != "help") out.push_back(n);
  }
  return out;
}

}  // namespace platoon::cli
