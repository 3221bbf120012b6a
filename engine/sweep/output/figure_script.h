#pragma once
//! Runs scripts/plot_figures.py on a sweep's results folder (matplotlib from Debian, through
//! /usr/bin/python3), as `make figures SWEEP=...` does, and stops it promptly when asked to.

#include <atomic>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace platoon {

//! The folder of the running binary (/proc/self/exe, links resolved); empty when unknown.
std::filesystem::path executable_dir();

//! The folder of the shared object this code runs in when that is not the binary (the Python
//! package's module: <prefix>/lib/python3.X/dist-packages/platoon/); empty in the binary.
std::filesystem::path module_dir();

//! The folders that may hold platoon's scripts/, in the order they are searched:
//! $PLATOON_SOURCE_DIR when set (an override); beside the binary, <bin>/../share/platoon (the
//! installed layout: bin/platoon, share/platoon/scripts/) and <build>/share/platoon (the build
//! tree, a link to the checkout's scripts/); in the Python package, <folder>/share/platoon for
//! each of the five folders above the module (the prefix's, the build tree's); then upwards from
//! `start` (the sweep file: a checkout); then the working folder.
std::vector<std::filesystem::path> script_roots(const std::filesystem::path& start);

//! A file shipped with platoon ("scripts/plot_figures.py"), under the first of script_roots(start)
//! that holds it.
std::optional<std::filesystem::path> find_source_file(const std::filesystem::path& start,
                                                      const std::filesystem::path& relative);

//! Exit status of a figure script that cannot import matplotlib (it draws nothing; the sweep
//! warns and goes on).
inline constexpr int kScriptLacksMatplotlib = 3;

//! Exit status of run_program when it was stopped by `cancel`.
inline constexpr int kProgramCancelled = -2;

//! Runs argv (no shell, argv[0] a path) in a process group of its own and waits; returns its exit
//! status (127 when it could not be started, 128 + signal when a signal ended it). When `cancel`
//! is set meanwhile, the group is sent SIGTERM (SIGKILL after a second, and once the child has
//! ended) and the child reaped, and kProgramCancelled is returned: an interrupted sweep does not
//! wait for its plots, nor leave their workers running.
int run_program(const std::vector<std::string>& argv, const std::atomic<bool>* cancel = nullptr);

}  // namespace platoon
