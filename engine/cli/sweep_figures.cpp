#include "cli/sweep_figures.h"

#include <spdlog/spdlog.h>

#include "cli/interrupt.h"
#include "cli/logging.h"
#include "kernel/simulate.h"
#include "sweep/figure_script.h"

namespace platoon::cli {

namespace fs = std::filesystem;

int draw_sweep_figures(const fs::path& sweep_file, const fs::path& sweep_dir) {
  auto log = spdlog::get(kLoggerName);
  const auto script = find_source_file(sweep_file, "scripts/plot_figures.py");
  if (!script) {
    log->warn("scripts/plot_figures.py not found (set PLATOON_SOURCE_DIR): no figures drawn");
    return 0;
  }
  if (!fs::exists(kFigurePython)) {
    log->warn("{} not found: no figures drawn (install python3-matplotlib)", kFigurePython);
    return 0;
  }
  // On SIGINT/SIGTERM the script is stopped at once (not waited for) and the sweep ends
  // interrupted; its data files are written already.
  const int rc = run_figure_script(kFigurePython, *script, sweep_dir, &interrupt_flag());
  if (rc == kProgramCancelled || interrupt_flag().load()) throw Cancelled();
  if (rc != 0) {
    log->error("{} {} {} failed with exit status {}", kFigurePython, script->string(),
               sweep_dir.string(), rc);
    return 1;
  }
  log->info("figures in {}", (sweep_dir / "figures").string());
  return 0;
}

}  // namespace platoon::cli
