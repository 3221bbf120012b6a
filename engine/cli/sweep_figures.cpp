#include "cli/sweep_figures.h"

#include <spdlog/spdlog.h>

#include "cli/interrupt.h"
#include "cli/logging.h"
#include "kernel/simulate.h"
#include "sweep/output/figure_script.h"

namespace platoon::cli {

namespace fs = std::filesystem;

int run_sweep_script(const fs::path& sweep_file, const fs::path& sweep_dir, const char* script_path,
                     const char* what, const fs::path& written,
                     const std::vector<std::string>& args) {
  auto log = spdlog::get(kLoggerName);
  const auto script = find_source_file(sweep_file, script_path);
  if (!script) {
    log->warn(
        "{} not found beside the binary (share/platoon/{}){} nor in a checkout above {}: no {} "
        "drawn (PLATOON_SOURCE_DIR names another folder holding scripts/)",
        script_path, script_path, module_dir().empty() ? "" : " or above the Python package",
        sweep_file.string(), what);
    return 0;
  }
  if (!fs::exists(kFigurePython)) {
    log->warn("{} not found: no {} drawn (install python3-matplotlib)", kFigurePython, what);
    return 0;
  }
  // On SIGINT/SIGTERM the script is stopped at once (not waited for) and the sweep ends
  // interrupted; its data files are written already.
  std::vector<std::string> argv = {kFigurePython, script->string(), sweep_dir.string()};
  argv.insert(argv.end(), args.begin(), args.end());
  const int rc = run_program(argv, &interrupt_flag());
  if (rc == kProgramCancelled || interrupt_flag().load()) throw Cancelled();
  if (rc == kScriptLacksMatplotlib) {
    log->warn("{}: matplotlib not found for {}: no figures drawn (install python3-matplotlib){}",
              script->string(), kFigurePython,
              std::string(what) == "page" ? "; the page says so" : "");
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

}  // namespace platoon::cli
