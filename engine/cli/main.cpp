//! `platoon`: Monte Carlo safety of CACC / CACC+ platoons in emergency braking.
//! Each subcommand lives in its own <name>_command.cpp and registers itself (command_registry.h).

#include <algorithm>
#include <exception>
#include <iostream>

#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include "cli/command_registry.h"
#include "cli/interrupt.h"
#include "cli/logging.h"
#include "core/version.h"
#include "kernel/simulate.h"
#include "model/validation_error.h"

namespace platoon::cli {

std::vector<CommandEntry>& command_registry() {
  static std::vector<CommandEntry> registry;
  return registry;
}

}  // namespace platoon::cli

int main(int argc, char** argv) {
  using namespace platoon;
  CLI::App app{"platoon: Monte Carlo safety of CACC / CACC+ platoons in emergency braking"};
  app.require_subcommand(1);
  app.set_version_flag("--version", fmt::format("platoon {} (git {}, {}, kernel {})", tool_version(),
                                                git_commit(), compiler_id(), kernel_isa()));
  std::string log_level = "info";
  app.add_option("--log-level", log_level, "trace, debug, info, warn, error, critical or off")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error", "critical", "off"}));

  auto& registry = cli::command_registry();
  std::sort(registry.begin(), registry.end(),
            [](const auto& a, const auto& b) { return a.order < b.order; });
  std::function<int()> action;
  std::vector<std::function<int()>> actions;
  for (auto& entry : registry) actions.push_back(entry.factory(app));

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : 2;  // usage errors exit 2, like the validation errors
  }
  cli::setup_logging(log_level);
  cli::install_interrupt_handlers();
  for (std::size_t i = 0; i < registry.size(); ++i)
    if (app.got_subcommand(registry[i].name)) action = actions[i];
  try {
    return action();
  } catch (const ValidationError& e) {
    spdlog::get(cli::kLoggerName)->error("{}", e.what());
    return 2;
  } catch (const Cancelled&) {
    spdlog::get(cli::kLoggerName)->warn("interrupted: stopped cleanly");
    return cli::interrupted_exit_status();
  } catch (const std::exception& e) {
    spdlog::get(cli::kLoggerName)->error("{}", e.what());
    return 1;
  }
}
