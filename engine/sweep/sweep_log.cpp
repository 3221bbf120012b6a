#include "sweep/sweep_log.h"

namespace platoon {

spdlog::logger& sweep_log() {
  if (auto named = spdlog::get("platoon")) return *named;
  return *spdlog::default_logger();
}

}  // namespace platoon
