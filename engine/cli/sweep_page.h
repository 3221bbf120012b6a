#pragma once
//! A sweep folder's index.html, written by scripts/write_page.py (no matplotlib needed) when a
//! sweep, a merge or a stability sweep finishes: its figures, the table's first rows with units,
//! the contrasts with their verdicts, the provenance. Static: no network, no scripts, relative
//! links only.

#include <filesystem>

namespace platoon::cli {

//! Runs scripts/write_page.py on `sweep_dir` (found as the figure scripts are); 0 when written or
//! skipped with a warning (no script, no interpreter), 1 when the script failed; throws Cancelled
//! when interrupted meanwhile.
int write_sweep_page(const std::filesystem::path& sweep_file,
                     const std::filesystem::path& sweep_dir);

}  // namespace platoon::cli
