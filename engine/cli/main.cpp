//! `platoon`: Monte Carlo safety of CACC / CACC+ platoons in emergency braking.
//! Each subcommand lives in its own <name>_command.cpp and registers itself (command_registry.h);
//! the command line is parsed by command_line.h, which the Python package uses too.

#include <spdlog/spdlog.h>

#include <exception>
#include <iostream>
#include <new>

#include "cli/command_line.h"
#include "cli/interrupt.h"
#include "cli/logging.h"
#include "kernel/simulate.h"
#include "model/validation_error.h"
#include "sweep/mpi/mpi_launch.h"

int main(int argc, char** argv) {
  using namespace platoon;
  const std::vector<std::string> args(argv + (argc > 0 ? 1 : 0), argv + argc);
  cli::ParsedCommand command =
      cli::parse_command_line(args, argc > 0 ? std::string(argv[0]) : std::string("platoon"));
  if (command.early_status >= 0) {
    (command.early_status == 0 ? std::cout : std::cerr) << command.early_text << std::flush;
    return command.early_status;
  }
  cli::setup_logging(command.log_level);
  cli::install_interrupt_handlers();
  try {
    return command.action();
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
            command.subcommand.empty() ? "?" : command.subcommand);
    return 1;
  } catch (const std::exception& e) {
    spdlog::get(cli::kLoggerName)->error("{}", e.what());
    return 1;
  }
}
