#pragma once
//! A `platoon` command line parsed into the action of its subcommand: what main() runs, and what
//! the Python package (engine/python/) runs in its own process, through the same code.

#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace CLI {
class App;
}  // namespace CLI

namespace platoon::cli {

//! A parsed command line. Either `action` is set (run it: it returns the exit status and throws
//! what main() turns into one), or the line asked for text and an exit status only (`--help`,
//! `--version`, a usage error): `early_status` >= 0 and the text in `early_text`.
struct ParsedCommand {
  ParsedCommand();
  ParsedCommand(ParsedCommand&&) noexcept;
  ParsedCommand& operator=(ParsedCommand&&) noexcept;
  ~ParsedCommand();

  std::unique_ptr<CLI::App> app;  //!< owns the flags the action reads
  std::function<int()> action;
  std::string subcommand;  //!< the subcommand chosen ("run", "sweep", ...), for messages
  std::string log_level = "info";
  int early_status = -1;
  std::string early_text;  //!< for stdout when early_status is 0, else for stderr
};

//! Parses `args` (without the program name) as `platoon` does: the global options, one
//! registered subcommand (an unknown one is named, with the nearest suggested) and its flags.
//! Usage errors give early_status 2 (help text or the CLI11 message in early_text). `program`
//! names the command in --help (main passes argv[0]).
ParsedCommand parse_command_line(const std::vector<std::string>& args,
                                 const std::string& program = "platoon");

//! The long flags of a registered subcommand, without their dashes ("D0", "pmf-sigma", "out"),
//! in the order of its --help; empty for a name that is not a subcommand.
std::vector<std::string> subcommand_flags(const std::string& subcommand);

}  // namespace platoon::cli
