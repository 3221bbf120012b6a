#pragma once
//! A results folder finished by scripts/draw_sweep.py, in one Python process: the figures of
//! every kind of sweep (drawn by a pool of processes, one figure a task), figures/manifest.json
//! (what this run drew; the last run's figures it did not draw again removed) and the folder's
//! index.html (write_page.py: no matplotlib needed; a static page, no network, no scripts,
//! relative links only), which says what happened to the figures. Run when a sweep, a merge or a
//! stability sweep finishes.

#include <filesystem>
#include <string>

namespace platoon::cli {

//! The name under which a results folder keeps the sweep file it was made from.
inline constexpr const char* kSweepCopyFile = "sweep.json";

//! Writes `text` (the sweep file, or the sweep as --seed / --set changed it) to
//! <sweep_dir>/sweep.json, atomically: the page links it, so that a reader needs no other file.
void write_sweep_copy(const std::filesystem::path& sweep_dir, const std::string& text);

//! Runs scripts/draw_sweep.py on `sweep_dir` (found beside the binary first, find_source_file);
//! without `figures` (--no-figures) only the page is written, and it says why there are none. 0
//! when written or skipped with a warning (no script, no interpreter, no matplotlib: the page is
//! still written), 1 when the script failed; throws Cancelled when interrupted meanwhile.
int finish_sweep_folder(const std::filesystem::path& sweep_file,
                        const std::filesystem::path& sweep_dir, bool figures);

}  // namespace platoon::cli
