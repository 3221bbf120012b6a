#include "cli/sweep_page.h"

#include "cli/sweep_figures.h"
#include "io/atomic_file.h"

namespace platoon::cli {

void write_sweep_copy(const std::filesystem::path& sweep_dir, const std::string& text) {
  write_file_atomically((sweep_dir / kSweepCopyFile).string(), text);
}

int finish_sweep_folder(const std::filesystem::path& sweep_file,
                        const std::filesystem::path& sweep_dir, bool figures) {
  if (!figures)
    return run_sweep_script(sweep_file, sweep_dir, "scripts/draw_sweep.py", "page", "index.html",
                            {"--no-figures"});
  return run_sweep_script(sweep_file, sweep_dir, "scripts/draw_sweep.py", "figures and page",
                          "index.html");
}

}  // namespace platoon::cli
