#pragma once
//! The logger the sweep layer writes to: the command's "platoon" logger when it exists (stderr),
//! else spdlog's default one (tests).

#include <spdlog/spdlog.h>

namespace platoon {

//! The "platoon" logger, or spdlog's default logger when the command has not created it.
spdlog::logger& sweep_log();

}  // namespace platoon
