#include "cli/contrast_figures.h"

#include "cli/sweep_figures.h"

namespace platoon::cli {

namespace fs = std::filesystem;

int draw_contrast_figures(const fs::path& sweep_file, const fs::path& sweep_dir) {
  std::error_code ec;
  if (!fs::is_regular_file(sweep_dir / "contrasts.csv", ec)) return 0;
  return run_sweep_script(sweep_file, sweep_dir, "scripts/plot_contrasts.py", "contrast figures",
                          "figures");
}

}  // namespace platoon::cli
