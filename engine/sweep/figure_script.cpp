#include "sweep/figure_script.h"

#include <spawn.h>
#include <sys/wait.h>

#include <cerrno>
#include <cstdlib>
#include <vector>

extern char** environ;

namespace platoon {

namespace fs = std::filesystem;

std::optional<fs::path> find_source_file(const fs::path& start, const fs::path& relative) {
  std::error_code ec;
  fs::path dir = fs::absolute(start, ec);
  if (!ec) {
    if (!fs::is_directory(dir, ec)) dir = dir.parent_path();
    for (int up = 0; up < 8 && !dir.empty(); ++up) {
      if (fs::is_regular_file(dir / relative, ec)) return dir / relative;
      if (dir == dir.parent_path()) break;
      dir = dir.parent_path();
    }
  }
  if (const char* src = std::getenv("PLATOON_SOURCE_DIR"); src && *src)
    if (fs::is_regular_file(fs::path(src) / relative, ec)) return fs::path(src) / relative;
  if (fs::is_regular_file(relative, ec)) return fs::absolute(relative, ec);
  return std::nullopt;
}

int run_figure_script(const std::string& python, const fs::path& script,
                      const fs::path& sweep_dir) {
  std::vector<std::string> args = {python, script.string(), sweep_dir.string()};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  if (posix_spawn(&pid, python.c_str(), nullptr, nullptr, argv.data(), environ) != 0) return 127;
  int status = 0;
  while (waitpid(pid, &status, 0) < 0)
    if (errno != EINTR) return 127;
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  if (WIFSIGNALED(status)) return 128 + WTERMSIG(status);
  return 1;
}

}  // namespace platoon
