#pragma once
//! Running the scripts a results folder is finished with (figures, page), for `platoon sweep` and
//! `platoon merge`.

#include <filesystem>
#include <string>
#include <vector>

namespace platoon::cli {

//! The interpreter with Debian's matplotlib (never the python3 first on PATH).
inline constexpr const char* kFigurePython = "/usr/bin/python3";

//! Runs `script` (e.g. "scripts/draw_sweep.py") on results/<sweep>/ with `args` after the folder,
//! the script found beside the binary first (find_source_file); `what` names its output in the
//! log, `written` (relative to sweep_dir) where it is. A script that lacks matplotlib
//! (kScriptLacksMatplotlib) is a warning. 0 when done or skipped with a warning (no script, no
//! interpreter), 1 when the script failed; throws Cancelled when interrupted meanwhile (the script
//! and its workers are stopped, not waited for).
int run_sweep_script(const std::filesystem::path& sweep_file,
                     const std::filesystem::path& sweep_dir, const char* script, const char* what,
                     const std::filesystem::path& written,
                     const std::vector<std::string>& args = {});

}  // namespace platoon::cli
