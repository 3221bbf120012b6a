//! `platoon`: Monte Carlo safety of CACC / CACC+ platoons in emergency braking.
//! Each subcommand lives in its own <name>_command.cpp and registers itself (command_registry.h).

#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <exception>
#include <iostream>
#include <new>

#include "cli/command_registry.h"
#include "cli/interrupt.h"
#include "cli/logging.h"
#include "core/version.h"
#include "io/json_fields.h"
#include "kernel/simulate.h"
#include "model/validation_error.h"
#include "sweep/mpi/mpi_launch.h"

namespace platoon::cli {

std::vector<CommandEntry>& command_registry() {
  static std::vector<CommandEntry> registry;
  return registry;
}

}  // namespace platoon::cli

namespace {

//! The subcommand given, for messages.
std::string subcommand_name(const CLI::App& app) {
  for (const CLI::App* sub : app.get_subcommands()) return sub->get_name();
  return "?";
}

}  // namespace

int main(int argc, char** argv) {
  using namespace platoon;
  CLI::App app{"platoon: Monte Carlo safety of CACC / CACC+ platoons in emergency braking"};
  app.require_subcommand(1);
  app.set_version_flag(
      "--version", fmt::format("platoon {} (git {}, {}, kernel {})", tool_version(), git_commit(),
                               compiler_id(), kernel_isa()));
  std::string log_level = "info";
  app.add_option("--log-level", log_level, "trace, debug, info, warn, error, critical or off")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error", "critical", "off"}));

  auto& registry = cli::command_registry();
  std::sort(registry.begin(), registry.end(),
            [](const auto& a, const auto& b) { return a.order < b.order; });
  std::function<int()> action;
  std::vector<std::function<int()>> actions;
  for (auto& entry : registry) actions.push_back(entry.factory(app));

  // The first word that is not a global option must be a subcommand: name it when it is not one
  // (CLI11 would only say that a subcommand is required).
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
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
    std::cerr << fmt::format(
        "platoon: unknown subcommand \"{}\" (did you mean \"{}\"?); the "
        "subcommands are {}; see platoon --help\n",
        text_excerpt(a), nearest_key(a, names), list);
    return 2;
  }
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
    // Under mpirun every rank reads the same input and finds the same error: rank 0 says it and
    // gives the launcher the status. The others end quietly with 0: one that ended with 2 first
    // made mpirun stop rank 0 before it had said why (seen under load: the error printed 0 times).
    if (is_secondary_mpi_rank()) return 0;
    spdlog::get(cli::kLoggerName)->error("{}", e.what());
    return 2;
  } catch (const Cancelled&) {
    spdlog::get(cli::kLoggerName)->warn("interrupted: stopped cleanly");
    return cli::interrupted_exit_status();
  } catch (const std::bad_alloc&) {
    // A bare "std::bad_alloc" says nothing (issue 21): say what ran out, and what to lower.
    spdlog::get(cli::kLoggerName)
        ->error(
            "out of memory: `platoon {}` needed more memory than this process may use (the "
            "machine's RAM, or a limit such as ulimit -v); lower followers, threads, or the "
            "number of jobs, D0 values or samples",
            subcommand_name(app));
    return 1;
  } catch (const std::exception& e) {
    spdlog::get(cli::kLoggerName)->error("{}", e.what());
    return 1;
  }
}
