#include "cli/sweep_page.h"

#include "cli/sweep_figures.h"

namespace platoon::cli {

int write_sweep_page(const std::filesystem::path& sweep_file,
                     const std::filesystem::path& sweep_dir) {
  return run_sweep_script(sweep_file, sweep_dir, "scripts/write_page.py", "page", "index.html");
}

}  // namespace platoon::cli
