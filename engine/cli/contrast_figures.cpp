#include "cli/contrast_figures.h"

#include <spdlog/spdlog.h>

#include "cli/interrupt.h"
#include "cli/logging.h"
#include "cli/sweep_figures.h"
#include "kernel/simulate.h"
#include "sweep/figure_script.h"

namespace platoon::cli {

namespace fs = std::filesystem;

int draw_contrast_figures(const fs::path& sweep_file, const fs::path& sweep_dir) {
  auto log = spdlog::get(kLoggerName);
  std::error_code ec;
  if (!fs::is_regular_file(sweep_dir / "contrasts.csv", ec)) return 0;
  const auto script = find_source_file(sweep_file, "scripts/plot_contrasts.py");
  if (!script) {
    log->warn("scripts/plot_contrasts.py not found (set PLATOON_SOURCE_DIR): no contrast figures");
    return 0;
  }
  if (!fs::exists(kFigurePython)) {
    log->warn("{} not found: no contrast figures drawn (install python3-matplotlib)",
              kFigurePython);
    return 0;
  }
  const int rc = run_figure_script(kFigurePython, *script, sweep_dir, &interrupt_flag());
  if (rc == kProgramCancelled || interrupt_flag().load()) throw Cancelled();
  if (rc != 0) {
    log->error("{} {} {} failed with exit status {}", kFigurePython, script->string(),
               sweep_dir.string(), rc);
    return 1;
  }
  log->info("contrast figures in {}", (sweep_dir / "figures").string());
  return 0;
}

}  // namespace platoon::cli
