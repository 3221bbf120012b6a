#pragma once
#include <string>
//! The one named logger of the command ("platoon"), on stderr.

namespace platoon::cli {

inline constexpr const char* kLoggerName = "platoon";
//! Creates the logger (stderr, colour on a terminal) at the given level.
void setup_logging(const std::string& level);

}  // namespace platoon::cli
