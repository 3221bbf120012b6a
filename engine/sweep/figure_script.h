#pragma once
//! Runs scripts/plot_figures.py on a sweep's results folder (matplotlib from Debian, through
//! /usr/bin/python3), as `make figures SWEEP=...` does.

#include <filesystem>
#include <optional>
#include <string>

namespace platoon {

//! A file of the repository: searched upwards from `start` (the sweep file), then under
//! $PLATOON_SOURCE_DIR, then under the working folder.
std::optional<std::filesystem::path> find_source_file(const std::filesystem::path& start,
                                                      const std::filesystem::path& relative);

//! Runs `python script sweep_dir` (no shell) and waits; returns its exit status (127 when it
//! could not be started, 128 + signal when a signal ended it).
int run_figure_script(const std::string& python, const std::filesystem::path& script,
                      const std::filesystem::path& sweep_dir);

}  // namespace platoon
