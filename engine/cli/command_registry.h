#pragma once
//! Subcommands register themselves here (one file per subcommand), so main.cpp never changes.

#include <functional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

namespace platoon::cli {

//! Adds a subcommand to the app; returns the action to run when it is chosen (its exit status).
using CommandFactory = std::function<std::function<int()>(CLI::App& app)>;

struct CommandEntry {
  std::string name;
  int order;  //!< position in --help
  CommandFactory factory;
};

std::vector<CommandEntry>& command_registry();

//! Put one of these at namespace scope in a subcommand's file.
struct RegisterCommand {
  RegisterCommand(std::string name, int order, CommandFactory factory) {
    command_registry().push_back({std::move(name), order, std::move(factory)});
  }
};

}  // namespace platoon::cli
