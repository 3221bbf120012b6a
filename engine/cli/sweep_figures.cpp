#include "cli/sweep_figures.h"

#include <spdlog/spdlog.h>

#include "cli/interrupt.h"
#include "cli/logging.h"
#include "kernel/simulate.h"
#include "sweep/output/figure_script.h"

namespace platoon::cli {

namespace fs = std::filesystem;

int run_sweep_script(const fs::path& sweep_file, const fs::path& sweep_dir, const char* script_path,
                     const char* what, const fs::path& written) {
  auto log = spdlog::get(kLoggerName);
  const auto script = find_source_file(sweep_file, script_path);
  if (!script) {
    log->warn(
        "{} not found beside the binary (share/platoon/{}) nor in a checkout above {}: no {} "
        "drawn (PLATOON_SOURCE_DIR names another folder holding scripts/)",
        script_path, script_path, sweep_file.string(), what);
    return 0;
  }
  if (!fs::exists(kFigurePython)) {
    log->warn("{} not found: no {} drawn (install python3-matplotlib)", kFigurePython, what);
    return 0;
  }
  // On SIGINT/SIGTERM the script is stopped at once (not waited for) and the sweep ends
  // interrupted; its data files are written already.
  const int rc = run_figure_script(kFigurePython, *script, sweep_dir, &interrupt_flag());
  if (rc == kProgramCancelled || interrupt_flag().load()) throw Cancelled();
  if (rc == kScriptLacksMatplotlib) {
    log->warn("{}: matplotlib not found: no {} drawn (install python3-matplotlib)",
              script->string(), what);
    return 0;
  }
  if (rc != 0) {
    log->error("{} {} {} failed with exit status {}", kFigurePython, script->string(),
               sweep_dir.string(), rc);
    return 1;
  }
  log->info("{} in {}", what, (sweep_dir / written).string());
  return 0;
}

int draw_sweep_figures(const fs::path& sweep_file, const fs::path& sweep_dir) {
  return run_sweep_script(sweep_file, sweep_dir, "scripts/plot_figures.py", "figures", "figures");
}

}  // namespace platoon::cli
