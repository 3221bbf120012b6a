#pragma once
//! Drawing a sweep's figures with scripts/plot_figures.py, for `platoon sweep` and `platoon merge`.

#include <filesystem>

namespace platoon::cli {

//! The interpreter with Debian's matplotlib (never the python3 first on PATH).
inline constexpr const char* kFigurePython = "/usr/bin/python3";

//! Runs `script` (e.g. "scripts/plot_figures.py") on results/<sweep>/, the script found beside the
//! binary first (find_source_file); `what` names its output in the log, `written` (relative to
//! sweep_dir) where it is. A script that lacks matplotlib (kScriptLacksMatplotlib) is a warning.
//! 0 when done or skipped with a warning (no script, no interpreter), 1 when the script failed;
//! throws Cancelled when interrupted meanwhile (the script is stopped, not waited for).
int run_sweep_script(const std::filesystem::path& sweep_file,
                     const std::filesystem::path& sweep_dir, const char* script, const char* what,
                     const std::filesystem::path& written);

//! Runs the figure script on results/<sweep>/ (found beside the binary first); 0 when
//! done or skipped with a warning (no script, no interpreter), 1 when the script failed; throws
//! Cancelled when interrupted meanwhile (the script is stopped, not waited for).
int draw_sweep_figures(const std::filesystem::path& sweep_file,
                       const std::filesystem::path& sweep_dir);

}  // namespace platoon::cli
