#pragma once
//! Drawing a sweep's paired contrasts with scripts/plot_contrasts.py, for `platoon sweep` and
//! `platoon merge`, the way sweep_figures.h runs scripts/plot_figures.py.

#include <filesystem>

namespace platoon::cli {

//! Runs scripts/plot_contrasts.py on results/<sweep>/ when it holds contrasts.csv (found from the
//! sweep file's repository); 0 when done or skipped with a warning (no script, no interpreter, no
//! contrasts), 1 when the script failed; throws Cancelled when interrupted meanwhile.
int draw_contrast_figures(const std::filesystem::path& sweep_file,
                          const std::filesystem::path& sweep_dir);

}  // namespace platoon::cli
